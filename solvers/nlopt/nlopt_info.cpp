// The light registry entry of nlopt: name, summary, spaces, parameters. The algorithm (nlopt.cpp)
// is in the NLopt plugin, loaded when the solver is first made; it also checks the algorithm name.
#include "areabench/plugin.hpp"
#include "areabench/registry.hpp"
#include "areabench/solvers/nlopt.hpp"

namespace areabench::solvers {

const ParamSet<NloptOptions>& nlopt_params() {
  static const ParamSet<NloptOptions> ps = [] {
    ParamSet<NloptOptions> s("nlopt");
    s.add("algo", &NloptOptions::algo,
          "NLopt algorithm name without NLOPT_, e.g. GN_ISRES, GN_ESCH, GN_CRS2_LM, GN_DIRECT_L, LN_COBYLA");
    s.add("maxeval", &NloptOptions::maxeval, "evaluations of the (global) algorithm").range(1, 1000000000);
    s.add("refine", &NloptOptions::refine, "run LN_COBYLA from the best point afterwards");
    s.add("refine_maxeval", &NloptOptions::refine_maxeval, "evaluations of the LN_COBYLA refinement").range(1, 1000000000);
    s.add("constraints", &NloptOptions::constraints, "pitch and clearance as NLopt constraints, a feasible "
          "reparametrisation, a penalty, or auto (constraints where the algorithm takes them)")
        .choices({"auto", "inequality", "reparam", "penalty"});
    s.add("population", &NloptOptions::population, "population of GN_ISRES / GN_ESCH / GN_CRS2_LM (0: NLopt's default)")
        .range(0, 1000000);
    s.add("fd_step", &NloptOptions::fd_step, "forward-difference step (m) for gradient-based LD_/GD_ algorithms")
        .above(0)
        .max(10000);
    s.add("output", &NloptOptions::output, "continuous: return the continuous path; snapped: its nearest graph path")
        .choices({"continuous", "snapped"});
    return s;
  }();
  return ps;
}

SolverInfo nlopt_info() {
  return {"nlopt",
          "NLopt on continuous depths z1..zN (pitch/clearance as linear inequalities or a feasible "
          "reparametrisation); reports the graph-snapped score too",
          {DecisionSpace::ContinuousDepths},
          nlopt_params().specs(),
          [](const Params& p) { return make_plugin_solver("nlopt", "nlopt", nlopt_params().read(p)); },
          /*stochastic=*/true};
}

}  // namespace areabench::solvers
