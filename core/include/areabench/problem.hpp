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
  std::vector<DecisionSpace> spaces() const override { return {DecisionSpace::GraphPath, DecisionSpace::ContinuousDepths}; }
  virtual const PathGraph& graph() const = 0;
};

// One variable of an IntegerReal decision (e.g. the yoyo controller's p or gamma).
struct ParamVariable {
  std::string name;  // "p", "gamma": the keys of --params and of the JSON "params" object
  std::string unit;  // "" (count) or "1/s"
  bool integer = false;
  double lower = 0, upper = 0;  // search bounds, inclusive
  std::vector<double> grid;     // the exhaustive-search values, increasing, inside the bounds
};

// Problems decided by a short vector of integer / real parameters (DecisionSpace::IntegerReal):
// Solution.params holds one value per variable, in the order of variables().
class ParamProblem : public Problem {
 public:
  std::vector<DecisionSpace> spaces() const override { return {DecisionSpace::IntegerReal}; }
  virtual const std::vector<ParamVariable>& variables() const = 0;
  // A reference point inside the bounds (the yoyo problem: the thesis's empirical (20, 0.5)).
  virtual std::vector<double> default_point() const = 0;
  // The parts of the objective at params x whose mean is its value, paired across points (the
  // same random draws at every x: the yoyo problem's per-truth values), for paired standard
  // errors of differences; empty when the objective is not such a mean. Call after the objective
  // has evaluated x (it may read the objective's memo; it counts no evaluation).
  virtual std::vector<double> samples(const std::vector<double>& x) const {
    (void)x;
    return {};
  }
};

}  // namespace areabench
