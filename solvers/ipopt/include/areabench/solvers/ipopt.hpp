#pragma once
// The ipopt solver: its options (ParamSet in ipopt_info.cpp, the light registry entry) and the
// factory of the algorithm (ipopt.cpp, in the Ipopt plugin areabench_plugin_ipopt.so).
#include <memory>
#include <string>

#include "areabench/params.hpp"
#include "areabench/solver.hpp"

namespace areabench::solvers {

struct IpoptOptions {
  int max_iter = 200, groups = 0;
  double tol = 1e-7;
  bool lookback = true;
};

const ParamSet<IpoptOptions>& ipopt_params();

// In the Ipopt plugin; options already read by ipopt_params().
std::unique_ptr<Solver> make_ipopt(const IpoptOptions& o);

}  // namespace areabench::solvers
