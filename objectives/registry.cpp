// Objective registrations: one add() per objective.
#include "areabench/oa/svp_variance.hpp"
#include "areabench/registry.hpp"
#include "areabench/tl/linear_tl.hpp"
#include "areabench/tl/mc_tl.hpp"

namespace areabench {

void register_builtin_objectives(Registry<ObjectiveInfo>& r) {
  r.add({"svp_variance", "(m/s)^2*m^2",
         "SVP prediction-error variance reduction, sum_i w_i UR_ii (Eq. 5.19, 7.3); w_i = SVP cell water area",
         {},
         [](const Instance& inst) { return !inst.fleet; },
         [](const Instance& inst, const Params&) -> std::unique_ptr<Objective> {
           return std::make_unique<oa::SvpVarianceObjective>(inst);
         },
         {}});
  r.add(tl::linear_tl_info());
  r.add(tl::mc_tl_info());
}

}  // namespace areabench
