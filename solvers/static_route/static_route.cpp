// Adaptive routing solver "static" (thesis Ch. 7.4): always the base path (the reference every policy is compared with).
// Tree, training and evaluation are shared (areabench/solvers/routing_train.hpp).
#include "areabench/registry.hpp"
#include "areabench/solvers/routing_train.hpp"

namespace areabench::solvers {
namespace {

class RouteSolver final : public Solver {
 public:
  explicit RouteSolver(RoutingTrainOptions o) : o_(o) {}
  std::string name() const override { return "static"; }
  bool supports(const Problem& p) const override { return dynamic_cast<const AdaptiveRoutingProblem*>(&p) != nullptr; }
  SolveSummary solve(Problem& p, const SolveOptions& so) override { return solve_routing(p, so, o_); }

 private:
  RoutingTrainOptions o_;
};

}  // namespace

SolverInfo static_route_info() {
  return {"static", "adaptive routing: always the base path (the reference every policy is compared with)", {DecisionSpace::Policy}, routing_param_specs(routing::Rule::Static),
          [](const Params& p) -> std::unique_ptr<Solver> {
            return std::make_unique<RouteSolver>(routing_options(routing::Rule::Static, p));
          }};
}

}  // namespace areabench::solvers
