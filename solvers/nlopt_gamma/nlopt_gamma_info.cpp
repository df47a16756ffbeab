// The light registry entry of nlopt_gamma: name, summary, spaces, parameters. The algorithm
// (nlopt_gamma.cpp) is in the NLopt plugin, loaded when the solver is first made; it also checks
// the algorithm name.
#include "areabench/plugin.hpp"
#include "areabench/registry.hpp"
#include "areabench/solvers/nlopt_gamma.hpp"

namespace areabench::solvers {

const ParamSet<NloptGammaConfig>& nlopt_gamma_params() {
  static const ParamSet<NloptGammaConfig> ps = [] {
    ParamSet<NloptGammaConfig> s("nlopt_gamma");
    s.add("algorithm", &NloptGammaConfig::algorithm,
          "NLopt algorithm without derivatives (GN_DIRECT_L, LN_SBPLX, LN_COBYLA, GN_CRS2_LM, ...)");
    s.add("integers", &NloptGammaConfig::integers,
          "enumerate: one NLopt run per grid value of p; relax: p continuous, rounded before scoring")
        .choices({"enumerate", "relax"});
    s.add("maxeval", &NloptGammaConfig::maxeval, "objective evaluations per NLopt run (distinct points cost one each)")
        .range(1, 100000);
    s.add("refine", &NloptGammaConfig::refine, "enumerated integers: the grid with refine-1 values inserted between neighbours")
        .range(1, 100);
    s.add("xtol", &NloptGammaConfig::xtol, "absolute tolerance on the real variables (gamma: s^-1); 0: none").min(0);
    return s;
  }();
  return ps;
}

SolverInfo nlopt_gamma_info() {
  return {"nlopt_gamma",
          "NLopt (derivative-free) on the real parameters of an IntegerReal problem (yoyo: gamma), integers (p) "
          "enumerated over the grid or relaxed and rounded",
          {DecisionSpace::IntegerReal},
          nlopt_gamma_params().specs(),
          [](const Params& p) { return make_plugin_solver("nlopt", "nlopt_gamma", nlopt_gamma_params().read(p)); },
          /*stochastic=*/true};
}

}  // namespace areabench::solvers
