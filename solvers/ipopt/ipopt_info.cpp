// The light registry entry of ipopt: name, summary, spaces, parameters. The algorithm (ipopt.cpp)
// is in the Ipopt plugin, loaded when the solver is first made (core/include/areabench/plugin.hpp).
#include "areabench/plugin.hpp"
#include "areabench/registry.hpp"
#include "areabench/solvers/ipopt.hpp"

namespace areabench::solvers {

const ParamSet<IpoptOptions>& ipopt_params() {
  static const ParamSet<IpoptOptions> ps = [] {
    ParamSet<IpoptOptions> s("ipopt");
    s.add("max_iter", &IpoptOptions::max_iter, "Ipopt iterations per start").range(1, 1000000);
    s.add("tol", &IpoptOptions::tol, "Ipopt convergence tolerance (scaled objective)").above(0).max(1);
    // The surrogate factors an (groups x N + 1)^2 covariance per evaluation: 100 groups on 20
    // stages is 32 MB and ~3e9 flops.
    s.add("groups", &IpoptOptions::groups, "super-observations per segment (0: 2 x ceil(stage spacing / OA range step))")
        .range(0, 100)
        .limit_env("AREABENCH_IPOPT_MAX_GROUPS");
    s.add("lookback", &IpoptOptions::lookback, "also start from the lookback:n=1 path when lookback is registered");
    return s;
  }();
  return ps;
}

SolverInfo ipopt_info() {
  return {"ipopt",
          "Ipopt on a smooth SVP-variance surrogate (super-observations at true positions), multistart from the "
          "baselines and lookback:n=1; scored by the shared objective",
          {DecisionSpace::ContinuousDepths},
          ipopt_params().specs(),
          [](const Params& p) { return make_plugin_solver("ipopt", "ipopt", ipopt_params().read(p)); }};
}

}  // namespace areabench::solvers
