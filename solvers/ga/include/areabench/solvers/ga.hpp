#pragma once
// The ga solver: its options (declared once, ParamSet in ga_info.cpp, the light registry entry)
// and the factory of the algorithm (ga.cpp, in the pagmo2 plugin areabench_plugin_pagmo.so).
#include <memory>
#include <string>

#include "areabench/params.hpp"
#include "areabench/solver.hpp"

namespace areabench::solvers {

struct GaOptions {
  int pop = 40, gens = 60;
  double cr = 0.9, m = 0.15, eta_c = 1, param_m = 1;
  int tournament = 2;
  std::string crossover = "single", mutation = "uniform";
  bool lamarck = true, baselines = true;
};

const ParamSet<GaOptions>& ga_params();

// In the pagmo2 plugin; options already read by ga_params().
std::unique_ptr<Solver> make_ga(const GaOptions& o);

}  // namespace areabench::solvers
