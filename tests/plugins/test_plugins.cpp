// Plugins: the heavy libraries (pagmo2, OMPL, Ipopt, NLopt; NetCDF, MPI) are mapped only once one
// of their solvers is made (or a NetCDF file read, or MPI started); the registry's light entries,
// `list` and every other command load none of them; a missing or incompatible plugin is refused
// with what needed it, the file and the fix (exit 2). Solver plugins (tests/plugins/CMakeLists.txt
// lists the variants) register solvers that run like built-ins; the versioned ABI loads a plugin
// built against headers with other comments and refuses another major, a newer minor, another
// layout and a clashing name; a truncated copy is refused before it is mapped.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <vector>

#include "areabench/instance.hpp"
#include "areabench/plugin.hpp"
#include "areabench/registry.hpp"
#include "areabench/solvers/ga.hpp"
#include "scratch.hpp"

namespace areabench {
namespace solvers {
SolverInfo hill_climb_info();  // examples/in_tree/hill_climb.cpp, compiled into this test
}
namespace {

namespace fs = std::filesystem;

const char* const kHeavy[] = {"libpagmo", "libompl", "libipopt", "libnlopt", "libnetcdf", "libmpi", "areabench_plugin_"};

std::string mapped() {
  std::ifstream f("/proc/self/maps");
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const PluginError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no PluginError";
  return "";
}

std::string instance(const char* name) { return std::string(AREABENCH_INSTANCES) + "/" + name; }

TEST(Plugins, RegistryListAndLightSolversLoadNone) {
  // What `list solvers` reads, and making and running a solver without a heavy dependency.
  size_t n = 0;
  for (const auto& info : solver_registry().all()) n += info.params.size() + info.spaces.size();
  EXPECT_GT(n, 0u);
  auto problem = make_problem("svp_path", load_instance(instance("small.json")));
  const SolveSummary s = make_solver("lookback:n=1")->solve(*problem, {});
  EXPECT_EQ(s.status, SolveStatus::Feasible) << s.message;
  EXPECT_TRUE(loaded_plugins().empty());
  const std::string maps = mapped();
  for (const char* lib : kHeavy) EXPECT_EQ(maps.find(lib), std::string::npos) << lib << " is mapped";
}

TEST(Plugins, MakingGaLoadsThePagmoPluginOnly) {
  if (!AREABENCH_TEST_WITH_PAGMO) GTEST_SKIP() << "built without pagmo2";
  auto solver = make_solver("ga:pop=10");
  ASSERT_EQ(loaded_plugins().size(), 1u);
  EXPECT_EQ(fs::path(loaded_plugins()[0]).filename(), "areabench_plugin_pagmo.so");
  const std::string maps = mapped();
  EXPECT_NE(maps.find("libpagmo"), std::string::npos);
  for (const char* lib : {"libompl", "libipopt", "libnlopt"}) EXPECT_EQ(maps.find(lib), std::string::npos) << lib;
  // The plugin's solver works on the host's problem (dynamic_cast and the objective across the
  // boundary) and a second make reuses the loaded plugin.
  auto problem = make_problem("svp_path", load_instance(instance("small.json")));
  SolveOptions o;
  o.budget.max_evaluations = 50;
  const SolveSummary s = solver->solve(*problem, o);
  EXPECT_FALSE(s.solution.empty()) << s.message;
  EXPECT_GT(s.evaluations, 0);
  EXPECT_LE(s.evaluations, 50);
  make_solver("ga_mixed");
  EXPECT_EQ(loaded_plugins().size(), 1u);
}

TEST(Plugins, LightParameterChecksRunBeforeThePluginLoads) {
  if (!AREABENCH_TEST_WITH_PAGMO) GTEST_SKIP() << "built without pagmo2";
  try {
    make_solver("ga:tournament=50,pop=40");  // a light ParamSet check
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "ga: tournament = 50 exceeds pop = 40");
  }
  EXPECT_TRUE(loaded_plugins().empty());  // refused before the plugin is needed
}

TEST(Plugins, SearchPathStartsWithTheVariableThenTheBuildTree) {
  // A ':'-separated list, in order; empty entries skipped, a repeated folder once.
  ::setenv("AREABENCH_PLUGIN_DIR", ":/some/where::/other/place:/some/where:", 1);
  const auto dirs = plugin_search_path();
  ::unsetenv("AREABENCH_PLUGIN_DIR");
  ASSERT_GE(dirs.size(), 4u);
  EXPECT_EQ(dirs[0], "/some/where");
  EXPECT_EQ(dirs[1], "/other/place");
  EXPECT_NE(dirs[2], "/some/where");
  // This test binary lives in the build tree: the build's plugin folder is searched.
  bool build = false;
  for (const auto& d : dirs) build = build || fs::exists(fs::path(d) / "areabench_plugin_pagmo.so");
  if (AREABENCH_TEST_WITH_PAGMO) {
    EXPECT_TRUE(build);
  }
  EXPECT_EQ(plugin_search_path().front(), dirs[2]);  // unset: the variable is left out
  ::setenv("AREABENCH_PLUGIN_DIR", "/one", 1);  // a single folder, as before lists
  EXPECT_EQ(plugin_search_path().front(), "/one");
  ::unsetenv("AREABENCH_PLUGIN_DIR");
}

TEST(Plugins, MissingPluginNamesSolverFilesAndFix) {
  const std::string m = message_of([] { solver_plugin_entry("pagmo", "ga", sizeof(solvers::GaOptions), {"/nowhere/a", "/nowhere/b"}); });
  EXPECT_NE(m.find("solver 'ga' is not available"), std::string::npos) << m;
  EXPECT_NE(m.find("/nowhere/a/areabench_plugin_pagmo.so, /nowhere/b/areabench_plugin_pagmo.so"), std::string::npos) << m;
  EXPECT_NE(m.find("AREABENCH_PLUGIN_DIR"), std::string::npos) << m;
  EXPECT_NE(m.find("areabench_plugin_pagmo"), std::string::npos) << m;
}

TEST(Plugins, FileThatIsNotALibraryIsRefused) {
  const fs::path dir = fs::path(AREABENCH_TEST_SCRATCH) / "junk";
  fs::create_directories(dir);
  std::ofstream(dir / "areabench_plugin_pagmo.so") << "not an ELF file, but longer than an ELF header is: 64 bytes or more\n";
  const std::string m = message_of([&] { solver_plugin_entry("pagmo", "ga", sizeof(solvers::GaOptions), {dir.string()}); });
  EXPECT_NE(m.find("solver 'ga' is not available: the plugin " + (dir / "areabench_plugin_pagmo.so").string() +
                   " is not a complete shared library of this machine: no ELF signature"),
            std::string::npos)
      << m;
}

TEST(Plugins, OtherMajorIsRefusedNamingBothVersions) {
  // The bad plugin's stamp carries the next major version.
  const std::string m = message_of([] { solver_plugin_entry("pagmo", "ga", sizeof(solvers::GaOptions), {AREABENCH_BAD_ABI_DIR}); });
  const std::string ours = plugin_abi_text(kPluginAbiMajor, kPluginAbiMinor);
  const std::string theirs = plugin_abi_text(kPluginAbiMajor + 1, kPluginAbiMinor);
  EXPECT_NE(m.find(std::string(AREABENCH_BAD_ABI_DIR) + "/areabench_plugin_pagmo.so is refused: it was built for plugin ABI " +
                   theirs + ", this areabench " + kVersion + " has plugin ABI " + ours + " (another major version"),
            std::string::npos)
      << m;
}

TEST(Plugins, AbiStampIsVersionAndLayout) {
  EXPECT_EQ(plugin_abi_text(2, 0), "2.0");
  EXPECT_EQ(kPluginAbi.magic, kPluginMagic);
  EXPECT_EQ(kPluginAbi.major, kPluginAbiMajor);
  EXPECT_EQ(kPluginAbi.minor, kPluginAbiMinor);
  EXPECT_EQ(kPluginAbi.n_layout, kPluginLayoutFields);
  // The stamp is the first member, at a fixed offset, and holds the layout record.
  EXPECT_EQ(offsetof(Plugin, abi), 0u);
  EXPECT_EQ(offsetof(PluginAbiStamp, layout), 16u);
  const PluginLayout l = plugin_layout();
  for (size_t i = 0; i < kPluginLayoutFields; ++i) EXPECT_EQ(kPluginAbi.layout[i], l[i]) << kPluginLayoutNames[i];
  EXPECT_EQ(l[23], sizeof(SolveOptions));
  EXPECT_STREQ(kPluginLayoutNames[23], "sizeof(SolveOptions)");
  EXPECT_EQ(l[25], sizeof(SolveSummary));
  EXPECT_STREQ(kPluginLayoutNames[25], "sizeof(SolveSummary)");
  // The record the version was recorded with is this build's (plugin_abi_guard.cpp compiles it).
  EXPECT_EQ(plugin_layout_digest(l), std::end(kPluginAbiHistory)[-1].layout_digest);
  PluginLayout other = l;
  other[23] += 8;
  EXPECT_NE(plugin_layout_digest(other), plugin_layout_digest(l));
}

TEST(Plugins, FunctionOfAnotherTypeIsRefused) {
  if (!AREABENCH_TEST_WITH_NETCDF) GTEST_SKIP() << "built without the NetCDF plugin, the probe of this test";
  using Wrong = int(int);
  const std::string m = message_of([] { plugin_function<Wrong>("netcdf", "read_gridded", "NetCDF import"); });
  EXPECT_NE(m.find("NetCDF import is not available: the plugin "), std::string::npos) << m;
  EXPECT_NE(m.find("areabench_plugin_netcdf.so (areabench "), std::string::npos) << m;
  EXPECT_NE(m.find("built with another type of read_gridded"), std::string::npos) << m;
  const std::string n = message_of([] { plugin_function<Wrong>("netcdf", "write_gridded", "NetCDF export"); });
  EXPECT_NE(n.find("has no function write_gridded"), std::string::npos) << n;
}

TEST(Plugins, OtherOptionsLayoutAndUnknownSolverAreRefused) {
  if (!AREABENCH_TEST_WITH_PAGMO) GTEST_SKIP() << "built without pagmo2";
  const auto dirs = plugin_search_path();
  const std::string m = message_of([&] { solver_plugin_entry("pagmo", "ga", sizeof(solvers::GaOptions) + 8, dirs); });
  EXPECT_NE(m.find("another definition of the 'ga' options"), std::string::npos) << m;
  const std::string u = message_of([&] { solver_plugin_entry("pagmo", "lookback", 8, dirs); });
  EXPECT_NE(u.find("does not provide it (it provides: ga, ga_mixed)"), std::string::npos) << u;
}

// --- solver plugins ---------------------------------------------------------------------------

std::string test_plugin(const std::string& folder, const std::string& file = "areabench_solver_test.so") {
  return std::string(AREABENCH_TEST_PLUGINS) + "/" + folder + "/" + file;
}

Registry<SolverInfo> builtins() {
  Registry<SolverInfo> r("solver");
  register_builtin_solvers(r);
  return r;
}

std::string load_message(const std::string& file) {
  Registry<SolverInfo> r = builtins();
  return message_of([&] { load_solver_plugin(file, r); });
}

// Solves small.json's svp_path with the registry's solver `name`; the summary.
SolveSummary solve_with(Registry<SolverInfo>& r, const std::string& name, const Params& params = {}) {
  const SolverInfo* info = r.find(name);
  if (!info) {
    ADD_FAILURE() << name << " not registered";
    return {};
  }
  auto problem = make_problem("svp_path", load_instance(instance("small.json")));
  auto solver = info->make(params.owner().empty() ? Params(name, info->params, {}) : params);
  SolveSummary s = solver->solve(*problem, {});
  // The value the solver reports is the problem's own objective of its solution.
  if (!s.solution.empty()) {
    auto fresh = make_problem("svp_path", load_instance(instance("small.json")));
    const auto figures = fresh->report(s.solution);
    EXPECT_FALSE(figures.empty());
  }
  return s;
}

TEST(SolverPlugins, RegisteredSolverRunsLikeABuiltIn) {
  Registry<SolverInfo> r = builtins();
  const size_t before = r.all().size();
  load_solver_plugin(test_plugin("ok"), r);
  ASSERT_EQ(r.all().size(), before + 1);
  const SolverInfo* info = r.find("test_descend");
  ASSERT_NE(info, nullptr);
  EXPECT_EQ(info->plugin, fs::canonical(test_plugin("ok")).string());
  ASSERT_EQ(info->params.size(), 1u);
  EXPECT_EQ(info->params[0].name, "deepest");
  EXPECT_EQ(info->params[0].default_value, "true");
  const SolveSummary s = solve_with(r, "test_descend");
  EXPECT_EQ(s.status, SolveStatus::Feasible) << s.message;
  EXPECT_GT(s.evaluations, 0);
  ASSERT_FALSE(s.solution.depths_m.empty());
  // Its ParamSet checks values as a built-in's does, naming the owner and the key.
  try {
    Params(info->name, info->params, {{"deepest", "maybe"}});
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("test_descend:deepest"), std::string::npos) << e.what();
  }
  // A second load of the same file is a no-op; the loader lists it.
  load_solver_plugin(test_plugin("ok"), r);
  EXPECT_EQ(r.all().size(), before + 1);
  const auto loaded = loaded_plugins();
  EXPECT_NE(std::find(loaded.begin(), loaded.end(), info->plugin), loaded.end());
}

