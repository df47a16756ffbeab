#include "areabench/problems/path_problem.hpp"

#include "areabench/errors.hpp"

namespace areabench {

ObjectivePathProblem::ObjectivePathProblem(
    std::string name, const Instance& inst,
    const std::function<std::unique_ptr<Objective>(const Instance&)>& make_objective)
    : name_(std::move(name)), inst_(std::make_unique<Instance>(inst)) {
  graph_ = std::make_unique<PathGraph>(*inst_);
  objective_ = make_objective(*inst_);
}

void ObjectivePathProblem::check(const Solution& s) const {
  if (s.depths_m.empty()) throw InfeasibleSolution("solution has no path (depths_m is empty)");
  check_path(*inst_, s.depths_m);
}

std::vector<ObjectiveValue> ObjectivePathProblem::report(const Solution& s) {
  check(s);
  return require_finite(objective_->details(s));
}

}  // namespace areabench
