#pragma once
// Path problems: decision = waypoint depths z0..zN on (or between) the graph's levels, scored by
// one shared objective. SVP-variance path now; the linearised-TL path uses the same class with
// another objective.
#include <memory>

#include "areabench/graph.hpp"
#include "areabench/problem.hpp"

namespace areabench {

class ObjectivePathProblem : public PathProblem {
 public:
  // The objective is built from the problem's own copy of the instance by make_objective.
  ObjectivePathProblem(std::string name, const Instance& inst,
                       const std::function<std::unique_ptr<Objective>(const Instance&)>& make_objective);
  std::string name() const override { return name_; }
  const Instance& instance() const override { return *inst_; }
  Objective& objective() override { return *objective_; }
  const PathGraph& graph() const override { return *graph_; }
  void check(const Solution& s) const override;
  std::vector<ObjectiveValue> report(const Solution& s) override;

 private:
  std::string name_;
  std::unique_ptr<Instance> inst_;
  std::unique_ptr<PathGraph> graph_;
  std::unique_ptr<Objective> objective_;
};

// The linear_tl_path problem with its default parameters, for code below the registry (the
// adaptive-routing trainer plans its base path on it). std::invalid_argument without acoustics.
std::unique_ptr<PathProblem> make_linear_tl_path(const Instance& inst);

}  // namespace areabench