TEST(SolverPlugins, PluginBuiltAgainstCommentEditedHeadersLoads) {
  // Compiled against a copy of the headers with other comments and one more non-virtual
  // function: the ABI version and the layout are unchanged, so it loads and solves.
  Registry<SolverInfo> r = builtins();
  load_solver_plugin(test_plugin("comment_edit"), r);
  const SolveSummary s = solve_with(r, "test_descend");
  EXPECT_EQ(s.status, SolveStatus::Feasible) << s.message;
  // The same solver as the plugin built against this build's headers: the same answer.
  Registry<SolverInfo> r2 = builtins();
  load_solver_plugin(test_plugin("ok"), r2);
  EXPECT_EQ(solve_with(r2, "test_descend").solution.depths_m, s.solution.depths_m);
}

TEST(SolverPlugins, IncompatibleOnesAreRefusedNamingVersions) {
  const std::string ours = plugin_abi_text(kPluginAbiMajor, kPluginAbiMinor);
  std::string m = load_message(test_plugin("major"));
  EXPECT_NE(m.find("is refused: it was built for plugin ABI " + plugin_abi_text(kPluginAbiMajor + 1, kPluginAbiMinor) +
                   ", this areabench " + kVersion + " has plugin ABI " + ours),
            std::string::npos)
      << m;
  m = load_message(test_plugin("minor"));
  EXPECT_NE(m.find("built for plugin ABI " + plugin_abi_text(kPluginAbiMajor, kPluginAbiMinor + 1) +
                   ", newer than this areabench " + kVersion + "'s plugin ABI " + ours),
            std::string::npos)
      << m;
  // Headers whose SolveOptions gained a member without a version bump: the layout check names
  // the figure and both values.
  m = load_message(test_plugin("layout_edit"));
  EXPECT_NE(m.find("but with another layout: sizeof(SolveOptions) is " + std::to_string(sizeof(SolveOptions) + 8) +
                   " in the plugin and " + std::to_string(sizeof(SolveOptions))),
            std::string::npos)
      << m;
  m = load_message(test_plugin("clash"));
  EXPECT_NE(m.find("registers the solver 'lookback', a name of a built-in solver"), std::string::npos) << m;
  // An internal plugin registers nothing: not a solver plugin.
  m = load_message(std::string(AREABENCH_BAD_ABI_DIR) + "/areabench_plugin_pagmo.so");
  EXPECT_NE(m.find("is refused"), std::string::npos) << m;
  m = load_message("/nowhere/areabench_solver_x.so");
  EXPECT_NE(m.find("the solver plugin /nowhere/areabench_solver_x.so is not available: the file does not exist"),
            std::string::npos)
      << m;
}

