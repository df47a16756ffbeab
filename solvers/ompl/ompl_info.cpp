// The light registry entry of ompl: name, summary, spaces, parameters. The algorithm (ompl.cpp)
// is in the OMPL plugin, loaded when the solver is first made (core/include/areabench/plugin.hpp).
#include "areabench/plugin.hpp"
#include "areabench/registry.hpp"
#include "areabench/solvers/ompl.hpp"

namespace areabench::solvers {

const ParamSet<OmplOptions>& ompl_params() {
  static const ParamSet<OmplOptions> ps = [] {
    ParamSet<OmplOptions> s("ompl");
    s.add("planner", &OmplOptions::planner, "OMPL planner").choices({"PRMstar", "LazyPRMstar", "BITstar", "FMT"});
    s.add("samples", &OmplOptions::samples, "states to sample (PRM*/LazyPRM* milestones, FMT* samples, BIT* per batch)")
        .range(1, 1000000)
        .limit_env("AREABENCH_OMPL_MAX_SAMPLES");
    s.add("batches", &OmplOptions::batches, "BIT* batches").range(1, 100000);
    s.add("time", &OmplOptions::time, "planner time limit, s (also capped by the budget)").above(0).max(1e6);
    s.add("shift_factor", &OmplOptions::shift_factor, "C = shift_factor x the largest probe segment reduction").range(1, 1e6);
    s.add("fmt_radius", &OmplOptions::fmt_radius, "FMT* radius multiplier (sets its k-nearest count)").above(0).max(100);
    return s;
  }();
  return ps;
}

SolverInfo ompl_info() {
  return {"ompl",
          "OMPL PRM* / LazyPRM* / BIT* / FMT* on (r, z) states at the waypoint ranges; motion cost = shift minus the "
          "segment's isolated reduction",
          {DecisionSpace::ContinuousDepths},
          ompl_params().specs(),
          [](const Params& p) { return make_plugin_solver("ompl", "ompl", ompl_params().read(p)); },
          /*stochastic=*/true};
}

}  // namespace areabench::solvers
