// The OMPL plugin areabench_plugin_ompl.so: ompl (core/include/areabench/plugin.hpp).
#include <iterator>

#include "areabench/plugin.hpp"
#include "areabench/version.hpp"
#include "ompl/ompl.hpp"

namespace {
using namespace areabench;
constexpr SolverPluginEntry kSolvers[] = {
    plugin_solver<solvers::OmplOptions, &solvers::make_ompl>("ompl"),
};
constexpr SolverPlugin kPlugin{kPluginAbi, kVersion, "OMPL", kSolvers, std::size(kSolvers)};
}  // namespace

AREABENCH_SOLVER_PLUGIN_EXPORT const areabench::SolverPlugin* areabench_solver_plugin() { return &kPlugin; }