TEST(SolverPlugins, FileNameRule) {
  EXPECT_TRUE(is_solver_plugin_file_name("areabench_solver_random_path.so"));
  EXPECT_FALSE(is_solver_plugin_file_name("areabench_solver_.so"));
  EXPECT_FALSE(is_solver_plugin_file_name("areabench_plugin_pagmo.so"));
  EXPECT_FALSE(is_solver_plugin_file_name("areabench_solver_x.so.1"));
  EXPECT_FALSE(is_solver_plugin_file_name("libareabench_solver_x.so"));
}

// Copies `from` to `to` cut to `size` bytes.
void truncated_copy(const std::string& from, const fs::path& to, std::uintmax_t size) {
  fs::create_directories(to.parent_path());
  fs::copy_file(from, to, fs::copy_options::overwrite_existing);
  fs::resize_file(to, size);
}

std::vector<std::uintmax_t> cut_points(std::uintmax_t size) {
  return {0, 1, 4, 63, 64, 65, 200, 1000, 4096, size / 4, size / 2, (3 * size) / 4, size - 4096, size - 100, size - 1};
}

TEST(SolverPlugins, TruncatedCopiesAreRefusedBeforeMapping) {
  // Each cut of a real plugin: refused by the file check (never mapped), in a child process so
  // that a signal would show as one.
  const std::string good = test_plugin("ok");
  const auto size = fs::file_size(good);
  ASSERT_GT(size, 8192u);
  EXPECT_NO_THROW(check_plugin_file(good, "test"));
  const fs::path dir = fs::path(AREABENCH_TEST_SCRATCH) / "truncated";
  for (const auto cut : cut_points(size)) {
    const fs::path f = dir / ("areabench_solver_cut" + std::to_string(cut) + ".so");
    truncated_copy(good, f, cut);
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      Registry<SolverInfo> r("solver");
      try {
        load_solver_plugin(f.string(), r);
      } catch (const PluginError& e) {
        _exit(std::string(e.what()).find("is not a complete shared library") != std::string::npos ? 2 : 3);
      } catch (...) {
        _exit(4);
      }
      _exit(0);
    }
    int st = 0;
    waitpid(pid, &st, 0);
    EXPECT_TRUE(WIFEXITED(st)) << "cut at " << cut << " of " << size << ": signal " << (WIFSIGNALED(st) ? WTERMSIG(st) : 0);
    if (WIFEXITED(st)) {
      EXPECT_EQ(WEXITSTATUS(st), 2) << "cut at " << cut << " of " << size;
    }
  }
}

