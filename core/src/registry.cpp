#include "areabench/registry.hpp"

#include <stdexcept>

namespace areabench {

template <class Info>
void Registry<Info>::add(Info info) {
  if (find(info.name)) throw std::logic_error(kind_ + " '" + info.name + "' registered twice");
  items_.push_back(std::move(info));
}

template <class Info>
const Info* Registry<Info>::find(const std::string& name) const {
  for (const auto& i : items_)
    if (i.name == name) return &i;
  return nullptr;
}

template <class Info>
const Info& Registry<Info>::get(const std::string& name) const {
  if (const Info* i = find(name)) return *i;
  std::string known;
  for (const auto& i : items_) known += (known.empty() ? "" : ", ") + i.name;
  throw std::invalid_argument("unknown " + kind_ + " '" + name + "'; known: " + known);
}

bool solver_takes_problem(const SolverInfo& solver, const ProblemInfo& problem) {
  if (problem.spaces.empty()) return true;  // not declared: the solver is asked (and may answer unsupported)
  for (const DecisionSpace s : solver.spaces)
    for (const DecisionSpace t : problem.spaces)
      if (s == t) return true;
  return false;
}

template class Registry<SolverInfo>;
template class Registry<ProblemInfo>;
template class Registry<ObjectiveInfo>;

}  // namespace areabench
