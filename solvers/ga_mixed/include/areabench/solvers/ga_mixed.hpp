#pragma once
// The ga_mixed solver: its options (ParamSet in ga_mixed_info.cpp, the light registry entry) and
// the factory of the algorithm (ga_mixed.cpp, in the pagmo2 plugin areabench_plugin_pagmo.so).
#include <memory>
#include <string>

#include "areabench/params.hpp"
#include "areabench/solver.hpp"

namespace areabench::solvers {

struct GaMixedConfig {
  int pop = 8;
  int gens = 4;
  double cr = 0.9;
  double m = 0.3;
  std::string crossover = "sbx";
  std::string mutation = "polynomial";
  double param_m = 1;
};

const ParamSet<GaMixedConfig>& ga_mixed_params();

// In the pagmo2 plugin; config already read by ga_mixed_params(). Throws std::invalid_argument
// ("ga_mixed: pagmo sga refuses the settings: ...") for settings pagmo's sga does not accept.
std::unique_ptr<Solver> make_ga_mixed(const GaMixedConfig& c);

}  // namespace areabench::solvers
