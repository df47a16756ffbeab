// Adaptive routing solver "kernel_q" (thesis Ch. 7.4): kernel-weighted Q factors (Eq. 7.8): argmin_u of the normalised exp(-d^2/L) average of training Q plus a conservatism h off the base path.
// Tree, training and evaluation are shared (areabench/solvers/routing_train.hpp).
#include "areabench/registry.hpp"
#include "areabench/solvers/routing_train.hpp"

namespace areabench::solvers {
namespace {

class RouteSolver final : public Solver {
 public:
  explicit RouteSolver(RoutingTrainOptions o) : o_(o) {}
  std::string name() const override { return "kernel_q"; }
  bool supports(const Problem& p) const override { return dynamic_cast<const AdaptiveRoutingProblem*>(&p) != nullptr; }
  SolveSummary solve(Problem& p, const SolveOptions& so) override { return solve_routing(p, so, o_); }

 private:
  RoutingTrainOptions o_;
};

}  // namespace

SolverInfo kernel_q_info() {
  return {"kernel_q", "adaptive routing: kernel-weighted Q factors (Eq. 7.8): argmin_u of the normalised exp(-d^2/L) average of training Q plus a conservatism h off the base path", {DecisionSpace::Policy}, routing_param_specs(routing::Rule::KernelQ),
          [](const Params& p) -> std::unique_ptr<Solver> {
            return std::make_unique<RouteSolver>(routing_options(routing::Rule::KernelQ, p));
          }};
}

}  // namespace areabench::solvers
