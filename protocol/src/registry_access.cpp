// The registries, filled on first use by the component libraries' registration functions.
// This translation unit is its own library (areabench_registry), linked after them.
#include "areabench/registry.hpp"

#include "areabench/plugin.hpp"

namespace areabench {

Registry<SolverInfo>& solver_registry() {
  static Registry<SolverInfo> r = [] {
    Registry<SolverInfo> x("solver");
    register_builtin_solvers(x);
    // Solver plugins found in $AREABENCH_PLUGIN_DIR (areabench_solver_*.so; plugin.hpp). A
    // refused one throws PluginError out of the first use, which is then retried.
    load_solver_plugin_dir(x);
    return x;
  }();
  return r;
}

Registry<ProblemInfo>& problem_registry() {
  static Registry<ProblemInfo> r = [] {
    Registry<ProblemInfo> x("problem");
    register_builtin_problems(x);
    return x;
  }();
  return r;
}

Registry<ObjectiveInfo>& objective_registry() {
  static Registry<ObjectiveInfo> r = [] {
    Registry<ObjectiveInfo> x("objective");
    register_builtin_objectives(x);
    return x;
  }();
  return r;
}

std::unique_ptr<Solver> make_solver(const std::string& text) {
  const Spec s = parse_spec(text);
  const auto& info = solver_registry().get(s.name);
  return info.make(Params(info.name, info.params, s.values));
}

std::unique_ptr<Problem> make_problem(const std::string& text, const Instance& inst) {
  const Spec s = parse_spec(text);
  const auto& info = problem_registry().get(s.name);
  return info.make(inst, Params(info.name, info.params, s.values));
}

std::unique_ptr<Objective> make_objective(const std::string& text, const Instance& inst) {
  const Spec s = parse_spec(text);
  const auto& info = objective_registry().get(s.name);
  return info.make(inst, Params(info.name, info.params, s.values));
}

}  // namespace areabench
