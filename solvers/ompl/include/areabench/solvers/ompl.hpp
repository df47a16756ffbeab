#pragma once
// The ompl solver: its options (ParamSet in ompl_info.cpp, the light registry entry) and the
// factory of the algorithm (ompl.cpp, in the OMPL plugin areabench_plugin_ompl.so).
#include <memory>
#include <string>

#include "areabench/params.hpp"
#include "areabench/solver.hpp"

namespace areabench::solvers {

struct OmplOptions {
  std::string planner = "PRMstar";
  int samples = 150, batches = 3;
  double time = 5, shift_factor = 2, fmt_radius = 2;
};

const ParamSet<OmplOptions>& ompl_params();

// In the OMPL plugin; options already read by ompl_params().
std::unique_ptr<Solver> make_ompl(const OmplOptions& o);

}  // namespace areabench::solvers
