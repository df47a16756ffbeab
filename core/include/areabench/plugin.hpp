#pragma once
// Plugins: the parts of areabench that need a heavy library live in CMake MODULE libraries
// areabench_plugin_<name>.so, dlopen()ed the first time they are needed, so that a command that
// does not need them never loads the library (nor runs its static initialisers):
//   pagmo (ga, ga_mixed), ompl (ompl), ipopt (ipopt), nlopt (nlopt, nlopt_gamma): solvers; the
//     registry keeps a light entry for each (name, summary, spaces, ParamSet, stochastic flag)
//     whose factory reads the parameters and calls make_plugin_solver();
//   netcdf (io::read_gridded, `import netcdf`) and mpi (the MPI back end of `run`, loaded only
//     under an MPI launcher): functions, through plugin_function<F>().
//
// A plugin exports one extern "C" function, areabench_plugin(), returning its Plugin table. The
// loader refuses a plugin whose ABI fingerprint, solver Options sizes or function types differ
// from its own (a plugin of another build): plugins and executable come from the same areabench
// build. The fingerprint kPluginAbi is computed, never bumped by hand (see below).
//
// Search order for areabench_plugin_<name>.so (the first file that exists is loaded):
//   1. the folders of $AREABENCH_PLUGIN_DIR, a ':'-separated list as PATH, in order (empty
//      entries skipped);
//   2. <folder of /proc/self/exe>/<bindir-to-plugindir>, i.e. ../lib/areabench/plugins for an
//      installed command (build/cli/areabench finds build/lib/areabench/plugins the same way);
//   3. the build tree's plugin folder, when the executable lives inside that build tree (tests,
//      bench binaries);
//   4. the configured install location, <prefix>/lib/areabench/plugins.
// A missing or incompatible plugin is a PluginError (std::invalid_argument: exit 2 in the CLI,
// the user asked for something this installation does not have) naming what needed it, the
// file(s) and the fix.
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <typeinfo>
#include <vector>

#include "areabench/plugin_abi.hpp"
#include "areabench/solution.hpp"
#include "areabench/solver.hpp"

namespace areabench {

struct SolverPluginEntry {
  const char* solver;         // registry name, "ga"
  std::size_t options_size;   // sizeof the Options struct make() takes
  std::unique_ptr<Solver> (*make)(const void* options);
};

// A function other than a solver factory: name, typeid(F).name() of its type, address.
struct PluginFunction {
  const char* name;
  const char* type;
  void (*address)();
};

struct Plugin {
  std::uint64_t abi;          // kPluginAbi of the build; first member, never moves
  const char* version;        // areabench version of the build (kVersion)
  const char* dependency;     // "pagmo2", for messages
  const SolverPluginEntry* solvers;
  std::size_t n_solvers;
  const PluginFunction* functions;
  std::size_t n_functions;
};

// The plugin ABI fingerprint, the same in a plugin and in the program that loads it only when
// both were compiled
//   - against the same text of every areabench public header (kPluginHeadersHash, generated at
//     build time by cmake/PluginAbi.cmake from the headers in the include/ folders of core, io,
//     objectives, problems, solvers and bench: Solver, Problem, Objective, Solution, SolveOptions,
//     SolveSummary, this table, the solver Options and factories, io::GriddedField, the MPI World),
//     so that an edited signature or layout needs no hand-kept number; and
//   - with the same table layout, function-pointer types and standard-library layout
//     (plugin_abi_detail::layout_hash below: sizes and offsets, the spelled-out types, the compiler).
// The loader reads `abi` alone before anything else and refuses a mismatch.
namespace plugin_abi_detail {
constexpr std::uint64_t fnv1a(std::uint64_t h, std::string_view s) {
  for (const char c : s) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001b3ULL;
  return h;
}
constexpr std::uint64_t fnv1a(std::uint64_t h, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) h = (h ^ ((v >> (8 * i)) & 0xff)) * 0x100000001b3ULL;
  return h;
}
// The compiler's spelling of T (GCC and Clang put it in __PRETTY_FUNCTION__).
template <class T>
constexpr std::string_view type_text() {
  return __PRETTY_FUNCTION__;
}
using PluginEntryPoint = const Plugin* (*)();
constexpr std::uint64_t layout_hash() {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  h = fnv1a(h, __VERSION__);
  h = fnv1a(h, type_text<decltype(SolverPluginEntry::make)>());
  h = fnv1a(h, type_text<decltype(PluginFunction::address)>());
  h = fnv1a(h, type_text<PluginEntryPoint>());
  for (const std::size_t v :
       {sizeof(Plugin), alignof(Plugin), offsetof(Plugin, version), offsetof(Plugin, dependency), offsetof(Plugin, solvers),
        offsetof(Plugin, n_solvers), offsetof(Plugin, functions), offsetof(Plugin, n_functions), sizeof(SolverPluginEntry),
        offsetof(SolverPluginEntry, options_size), offsetof(SolverPluginEntry, make), sizeof(PluginFunction),
        offsetof(PluginFunction, type), offsetof(PluginFunction, address), sizeof(Solution), sizeof(SolveOptions),
        sizeof(SolveSummary), sizeof(std::string), sizeof(std::vector<double>), sizeof(std::map<std::string, double>),
        sizeof(std::unique_ptr<Solver>), sizeof(void*), sizeof(long), sizeof(long double)})
    h = fnv1a(h, static_cast<std::uint64_t>(v));
  return h;
}
}  // namespace plugin_abi_detail

