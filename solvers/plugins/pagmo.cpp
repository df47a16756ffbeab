// The pagmo2 plugin areabench_plugin_pagmo.so: ga, ga_mixed (core/include/areabench/plugin.hpp).
#include <iterator>

#include "areabench/plugin.hpp"
#include "areabench/solvers/ga.hpp"
#include "areabench/solvers/ga_mixed.hpp"
#include "areabench/version.hpp"

namespace {
using namespace areabench;
constexpr SolverPluginEntry kSolvers[] = {
    plugin_solver<solvers::GaOptions, &solvers::make_ga>("ga"),
    plugin_solver<solvers::GaMixedConfig, &solvers::make_ga_mixed>("ga_mixed"),
};
constexpr Plugin kPlugin{kPluginAbi, kVersion, "pagmo2", kSolvers, std::size(kSolvers), nullptr, 0, nullptr};
}  // namespace

AREABENCH_PLUGIN_EXPORT const areabench::Plugin* areabench_plugin() { return &kPlugin; }
