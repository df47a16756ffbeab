#pragma once
// Problem = instance + decision space + primary objective (OMPL's ProblemDefinition /
// OptimizationObjective split). Solvers see only this interface.
#include <memory>
#include <string>
#include <vector>

#include "areabench/instance.hpp"
#include "areabench/objective.hpp"
#include "areabench/solution.hpp"

namespace areabench {

class PathGraph;

class Problem {
 public:
  virtual ~Problem() = default;
  virtual std::string name() const = 0;
  // Decision spaces a solution may be given in; the first is the native one.
  virtual std::vector<DecisionSpace> spaces() const = 0;
  bool has_space(DecisionSpace s) const;
  virtual const Instance& instance() const = 0;
  // The objective solvers optimize (its sense says which way).
  virtual Objective& objective() = 0;
  // Throws InfeasibleSolution naming the broken constraint.
  virtual void check(const Solution& s) const = 0;
  // All applicable objectives for s, recomputed by the shared code (primary first). Checks s.
  virtual std::vector<ObjectiveValue> report(const Solution& s) = 0;
};

// SVP-variance and linearised-TL path problems: a path z0..zN at ranges k·Δr on the graph.
class PathProblem : public Problem {
 public:
  std::vector<DecisionSpace> spaces() const override {
    return {DecisionSpace::GraphPath, DecisionSpace::ContinuousDepths};
  }
  virtual const PathGraph& graph() const = 0;
};

}  // namespace areabench
