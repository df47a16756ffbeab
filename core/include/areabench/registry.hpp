#pragma once
// Name -> factory registries for solvers, problems and objectives. Registration lines live in
// solvers/registry.cpp, problems/src/registry.cpp and objectives/registry.cpp.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "areabench/params.hpp"
#include "areabench/problem.hpp"
#include "areabench/solver.hpp"

namespace areabench {

struct SolverInfo {
  std::string name, summary;
  std::vector<DecisionSpace> spaces;  // decision spaces it can handle
  std::vector<ParamSpec> params;
  std::function<std::unique_ptr<Solver>(const Params&)> make;
  // Results depend on SolveOptions::seed (for some parameter values, e.g. local:method=anneal).
  // Suites run a solver that is not stochastic once unless its entry sets "repetitions".
  bool stochastic = false;
  // The solver plugin file that registered it ("" for a solver of this build; plugin.hpp).
  std::string plugin = {};
};

struct ProblemInfo {
  std::string name, summary;
  std::vector<ParamSpec> params;
  // Whether the instance carries what the problem needs (e.g. an acoustic set-up).
  std::function<bool(const Instance&)> applicable;
  std::function<std::unique_ptr<Problem>(const Instance&, const Params&)> make;
  // What `applicable` requires, completing "problem 'x' does not apply to instance 'y': it needs ..."
  // (protocol/include/areabench/protocol.hpp).
  std::string needs;
  // The decision spaces its problems take (Problem::spaces(), the native one first). A suite's
  // "*" runs only the solvers whose SolverInfo::spaces meet them (solver_takes_problem).
  std::vector<DecisionSpace> spaces;
};

// Whether the solver handles at least one decision space of the problem (their registry entries;
// true when the problem declares none).
bool solver_takes_problem(const SolverInfo& solver, const ProblemInfo& problem);

struct ObjectiveInfo {
  std::string name, unit, summary;
  std::vector<ParamSpec> params;
  std::function<bool(const Instance&)> applicable;
  std::function<std::unique_ptr<Objective>(const Instance&, const Params&)> make;
  // Optional: the instance checks the objective's set-up makes (throwing InputError), run by
  // validate_instance (protocol.hpp) on every instance whether or not `applicable` says so, so
  // that `validate` refuses what the objective would refuse later. Cheap: no PE run.
  std::function<void(const Instance&)> check;
};

template <class Info>
class Registry {
 public:
  void add(Info info);
  const Info* find(const std::string& name) const;
  // Throws std::invalid_argument("unknown <kind> 'x'; known: a, b, c").
  const Info& get(const std::string& name) const;
  const std::vector<Info>& all() const { return items_; }
  explicit Registry(std::string kind) : kind_(std::move(kind)) {}

 private:
  std::string kind_;
  std::vector<Info> items_;
};

// Defined above the components (protocol/src/registry_access.cpp, library areabench_registry): a
// program that calls them links areabench_registry (or areabench_all); core itself never does.
Registry<SolverInfo>& solver_registry();
Registry<ProblemInfo>& problem_registry();
Registry<ObjectiveInfo>& objective_registry();

// "name:k=v" -> instance; unknown names/params throw std::invalid_argument listing the known ones.
std::unique_ptr<Solver> make_solver(const std::string& spec);
std::unique_ptr<Problem> make_problem(const std::string& spec, const Instance& inst);
std::unique_ptr<Objective> make_objective(const std::string& spec, const Instance& inst);

// Filled by the component libraries; called once by the registry accessors.
void register_builtin_solvers(Registry<SolverInfo>& r);
void register_builtin_problems(Registry<ProblemInfo>& r);
void register_builtin_objectives(Registry<ObjectiveInfo>& r);

}  // namespace areabench
