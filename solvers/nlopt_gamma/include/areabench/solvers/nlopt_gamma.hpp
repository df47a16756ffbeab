#pragma once
// The nlopt_gamma solver: its options (ParamSet in nlopt_gamma_info.cpp, the light registry entry)
// and the factory of the algorithm (nlopt_gamma.cpp, in the NLopt plugin areabench_plugin_nlopt.so).
#include <memory>
#include <string>

#include "areabench/params.hpp"
#include "areabench/solver.hpp"

namespace areabench::solvers {

struct NloptGammaConfig {
  std::string algorithm = "GN_DIRECT_L";
  std::string integers = "enumerate";
  int maxeval = 12;
  int refine = 1;
  double xtol = 0.01;
};

const ParamSet<NloptGammaConfig>& nlopt_gamma_params();

// In the NLopt plugin; config already read by nlopt_gamma_params(). Throws std::invalid_argument
// ("nlopt_gamma: ...") for an algorithm NLopt does not know or one that needs derivatives.
std::unique_ptr<Solver> make_nlopt_gamma(const NloptGammaConfig& c);

}  // namespace areabench::solvers
