#pragma once
// The nlopt solver: its options (ParamSet in nlopt_info.cpp, the light registry entry) and the
// factory of the algorithm (nlopt.cpp, in the NLopt plugin areabench_plugin_nlopt.so).
#include <memory>
#include <string>

#include "areabench/params.hpp"
#include "areabench/solver.hpp"

namespace areabench::solvers {

struct NloptOptions {
  std::string algo = "GN_ISRES", constraints = "auto", output = "continuous";
  int maxeval = 2000, refine_maxeval = 400, population = 0;
  bool refine = true;
  double fd_step = 2.5;  // m
};

const ParamSet<NloptOptions>& nlopt_params();

// In the NLopt plugin; options already read by nlopt_params(). Throws std::invalid_argument
// ("nlopt: ...") for an algorithm NLopt does not know, or constraints=inequality with an algorithm
// that takes no inequality constraints.
std::unique_ptr<Solver> make_nlopt(const NloptOptions& o);

}  // namespace areabench::solvers
