// Adaptive routing solver "replan" (issue 26): receding-horizon, certainty-equivalent re-planning.
// At every decision node the OA posterior is updated with the CTD data flown so far, the future
// data are set to their posterior-predictive mean, and the rest of the path is re-planned over the
// candidate tree by the MC posterior TLr variance (the problem's terminal cost); no training.
// The decisions run in the problem (AdaptiveRoutingProblem::plan_choices, PE + OA); tree and
// policy file are shared (areabench/solvers/routing_train.hpp).
#include "areabench/solvers/routing_train.hpp"

namespace areabench::solvers {

SolverInfo replan_info() {
  return routing_solver_info("replan",
                             "adaptive routing: receding-horizon certainty-equivalent re-planning on the OA posterior at every "
                             "decision node (no training)",
                             routing::Rule::Replan);
}

}  // namespace areabench::solvers
