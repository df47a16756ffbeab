// The Ipopt plugin areabench_plugin_ipopt.so: ipopt (core/include/areabench/plugin.hpp).
#include <iterator>

#include "areabench/plugin.hpp"
#include "areabench/solvers/ipopt.hpp"
#include "areabench/version.hpp"

namespace {
using namespace areabench;
constexpr SolverPluginEntry kSolvers[] = {
    plugin_solver<solvers::IpoptOptions, &solvers::make_ipopt>("ipopt"),
};
constexpr Plugin kPlugin{kPluginAbi, kVersion, "Ipopt", kSolvers, std::size(kSolvers), nullptr, 0, nullptr};
}  // namespace

AREABENCH_PLUGIN_EXPORT const areabench::Plugin* areabench_plugin() { return &kPlugin; }
