// The Ipopt plugin areabench_plugin_ipopt.so: ipopt (core/include/areabench/plugin.hpp).
#include <iterator>

#include "areabench/plugin.hpp"
#include "areabench/version.hpp"
#include "ipopt/ipopt.hpp"

namespace {
using namespace areabench;
constexpr SolverPluginEntry kSolvers[] = {
    plugin_solver<solvers::IpoptOptions, &solvers::make_ipopt>("ipopt"),
};
constexpr SolverPlugin kPlugin{kPluginAbi, kVersion, "Ipopt", kSolvers, std::size(kSolvers)};
}  // namespace

AREABENCH_SOLVER_PLUGIN_EXPORT const areabench::SolverPlugin* areabench_solver_plugin() { return &kPlugin; }
