// The light registry entry of ga: name, summary, spaces, parameters. The algorithm (ga.cpp) is in
// the pagmo2 plugin, loaded when the solver is first made (core/include/areabench/plugin.hpp).
#include "areabench/plugin.hpp"
#include "areabench/registry.hpp"
#include "areabench/solvers/ga.hpp"

namespace areabench::solvers {

const ParamSet<GaOptions>& ga_params() {
  static const ParamSet<GaOptions> ps = [] {
    ParamSet<GaOptions> s("ga");
    s.add("pop", &GaOptions::pop, "population size (every individual is evaluated each generation)")
        .range(2, 100000)
        .limit_env("AREABENCH_GA_MAX_POP");
    s.add("gens", &GaOptions::gens, "generations (the time and evaluation budgets also stop the run)").range(0, 100000000);
    s.add("cr", &GaOptions::cr, "crossover probability").range(0, 1);
    s.add("m", &GaOptions::m, "mutation probability per gene").range(0, 1);
    s.add("crossover", &GaOptions::crossover, "sga crossover").choices({"exponential", "binomial", "single", "sbx"});
    s.add("mutation", &GaOptions::mutation, "sga mutation").choices({"uniform", "gaussian", "polynomial"});
    s.add("eta_c", &GaOptions::eta_c, "sbx distribution index (crossover=sbx only)").range(1, 100);
    s.add("param_m", &GaOptions::param_m, "polynomial index in [1, 100] or gaussian width in [0, 1]").range(0, 100);
    s.add("tournament", &GaOptions::tournament, "tournament size of the selection, at most pop").range(1, 100000);
    s.add("lamarck", &GaOptions::lamarck, "write repaired levels back into the population");
    s.add("baselines", &GaOptions::baselines, "seed the population with the yoyo and predetermined paths");
    s.check([](const GaOptions& o) {
      return o.tournament > o.pop ? "tournament = " + std::to_string(o.tournament) + " exceeds pop = " + std::to_string(o.pop)
                                  : std::string();
    });
    s.check([](const GaOptions& o) {
      if (o.mutation == "polynomial" && o.param_m < 1)
        return "param_m = " + format_number(o.param_m) + ": the polynomial index must be in [1, 100]";
      if (o.mutation == "gaussian" && o.param_m > 1)
        return "param_m = " + format_number(o.param_m) + ": the gaussian width must be in [0, 1]";
      return std::string();
    });
    return s;
  }();
  return ps;
}

SolverInfo ga_info() {
  return {"ga",
          "genetic algorithm (pagmo2 sga) on depth levels per stage, repaired to the nearest feasible graph path",
          {DecisionSpace::GraphPath},
          ga_params().specs(),
          [](const Params& p) { return make_plugin_solver("pagmo", "ga", ga_params().read(p)); },
          /*stochastic=*/true};
}

}  // namespace areabench::solvers
