#pragma once
// Plugins: shared libraries dlopen()ed by areabench, of two kinds.
//
// Internal plugins, areabench_plugin_<name>.so, hold the parts that need a heavy library and are
// mapped the first time they are needed, so that a command that does not need them never loads
// the library (nor runs its static initialisers):
//   pagmo (ga, ga_mixed), ompl (ompl), ipopt (ipopt), nlopt (nlopt, nlopt_gamma): solvers; the
//     registry keeps a light entry for each (name, summary, spaces, ParamSet, stochastic flag)
//     whose factory reads the parameters and calls make_plugin_solver();
//   netcdf (io::read_gridded, `import netcdf`) and mpi (the MPI back end of `run`, loaded only
//     under an MPI launcher): functions, through plugin_function<F>().
// Search order for areabench_plugin_<name>.so (the first file that exists is loaded):
//   1. the folders of $AREABENCH_PLUGIN_DIR, a ':'-separated list as PATH, in order (empty
//      entries skipped);
//   2. <folder of /proc/self/exe>/<bindir-to-plugindir>, i.e. ../lib/areabench/plugins for an
//      installed command (build/cli/areabench finds build/lib/areabench/plugins the same way);
//   3. the build tree's plugin folder, when the executable lives inside that build tree (tests,
//      bench binaries);
//   4. the configured install location, <prefix>/lib/areabench/plugins.
//
// Solver plugins register new solvers (full SolverInfo entries: name, summary, spaces, ParamSet
// specs, stochastic flag, factory) through Plugin::register_solvers. They are built out of tree
// with find_package(areabench) + areabench_add_solver_plugin(NAME SOURCES ...), which names the
// file areabench_solver_<NAME>.so (solvers/README.md). Loaded:
//   - every areabench_solver_*.so in the folders of $AREABENCH_PLUGIN_DIR (sorted by name), when
//     the solver registry is first used (registry_access.cpp);
//   - every file given to the global option --plugin FILE (any name), and every file of a suite's
//     "plugins" list.
// A solver name that is already registered (a built-in or another plugin's) is refused.
//
// ABI: every plugin exports one extern "C" function, areabench_plugin(), returning its Plugin
// table, whose first member (PluginAbiStamp) has a fixed layout for ever: a magic number, the ABI
// version kPluginAbiMajor.kPluginAbiMinor and the layout record (sizes, alignments and offsets of
// the types that cross the boundary, plugin_layout()). A plugin loads when its major equals the
// program's, its minor is not newer, and every layout figure matches; otherwise PluginError names
// both versions (or the differing figure). A comment edit or a new non-virtual function changes
// none of these: installed plugins keep loading.
//
// WHEN TO BUMP kPluginAbiMajor (append a record to kPluginAbiHistory below;
// core/src/plugin_abi_guard.cpp does not compile until the layout digest there matches, and its
// static_asserts pin the virtual function signatures):
//   - any change of members (added, removed, reordered, retyped) of Solution, SolveOptions,
//     Budget, ProgressEvent, SolveSummary, SolverInfo, ParamSpec, ObjectiveValue, Instance and its
//     parts, PathGraph, GraphNode, ParamVariable, Objective, or of the tables in this header;
//   - any virtual function of Solver, Problem, PathProblem, ParamProblem, Objective or
//     IncrementalPathEvaluator added, removed, reordered or given another signature;
//   - a changed meaning of a table field or of a SolveStatus / DecisionSpace value (enumerators
//     are appended only, and even then the major is bumped: an old plugin cannot read a new one).
// Bump kPluginAbiMinor (keeping the major) for a program-side addition a new plugin may rely on
// and an old one does not need (a new PluginFunction name the program offers, say): a plugin of
// minor m loads in every program of the same major with minor >= m.
// A missing or incompatible plugin is a PluginError (std::invalid_argument: exit 2 in the CLI)
// naming what needed it, the file(s) and the fix.
#include <array>
#include <cstddef>
#include <iterator>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <typeinfo>
#include <vector>

