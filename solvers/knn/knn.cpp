// Adaptive routing solver "knn" (thesis Ch. 7.4): k-nearest-neighbour classification of the flown features (Fig. 7-14): the k nearest training truths vote for their best branch.
// Tree, training and evaluation are shared (areabench/solvers/routing_train.hpp).
#include "areabench/registry.hpp"
#include "areabench/solvers/routing_train.hpp"

namespace areabench::solvers {
namespace {

class RouteSolver final : public Solver {
 public:
  explicit RouteSolver(RoutingTrainOptions o) : o_(o) {}
  std::string name() const override { return "knn"; }
  bool supports(const Problem& p) const override { return dynamic_cast<const AdaptiveRoutingProblem*>(&p) != nullptr; }
  SolveSummary solve(Problem& p, const SolveOptions& so) override { return solve_routing(p, so, o_); }

 private:
  RoutingTrainOptions o_;
};

}  // namespace

SolverInfo knn_info() {
  return {"knn", "adaptive routing: k-nearest-neighbour classification of the flown features (Fig. 7-14): the k nearest training truths vote for their best branch", {DecisionSpace::Policy}, routing_param_specs(routing::Rule::Knn),
          [](const Params& p) -> std::unique_ptr<Solver> {
            return std::make_unique<RouteSolver>(routing_options(routing::Rule::Knn, p));
          }};
}

}  // namespace areabench::solvers