TEST(InTreeExample, HillClimbRegistersAndReachesTheExhaustiveOptimum) {
  // solvers/README.md's in-tree example, registered as solvers/registry.cpp would.
  Registry<SolverInfo> r = builtins();
  r.add(solvers::hill_climb_info());
  const SolverInfo* info = r.find("hill_climb");
  ASSERT_NE(info, nullptr);
  EXPECT_TRUE(info->stochastic);
  EXPECT_TRUE(info->plugin.empty());
  auto problem = make_problem("svp_path", load_instance(instance("small.json")));
  const SolveSummary best = make_solver("exhaustive")->solve(*problem, {});
  ASSERT_EQ(best.status, SolveStatus::Optimal);
  const double optimum = problem->objective().evaluate(best.solution);
  SolveOptions o;
  o.seed = 5;
  auto hc = info->make(Params("hill_climb", info->params, {{"restarts", "30"}}));
  const SolveSummary s = hc->solve(*problem, o);
  ASSERT_EQ(s.status, SolveStatus::Feasible) << s.message;
  EXPECT_NO_THROW(problem->check(s.solution));
  EXPECT_DOUBLE_EQ(problem->objective().evaluate(s.solution), optimum);
  // The evaluation budget stops it: exactly that many evaluations, status timeout.
  o.budget.max_evaluations = 7;
  const SolveSummary cut = info->make(Params("hill_climb", info->params, {}))->solve(*problem, o);
  EXPECT_EQ(cut.status, SolveStatus::Timeout);
  EXPECT_EQ(cut.evaluations, 7);
  EXPECT_THROW(Params("hill_climb", info->params, {{"restarts", "0"}}), std::invalid_argument);
}