#include "areabench/graph.hpp"
#include "areabench/instance.hpp"
#include "areabench/registry.hpp"
#include "areabench/solution.hpp"
#include "areabench/solver.hpp"
#include "areabench/version.hpp"

namespace areabench {

inline constexpr std::uint32_t kPluginMagic = 0x4c504241u;  // "ABPL" in memory on little-endian

// Every plugin ABI major version released, oldest first, with the digest of its layout record
// (plugin_layout_digest(), 64-bit Linux with libstdc++). The last one is this build's. A change
// under the rule above APPENDS a record with the next major and the digest the compiler prints (decimal)
// (core/src/plugin_abi_guard.cpp fails until it is there, and requires majors to increase);
// a past record is never edited.
struct PluginAbiRecord {
  std::uint32_t major;
  std::uint64_t layout_digest;
};
inline constexpr PluginAbiRecord kPluginAbiHistory[] = {
    {2, 0x4fb9c3cbf8f0cc13ULL},  // areabench 0.1: the versioned ABI (1 was the header-text fingerprint)
    {3, 0x26e5bc396eb80dfbULL},  // issue 24: Solution::vehicle_depths_m, Instance::fleet, DecisionSpace::FleetPaths
};
inline constexpr std::uint32_t kPluginAbiMajor = std::end(kPluginAbiHistory)[-1].major;
inline constexpr std::uint32_t kPluginAbiMinor = 0;

// The layout record: one figure per entry of kPluginLayoutNames, in that order.
inline constexpr std::size_t kPluginLayoutFields = 48;
using PluginLayout = std::array<std::uint64_t, kPluginLayoutFields>;

// First member of every Plugin table; never changes layout (the loader reads it alone before it
// trusts anything else in the table).
struct PluginAbiStamp {
  std::uint32_t magic;  // kPluginMagic
  std::uint32_t major;
  std::uint32_t minor;
  std::uint32_t n_layout;  // kPluginLayoutFields of the plugin's build
  std::uint64_t layout[kPluginLayoutFields];
};

struct SolverPluginEntry {
  const char* solver;        // registry name, "ga"
  std::size_t options_size;  // sizeof the Options struct make() takes
  std::unique_ptr<Solver> (*make)(const void* options);
};

// A function other than a solver factory: name, typeid(F).name() of its type, address.
struct PluginFunction {
  const char* name;
  const char* type;
  void (*address)();
};

struct Plugin {
  PluginAbiStamp abi;                // first member, never moves
  const char* version;               // areabench version the plugin was built against (kVersion)
  const char* dependency;            // "pagmo2"; a solver plugin's own description
  const SolverPluginEntry* solvers;  // internal plugins: code for light registry entries
  std::size_t n_solvers;
  const PluginFunction* functions;
  std::size_t n_functions;
  // Solver plugins: appends the solvers it registers (null: it registers none).
  void (*register_solvers)(std::vector<SolverInfo>& out);
};

namespace plugin_abi_detail {
constexpr std::uint64_t fnv1a(std::uint64_t h, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) h = (h ^ ((v >> (8 * i)) & 0xff)) * 0x100000001b3ULL;
  return h;
}
}  // namespace plugin_abi_detail

