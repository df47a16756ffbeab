// Problem registrations: one add() per problem.
#include "areabench/oa/svp_variance.hpp"
#include "areabench/problems/adaptive_routing.hpp"
#include "areabench/problems/fleet.hpp"
#include "areabench/problems/path_problem.hpp"
#include "areabench/registry.hpp"
#include "areabench/problems/yoyo_params.hpp"
#include "linear_tl_path.hpp"

namespace areabench {

void register_builtin_problems(Registry<ProblemInfo>& r) {
  r.add({"svp_path", "AUV path maximizing the SVP-variance reduction (Eq. 7.3), graph or continuous depths",
         {},
         [](const Instance& inst) { return !inst.fleet; },
         [](const Instance& inst, const Params&) -> std::unique_ptr<Problem> {
           return std::make_unique<ObjectivePathProblem>("svp_path", inst, [](const Instance& i) {
             return std::make_unique<oa::SvpVarianceObjective>(i);
           });
         },
         "a single-section instance (not a fleet file: use fleet_svp)",
         {DecisionSpace::GraphPath, DecisionSpace::ContinuousDepths}});
  r.add(linear_tl_path_info());
  r.add(yoyo_params_info());
  r.add(adaptive_routing_info());
  r.add({"fleet_svp",
         "K AUV paths over a 3-D area of parallel sections maximizing the SVP-variance reduction summed over every section "
         "(Eq. 5.19 with the separable 3-D prior, issue 24)",
         {},
         [](const Instance& inst) { return static_cast<bool>(inst.fleet); },
         [](const Instance& inst, const Params&) -> std::unique_ptr<Problem> {
           return std::make_unique<fleet::FleetSvpProblem>(inst);
         },
         "a fleet file (a \"fleet\" block: sections, vehicles, Ly_m; instances/README.md)",
         {DecisionSpace::FleetPaths}});
}

}  // namespace areabench
