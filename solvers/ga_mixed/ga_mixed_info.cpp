// The light registry entry of ga_mixed: name, summary, spaces, parameters. The algorithm
// (ga_mixed.cpp) is in the pagmo2 plugin, loaded when the solver is first made; it also checks
// that pagmo's sga accepts the settings.
#include "areabench/plugin.hpp"
#include "areabench/registry.hpp"
#include "areabench/solvers/ga_mixed.hpp"

namespace areabench::solvers {

const ParamSet<GaMixedConfig>& ga_mixed_params() {
  static const ParamSet<GaMixedConfig> ps = [] {
    ParamSet<GaMixedConfig> s("ga_mixed");
    s.add("pop", &GaMixedConfig::pop, "population size").range(2, 100000);
    s.add("gens", &GaMixedConfig::gens, "generations").range(0, 1000000);
    s.add("cr", &GaMixedConfig::cr, "crossover probability").range(0, 1);
    s.add("m", &GaMixedConfig::m, "mutation probability per gene").range(0, 1);
    s.add("crossover", &GaMixedConfig::crossover, "sga crossover").choices({"exponential", "binomial", "single", "sbx"});
    s.add("mutation", &GaMixedConfig::mutation, "sga mutation").choices({"uniform", "gaussian", "polynomial"});
    s.add("param_m", &GaMixedConfig::param_m, "polynomial index in [1, 100] or gaussian width in [0, 1]").range(0, 100);
    return s;
  }();
  return ps;
}

SolverInfo ga_mixed_info() {
  return {"ga_mixed",
          "genetic algorithm (pagmo2 sga) on an IntegerReal problem, integers (yoyo: p) as integer genes (get_nix)",
          {DecisionSpace::IntegerReal},
          ga_mixed_params().specs(),
          [](const Params& p) { return make_plugin_solver("pagmo", "ga_mixed", ga_mixed_params().read(p)); },
          /*stochastic=*/true};
}

}  // namespace areabench::solvers
