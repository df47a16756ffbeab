#pragma once
// Solver plugins: the solvers of a heavy dependency (pagmo2, OMPL, Ipopt, NLopt) live in a CMake
// MODULE library areabench_plugin_<name>.so that is dlopen()ed when such a solver is first made.
// The registry keeps a light entry for each (name, summary, spaces, ParamSet, stochastic flag)
// whose factory reads the parameters and calls make_plugin_solver(); nothing else of the plugin
// or its dependency is loaded before that, so `--version`, `validate`, `evaluate` and `list` never
// load pagmo, OMPL, Ipopt or NLopt.
//
// A plugin exports one extern "C" function, areabench_solver_plugin(), returning a SolverPlugin.
// The loader refuses a plugin whose ABI number or Options sizes differ from its own (a plugin
// of another build): plugin and executable must come from the same areabench build.
//
// Search order for areabench_plugin_<name>.so (the first file that exists is loaded):
//   1. $AREABENCH_PLUGIN_DIR;
//   2. <folder of /proc/self/exe>/<bindir-to-plugindir>, i.e. ../lib/areabench/plugins for an
//      installed command (build/cli/areabench finds build/lib/areabench/plugins the same way);
//   3. the build tree's plugin folder, when the executable lives inside that build tree (tests,
//      bench binaries);
//   4. the configured install location, <prefix>/lib/areabench/plugins.
// A missing or incompatible plugin is a PluginError (std::invalid_argument: exit 2 in the CLI,
// the user named a solver that is not available) naming the solver, the file(s) and the fix.
#include <cstddef>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "areabench/solver.hpp"

namespace areabench {

// Bump when anything that crosses the boundary changes layout or meaning: Solver, Problem,
// Objective, SolveOptions, SolveSummary, Solution, SolverPlugin. The Options structs of the plugin
// solvers are checked by size as well.
inline constexpr int kPluginAbi = 1;

struct SolverPluginEntry {
  const char* solver;         // registry name, "ga"
  std::size_t options_size;   // sizeof the Options struct make() takes
  std::unique_ptr<Solver> (*make)(const void* options);
};

struct SolverPlugin {
  int abi;                    // kPluginAbi of the build; first member, never moves
  const char* version;        // areabench version of the build (kVersion)
  const char* dependency;     // "pagmo2", for messages
  const SolverPluginEntry* solvers;
  std::size_t n_solvers;
};

class PluginError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// The folders searched for plugins, in order (see above; an unset variable is left out).
std::vector<std::string> plugin_search_path();

// Loads areabench_plugin_<plugin>.so once per process (thread-safe) and returns its entry for
// `solver`; throws PluginError when the file is missing, does not load, is not an areabench
// plugin, has another ABI or Options size, or does not provide the solver.
const SolverPluginEntry& solver_plugin_entry(const std::string& plugin, const std::string& solver,
                                             std::size_t options_size);
// The same against an explicit list of folders (no cache).
const SolverPluginEntry& solver_plugin_entry(const std::string& plugin, const std::string& solver,
                                             std::size_t options_size, const std::vector<std::string>& folders);

// Plugins loaded so far in this process (file paths), for tests and diagnostics.
std::vector<std::string> loaded_plugins();

// The light registry entry's factory: options already read and checked by the solver's ParamSet.
template <class Options>
std::unique_ptr<Solver> make_plugin_solver(const std::string& plugin, const std::string& solver, const Options& o) {
  return solver_plugin_entry(plugin, solver, sizeof(Options)).make(&o);
}

}  // namespace areabench

// In a plugin: the exported entry point (one per plugin, default visibility), and an entry from a
// typed factory:  SolverPluginEntry e = plugin_solver<GaOptions, &make_ga>("ga");
#define AREABENCH_SOLVER_PLUGIN_EXPORT extern "C" __attribute__((visibility("default")))

namespace areabench {
template <class Options, std::unique_ptr<Solver> (*Make)(const Options&)>
constexpr SolverPluginEntry plugin_solver(const char* name) {
  return {name, sizeof(Options), [](const void* o) { return Make(*static_cast<const Options*>(o)); }};
}
}  // namespace areabench
