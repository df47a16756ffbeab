// Adaptive routing solver "rollout" (issue 26): one-step lookahead over the children of each
// decision node, each scored by the base continuation (its lowest-index candidate) averaged over
// Monte-Carlo completions of the future data drawn from the current OA posterior; no training.
// The decisions run in the problem (AdaptiveRoutingProblem::plan_choices, PE + OA); tree and
// policy file are shared (areabench/solvers/routing_train.hpp).
#include "areabench/solvers/routing_train.hpp"

namespace areabench::solvers {

SolverInfo rollout_info() {
  return routing_solver_info("rollout",
                             "adaptive routing: rollout of the base continuation with posterior-predictive completions of the "
                             "future data (one-step lookahead, no training)",
                             routing::Rule::Rollout);
}

}  // namespace areabench::solvers
