#pragma once
// n-step look-back on the augmented graph (thesis Ch. 7.3.2, Fig. 7-11, 7-13), also used by the
// local-search solver as a starting point.
#include <map>
#include <string>
#include <vector>

#include "areabench/problem.hpp"
#include "areabench/solver.hpp"

namespace areabench::solvers {

struct LookbackOptions {
  int n = 1;                 // segments of history in a state (0: isolated segments)
  std::string sp = "dag";    // shortest-path algorithm: dag | dijkstra | bellman-ford
  int threads = 0;           // arc-cost threads; 0: hardware concurrency
  bool fast = true;          // SVP-variance fast kernel when the objective allows it
  double max_windows = 1e8;  // refuse when more arc-cost windows than this would be evaluated
  bool parallel_blocks = true;  // fast kernel: build the segment blocks on the pool (false: serially)
};

struct LookbackResult {
  bool complete = false;            // false: budget ran out before the arc costs were done
  std::vector<double> depths_m;     // z0..zN (empty if not complete)
  double estimate = 0;              // Σ arc gains of the chosen path (the look-back's additive value)
  std::map<std::string, double> stats;
};

// One forward look-back pass on the problem's graph. Evaluations are counted in the problem's
// objective and the budget of ctx is honoured; nothing is offered to ctx. Throws
// std::invalid_argument for an unknown sp and NotPositiveDefinite from the OA code.
LookbackResult lookback_path(SolveContext& ctx, PathProblem& p, const LookbackOptions& o);

}  // namespace areabench::solvers
