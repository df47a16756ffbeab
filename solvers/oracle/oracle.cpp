// Adaptive routing solver "oracle" (thesis Ch. 7.4): the best candidate in hindsight per test truth (an upper bound no vehicle can reach).
// Tree, training and evaluation are shared (areabench/solvers/routing_train.hpp).
#include "areabench/registry.hpp"
#include "areabench/solvers/routing_train.hpp"

namespace areabench::solvers {
namespace {

class RouteSolver final : public Solver {
 public:
  explicit RouteSolver(RoutingTrainOptions o) : o_(o) {}
  std::string name() const override { return "oracle"; }
  bool supports(const Problem& p) const override { return dynamic_cast<const AdaptiveRoutingProblem*>(&p) != nullptr; }
  SolveSummary solve(Problem& p, const SolveOptions& so) override { return solve_routing(p, so, o_); }

 private:
  RoutingTrainOptions o_;
};

}  // namespace

SolverInfo oracle_info() {
  return {"oracle", "adaptive routing: the best candidate in hindsight per test truth (an upper bound no vehicle can reach)", {DecisionSpace::Policy}, routing_param_specs(routing::Rule::Oracle),
          [](const Params& p) -> std::unique_ptr<Solver> {
            return std::make_unique<RouteSolver>(routing_options(routing::Rule::Oracle, p));
          }};
}

}  // namespace areabench::solvers