// --- through the command ----------------------------------------------------------------------

struct CliRun {
  int code;
  std::string out;
};

// Runs the command with `env` (VAR=value ...) in front, stdout and stderr merged.
CliRun cli(const std::string& env, const std::string& args) {
  const auto c = areabench::test::capture("env " + env + " " + AREABENCH_CLI + " " + args + " 2>&1");
  return {c.code, c.out};
}

TEST(PluginsCli, CommandsWithoutHeavySolversLoadNoHeavyLibrary) {
  // LD_DEBUG=files lists every object the dynamic loader maps (needed or dlopen()ed).
  for (const std::string& args : std::vector<std::string>{"--version", "validate " + instance("mb06-b5.json"), "list solvers --json",
                                 "evaluate " + instance("small.json") + " --path 5,25,45,65,45,25,5 --json",
                                 "solve " + instance("small.json") + " --solver lookback --json"}) {
    const CliRun r = cli("LD_DEBUG=files", args);
    EXPECT_EQ(r.code, 0) << args << "\n" << r.out.substr(r.out.size() > 2000 ? r.out.size() - 2000 : 0);
    for (const char* lib : kHeavy) EXPECT_EQ(r.out.find(lib), std::string::npos) << args << ": " << lib << " loaded";
  }
}

TEST(PluginsCli, SolveGaLoadsThePluginFromTheBuildTree) {
  if (!AREABENCH_TEST_WITH_PAGMO) GTEST_SKIP() << "built without pagmo2";
  const CliRun r = cli("-u AREABENCH_PLUGIN_DIR LD_DEBUG=files",
                    "solve " + instance("small.json") + " --solver ga:pop=10 --max-evals 60 --json");
  EXPECT_EQ(r.code, 0) << r.out.substr(r.out.size() > 2000 ? r.out.size() - 2000 : 0);
  EXPECT_NE(r.out.find("areabench_plugin_pagmo.so"), std::string::npos);
  EXPECT_NE(r.out.find("libpagmo"), std::string::npos);
  EXPECT_EQ(r.out.find("libompl"), std::string::npos);
}

