#pragma once
// Greedy path construction and path-evaluation helpers shared with the local-search solver.
#include <memory>
#include <vector>

#include "areabench/graph.hpp"
#include "areabench/objective.hpp"
#include "areabench/problem.hpp"
#include "areabench/solver.hpp"

namespace areabench::solvers {

// Per graph node: 1 if some stage-N node is reachable from it (dead ends under a shoaling seabed
// are 0). The end node counts as reachable.
std::vector<char> reaches_last_stage(const PathGraph& g);

// Stage by stage, the successor whose segment has the largest marginal gain given the whole path
// so far (ties: lowest node id). Needs Objective::incremental(); throws std::runtime_error if the
// objective has none. Does not offer to ctx. Returns z0..zN.
std::vector<double> greedy_path(SolveContext& ctx, PathProblem& p);

// Full-path objective values through the incremental evaluator, re-using the segments shared with
// the previously evaluated path (a change at waypoint k re-pushes N - k + 1 segments). Counted in
// the objective like every push. Throws std::runtime_error without Objective::incremental().
class PathCache {
 public:
  PathCache(Objective& obj, const PathGraph& g);
  double value(const std::vector<double>& depths_m);  // z0..zN, objective unit

 private:
  std::unique_ptr<IncrementalPathEvaluator> ev_;
  std::vector<double> pushed_;
  double dr_;
};

}  // namespace areabench::solvers
