// The OMPL plugin areabench_plugin_ompl.so: ompl (core/include/areabench/plugin.hpp).
#include <iterator>

#include "areabench/plugin.hpp"
#include "areabench/solvers/ompl.hpp"
#include "areabench/version.hpp"

namespace {
using namespace areabench;
constexpr SolverPluginEntry kSolvers[] = {
    plugin_solver<solvers::OmplOptions, &solvers::make_ompl>("ompl"),
};
constexpr Plugin kPlugin{kPluginAbi, kVersion, "OMPL", kSolvers, std::size(kSolvers), nullptr, 0, nullptr};
}  // namespace

AREABENCH_PLUGIN_EXPORT const areabench::Plugin* areabench_plugin() { return &kPlugin; }