TEST(PluginsCli, PluginDirIsAListSearchedInOrder) {
  if (!AREABENCH_TEST_WITH_PAGMO) GTEST_SKIP() << "built without pagmo2";
  const std::string solve = "solve " + instance("small.json") + " --solver ga:pop=10 --max-evals 60 --json";
  const std::string good = AREABENCH_TEST_PLUGIN_DIR, bad = AREABENCH_BAD_ABI_DIR;
  // Folders without the file are passed over: the build's plugin, found third in the list.
  CliRun r = cli("LD_DEBUG=files AREABENCH_PLUGIN_DIR=/nowhere/a:/nowhere/b:" + good, solve);
  EXPECT_EQ(r.code, 0) << r.out.substr(r.out.size() > 2000 ? r.out.size() - 2000 : 0);
  EXPECT_NE(r.out.find("file=" + good + "/areabench_plugin_pagmo.so"), std::string::npos);
  // The first file found wins, a later folder is no fallback: good before bad runs, bad first is
  // refused naming the bad file.
  r = cli("AREABENCH_PLUGIN_DIR=" + good + ":" + bad, solve);
  EXPECT_EQ(r.code, 0) << r.out;
  r = cli("AREABENCH_PLUGIN_DIR=" + bad + ":" + good, solve);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(bad + "/areabench_plugin_pagmo.so is refused: it was built for plugin ABI"), std::string::npos) << r.out;
}

TEST(PluginsCli, IncompatiblePluginIsExit2NamingSolverFileAndFix) {
  if (!AREABENCH_TEST_WITH_PAGMO) GTEST_SKIP() << "built without pagmo2";
  const CliRun r = cli(std::string("AREABENCH_PLUGIN_DIR=") + AREABENCH_BAD_ABI_DIR,
                    "solve " + instance("small.json") + " --solver ga");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("areabench: solver 'ga' is not available"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(std::string(AREABENCH_BAD_ABI_DIR) + "/areabench_plugin_pagmo.so"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("AREABENCH_PLUGIN_DIR"), std::string::npos) << r.out;
  // The light entry still lists it: availability is a property of the installation.
  const CliRun l = cli(std::string("AREABENCH_PLUGIN_DIR=") + AREABENCH_BAD_ABI_DIR, "list solvers");
  EXPECT_EQ(l.code, 0);
  EXPECT_NE(l.out.find("ga_mixed"), std::string::npos);
}

TEST(SolverPluginsCli, PluginOptionAndPluginDirRegisterSolvers) {
  const std::string ok = test_plugin("ok");
  const std::string small = instance("small.json");
  // --plugin before or after the subcommand; list shows the file.
  CliRun r = cli("-u AREABENCH_PLUGIN_DIR", "--plugin " + ok + " list solvers --json");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("\"name\": \"test_descend\""), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"plugin\": \"" + fs::canonical(ok).string() + "\""), std::string::npos) << r.out;
  r = cli("-u AREABENCH_PLUGIN_DIR", "solve " + small + " --solver test_descend:deepest=false --plugin " + ok + " --json");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("\"status\": \"feasible\""), std::string::npos) << r.out;
  // Without it the solver is unknown (exit 2), as before.
  r = cli("-u AREABENCH_PLUGIN_DIR", "solve " + small + " --solver test_descend");
  EXPECT_EQ(r.code, 2) << r.out;
  // From AREABENCH_PLUGIN_DIR (areabench_solver_*.so), with and without --plugin naming it too.
  const std::string dir = std::string(AREABENCH_TEST_PLUGINS) + "/ok";
  r = cli("AREABENCH_PLUGIN_DIR=/nowhere:" + dir, "solve " + small + " --solver test_descend --json");
  EXPECT_EQ(r.code, 0) << r.out;
  r = cli("AREABENCH_PLUGIN_DIR=" + dir, "--plugin " + ok + " solve " + small + " --solver test_descend --json");
  EXPECT_EQ(r.code, 0) << r.out;
}

