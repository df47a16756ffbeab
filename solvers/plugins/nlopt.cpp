// The NLopt plugin areabench_plugin_nlopt.so: nlopt, nlopt_gamma (core/include/areabench/plugin.hpp).
#include <iterator>

#include "areabench/plugin.hpp"
#include "areabench/solvers/nlopt.hpp"
#include "areabench/solvers/nlopt_gamma.hpp"
#include "areabench/version.hpp"

namespace {
using namespace areabench;
constexpr SolverPluginEntry kSolvers[] = {
    plugin_solver<solvers::NloptOptions, &solvers::make_nlopt>("nlopt"),
    plugin_solver<solvers::NloptGammaConfig, &solvers::make_nlopt_gamma>("nlopt_gamma"),
};
constexpr Plugin kPlugin{kPluginAbi, kVersion, "NLopt", kSolvers, std::size(kSolvers), nullptr, 0, nullptr};
}  // namespace

AREABENCH_PLUGIN_EXPORT const areabench::Plugin* areabench_plugin() { return &kPlugin; }