inline constexpr std::uint64_t kPluginAbi = plugin_abi_detail::fnv1a(plugin_abi_detail::layout_hash(), kPluginHeadersHash);

// "0x" and 16 hex digits, for messages.
std::string plugin_abi_text(std::uint64_t abi);

class PluginError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// The folders searched for plugins, in order (see above; an unset variable is left out).
std::vector<std::string> plugin_search_path();

// Loads areabench_plugin_<plugin>.so once per process (thread-safe) and returns its table; `user`
// names what needs it in messages ("solver 'ga'", "NetCDF import"). Throws PluginError when the
// file is missing, does not load, is not an areabench plugin or has another ABI.
const Plugin& load_plugin(const std::string& plugin, const std::string& user);
// The same against an explicit list of folders (not cached).
const Plugin& load_plugin(const std::string& plugin, const std::string& user, const std::vector<std::string>& folders);

// The plugin's entry for `solver`; PluginError also when the plugin does not provide it or was
// built with another Options layout.
const SolverPluginEntry& solver_plugin_entry(const std::string& plugin, const std::string& solver,
                                             std::size_t options_size);
const SolverPluginEntry& solver_plugin_entry(const std::string& plugin, const std::string& solver,
                                             std::size_t options_size, const std::vector<std::string>& folders);

// The plugin's function `name` of type F; PluginError when it is missing or has another type.
void (*plugin_function_address(const std::string& plugin, const std::string& name, const char* type,
                               const std::string& user))();
template <class F>
F* plugin_function(const std::string& plugin, const std::string& name, const std::string& user) {
  return reinterpret_cast<F*>(plugin_function_address(plugin, name, typeid(F).name(), user));
}

// Plugins loaded so far in this process (file paths), for tests and diagnostics.
std::vector<std::string> loaded_plugins();

// The light registry entry's factory: options already read and checked by the solver's ParamSet.
template <class Options>
std::unique_ptr<Solver> make_plugin_solver(const std::string& plugin, const std::string& solver, const Options& o) {
  return solver_plugin_entry(plugin, solver, sizeof(Options)).make(&o);
}

// In a plugin: entries from typed factories and functions,
//   SolverPluginEntry e = plugin_solver<GaOptions, &make_ga>("ga");
//   PluginFunction f = plugin_function_entry("read_gridded", &read_gridded_netcdf);
template <class Options, std::unique_ptr<Solver> (*Make)(const Options&)>
constexpr SolverPluginEntry plugin_solver(const char* name) {
  return {name, sizeof(Options), [](const void* o) { return Make(*static_cast<const Options*>(o)); }};
}
template <class F>
PluginFunction plugin_function_entry(const char* name, F* f) {
  return {name, typeid(F).name(), reinterpret_cast<void (*)()>(f)};
}

}  // namespace areabench

// In a plugin: the exported entry point, one per plugin, with default visibility:
//   AREABENCH_PLUGIN_EXPORT const areabench::Plugin* areabench_plugin() { ... }
#define AREABENCH_PLUGIN_EXPORT extern "C" __attribute__((visibility("default")))