TEST(SolverPluginsCli, RefusalsAreExit2NamingTheFile) {
  const std::string small = instance("small.json");
  for (const std::string folder : {"major", "minor", "layout_edit", "clash"}) {
    const CliRun r = cli("-u AREABENCH_PLUGIN_DIR", "--plugin " + test_plugin(folder) + " solve " + small + " --solver lookback");
    EXPECT_EQ(r.code, 2) << folder << ": " << r.out;
    EXPECT_NE(r.out.find("areabench: the solver plugin " + test_plugin(folder)), std::string::npos) << r.out;
  }
  const CliRun r = cli("-u AREABENCH_PLUGIN_DIR", "--plugin " + test_plugin("major") + " list solvers");
  EXPECT_NE(r.out.find("built for plugin ABI " + plugin_abi_text(kPluginAbiMajor + 1, kPluginAbiMinor) + ", this areabench " +
                       kVersion + " has plugin ABI " + plugin_abi_text(kPluginAbiMajor, kPluginAbiMinor)),
            std::string::npos)
      << r.out;
}

TEST(SolverPluginsCli, TruncatedPluginInPluginDirIsExit2NotASignal) {
  const std::string good = test_plugin("ok");
  const auto size = fs::file_size(good);
  const fs::path dir = fs::path(AREABENCH_TEST_SCRATCH) / "cli_truncated";
  for (const auto cut : {std::uintmax_t{0}, std::uintmax_t{100}, size / 2, size - 1}) {
    fs::remove_all(dir);
    truncated_copy(good, dir / "areabench_solver_half.so", cut);
    const CliRun r = cli("AREABENCH_PLUGIN_DIR=" + dir.string(), "solve " + instance("small.json") + " --solver lookback");
    EXPECT_EQ(r.code, 2) << "cut " << cut << ": " << r.out;
    EXPECT_NE(r.out.find((dir / "areabench_solver_half.so").string() + " is not a complete shared library"), std::string::npos)
        << r.out;
  }
  // An internal plugin cut short: refused when its solver is made, exit 2.
  if (AREABENCH_TEST_WITH_PAGMO) {
    const std::string pagmo = std::string(AREABENCH_TEST_PLUGIN_DIR) + "/areabench_plugin_pagmo.so";
    fs::remove_all(dir);
    truncated_copy(pagmo, dir / "areabench_plugin_pagmo.so", fs::file_size(pagmo) / 2);
    const CliRun r = cli("AREABENCH_PLUGIN_DIR=" + dir.string(), "solve " + instance("small.json") + " --solver ga --max-evals 20");
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(r.out.find("solver 'ga' is not available: the plugin " + (dir / "areabench_plugin_pagmo.so").string() +
                         " is not a complete shared library"),
              std::string::npos)
        << r.out;
  }
}

TEST(SolverPluginsCli, ExamplePluginSolvesWithinTheBudget) {
  // examples/cpp_plugin (random_path), built in tree by areabench_add_solver_plugin.
  const std::string plugin = test_plugin("example", "areabench_solver_random_path.so");
  const std::string args = "solve " + instance("small.json") + " --solver random_path --max-evals 40 --seed 7 --json --plugin " + plugin;
  const CliRun a = cli("-u AREABENCH_PLUGIN_DIR", args);
  ASSERT_EQ(a.code, 0) << a.out;
  EXPECT_NE(a.out.find("\"evaluations\": 40"), std::string::npos) << a.out;
  EXPECT_NE(a.out.find("\"status\": \"timeout\""), std::string::npos) << a.out;  // the evaluation budget stopped it
  // The same seed gives the same path (the wall time aside).
  auto without_wall = [](std::string out) {
    const size_t at = out.find("\"wall_s\"");
    return at == std::string::npos ? out : out.erase(at, out.find('\n', at) - at);
  };
  EXPECT_EQ(without_wall(cli("-u AREABENCH_PLUGIN_DIR", args).out), without_wall(a.out));
}

}  // namespace
}  // namespace areabench