// What each layout figure is, for messages.
inline constexpr std::array<const char*, kPluginLayoutFields> kPluginLayoutNames = {"sizeof(void*)",
                                                                                    "sizeof(long)",
                                                                                    "sizeof(long double)",
                                                                                    "standard library (1 libstdc++, 2 libc++)",
                                                                                    "sizeof(std::string)",
                                                                                    "sizeof(std::vector<double>)",
                                                                                    "sizeof(std::map<std::string, double>)",
                                                                                    "sizeof(std::function<void()>)",
                                                                                    "sizeof(std::unique_ptr<Solver>)",
                                                                                    "sizeof(std::optional<double>)",
                                                                                    "sizeof(PluginAbiStamp)",
                                                                                    "sizeof(Plugin)",
                                                                                    "offsetof(Plugin, version)",
                                                                                    "offsetof(Plugin, solvers)",
                                                                                    "offsetof(Plugin, functions)",
                                                                                    "offsetof(Plugin, register_solvers)",
                                                                                    "sizeof(SolverPluginEntry)",
                                                                                    "offsetof(SolverPluginEntry, make)",
                                                                                    "sizeof(PluginFunction)",
                                                                                    "offsetof(PluginFunction, address)",
                                                                                    "sizeof(Solution)",
                                                                                    "sizeof(Budget)",
                                                                                    "sizeof(ProgressEvent)",
                                                                                    "sizeof(SolveOptions)",
                                                                                    "alignof(SolveOptions)",
                                                                                    "sizeof(SolveSummary)",
                                                                                    "alignof(SolveSummary)",
                                                                                    "sizeof(SolverInfo)",
                                                                                    "sizeof(ParamSpec)",
                                                                                    "sizeof(ObjectiveValue)",
                                                                                    "sizeof(Solver)",
                                                                                    "sizeof(Problem)",
                                                                                    "sizeof(PathProblem)",
                                                                                    "sizeof(ParamProblem)",
                                                                                    "sizeof(ParamVariable)",
                                                                                    "sizeof(Objective)",
                                                                                    "sizeof(IncrementalPathEvaluator)",
                                                                                    "sizeof(PathGraph)",
                                                                                    "sizeof(GraphNode)",
                                                                                    "sizeof(Instance)",
                                                                                    "sizeof(Section)",
                                                                                    "sizeof(SvpPrior)",
                                                                                    "sizeof(Auv)",
                                                                                    "sizeof(Acoustics)",
                                                                                    "sizeof(YoyoSpec)",
                                                                                    "sizeof(RoutingSpec)",
                                                                                    "sizeof(SolveStatus)",
                                                                                    "sizeof(DecisionSpace)"};

constexpr PluginLayout plugin_layout() {
#if defined(_LIBCPP_VERSION)
  constexpr std::uint64_t stdlib = 2;
#else
  constexpr std::uint64_t stdlib = 1;
#endif
  return {sizeof(void*),
          sizeof(long),
          sizeof(long double),
          stdlib,
          sizeof(std::string),
          sizeof(std::vector<double>),
          sizeof(std::map<std::string, double>),
          sizeof(std::function<void()>),
          sizeof(std::unique_ptr<Solver>),
          sizeof(std::optional<double>),
          sizeof(PluginAbiStamp),
          sizeof(Plugin),
          offsetof(Plugin, version),
          offsetof(Plugin, solvers),
          offsetof(Plugin, functions),
          offsetof(Plugin, register_solvers),
          sizeof(SolverPluginEntry),
          offsetof(SolverPluginEntry, make),
          sizeof(PluginFunction),
          offsetof(PluginFunction, address),
          sizeof(Solution),
          sizeof(Budget),
          sizeof(ProgressEvent),
          sizeof(SolveOptions),
          alignof(SolveOptions),
          sizeof(SolveSummary),
          alignof(SolveSummary),
          sizeof(SolverInfo),
          sizeof(ParamSpec),
          sizeof(ObjectiveValue),
          sizeof(Solver),
          sizeof(Problem),
          sizeof(PathProblem),
          sizeof(ParamProblem),
          sizeof(ParamVariable),
          sizeof(Objective),
          sizeof(IncrementalPathEvaluator),
          sizeof(PathGraph),
          sizeof(GraphNode),
          sizeof(Instance),
          sizeof(Section),
          sizeof(SvpPrior),
          sizeof(Auv),
          sizeof(Acoustics),
          sizeof(YoyoSpec),
          sizeof(RoutingSpec),
          sizeof(SolveStatus),
          sizeof(DecisionSpace)};
}

// FNV-1a over the layout record: one number to record beside the version.
constexpr std::uint64_t plugin_layout_digest(const PluginLayout& l) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const std::uint64_t v : l) h = plugin_abi_detail::fnv1a(h, v);
  return h;
}

// The stamp of this build, first member of every table.
constexpr PluginAbiStamp plugin_abi_stamp() {
  PluginAbiStamp s{kPluginMagic, kPluginAbiMajor, kPluginAbiMinor, static_cast<std::uint32_t>(kPluginLayoutFields), {}};
  const PluginLayout l = plugin_layout();
  for (std::size_t i = 0; i < kPluginLayoutFields; ++i) s.layout[i] = l[i];
  return s;
}
inline constexpr PluginAbiStamp kPluginAbi = plugin_abi_stamp();

// "2.0", for messages.
std::string plugin_abi_text(std::uint32_t major, std::uint32_t minor);

class PluginError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Refuses (PluginError naming the file and what is wrong) a file that is not a complete ELF
// shared object of this machine: too short, another class or machine, a program header, section
// header table or segment that reaches past the end of the file (a truncated or half-written
// copy, which dlopen() would map and then die on with SIGBUS). `user` as in load_plugin.
void check_plugin_file(const std::string& path, const std::string& user);

// The folders searched for plugins, in order (see above; an unset variable is left out).
std::vector<std::string> plugin_search_path();

// Loads areabench_plugin_<plugin>.so once per process (thread-safe) and returns its table; `user`
// names what needs it in messages ("solver 'ga'", "NetCDF import"). Throws PluginError when the
// file is missing, does not load, is not an areabench plugin or has another ABI.
const Plugin& load_plugin(const std::string& plugin, const std::string& user);
// The same against an explicit list of folders (not cached).
const Plugin& load_plugin(const std::string& plugin, const std::string& user, const std::vector<std::string>& folders);

// Loads the solver plugin `file` and adds its solvers to `registry` (a file whose solvers
// `registry` already holds, by canonical path, is a no-op), each with SolverInfo::plugin = the file. PluginError
// when the file is missing, is not a complete shared object, is not a plugin, has another ABI,
// registers no solver, or registers a name `registry` already holds. Not thread-safe: call it
// before solvers run (command-line parsing, suite loading).
void load_solver_plugin(const std::string& file, Registry<SolverInfo>& registry);
// Every areabench_solver_*.so in the folders of $AREABENCH_PLUGIN_DIR, by load_solver_plugin.
void load_solver_plugin_dir(Registry<SolverInfo>& registry);
// File name rule of solver plugins found in $AREABENCH_PLUGIN_DIR.
bool is_solver_plugin_file_name(const std::string& name);

// The plugin's entry for `solver`; PluginError also when the plugin does not provide it or was
// built with another Options layout.
const SolverPluginEntry& solver_plugin_entry(const std::string& plugin, const std::string& solver, std::size_t options_size);
const SolverPluginEntry& solver_plugin_entry(const std::string& plugin, const std::string& solver, std::size_t options_size,
                                             const std::vector<std::string>& folders);

// The plugin's function `name` of type F; PluginError when it is missing or has another type.
void (*plugin_function_address(const std::string& plugin, const std::string& name, const char* type, const std::string& user))();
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

// In a solver plugin: the whole entry point, given a description and a function
// void f(std::vector<areabench::SolverInfo>& out) that appends the solvers (solvers/README.md):
//   AREABENCH_SOLVER_PLUGIN("random paths, example", register_my_solvers)
#define AREABENCH_SOLVER_PLUGIN(description, register_function)                                                              \
  AREABENCH_PLUGIN_EXPORT const areabench::Plugin* areabench_plugin() {                                                      \
    static const areabench::Plugin plugin{areabench::kPluginAbi, areabench::kVersion, (description), nullptr, 0, nullptr, 0, \
                                          &(register_function)};                                                             \
    return &plugin;                                                                                                          \
  }
