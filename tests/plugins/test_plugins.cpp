// Plugins: the heavy libraries (pagmo2, OMPL, Ipopt, NLopt; NetCDF, MPI) are mapped only once one
// of their solvers is made (or a NetCDF file read, or MPI started); the registry's light entries,
// `list` and every other command load none of them; a missing or incompatible plugin is refused
// with what needed it, the file and the fix (exit 2).
#include <gtest/gtest.h>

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
  std::ofstream(dir / "areabench_plugin_pagmo.so") << "not an ELF file\n";
  const std::string m = message_of([&] { solver_plugin_entry("pagmo", "ga", sizeof(solvers::GaOptions), {dir.string()}); });
  EXPECT_NE(m.find("solver 'ga' is not available: the plugin " + (dir / "areabench_plugin_pagmo.so").string() +
                   " does not load"),
            std::string::npos)
      << m;
}

TEST(Plugins, OtherAbiIsRefused) {
  // The bad plugin was compiled against headers where make_ga takes its options by value: its
  // fingerprint differs from this build's by computation alone.
  const std::string m = message_of([] { solver_plugin_entry("pagmo", "ga", sizeof(solvers::GaOptions), {AREABENCH_BAD_ABI_DIR}); });
  const std::string tag = "built for plugin ABI 0x";
  const size_t at = m.find(tag);
  ASSERT_NE(at, std::string::npos) << m;
  const std::string theirs = m.substr(at + tag.size() - 2, 18);
  EXPECT_EQ(theirs.size(), 18u) << m;
  EXPECT_NE(theirs, plugin_abi_text(kPluginAbi)) << m;
  EXPECT_NE(m.find("needs ABI " + plugin_abi_text(kPluginAbi) + " (it comes from another build"), std::string::npos) << m;
  EXPECT_NE(m.find(std::string(AREABENCH_BAD_ABI_DIR) + "/areabench_plugin_pagmo.so"), std::string::npos) << m;
}

TEST(Plugins, AbiFingerprintCoversHeadersAndLayout) {
  EXPECT_EQ(plugin_abi_text(0x1234abcdULL), "0x000000001234abcd");
  EXPECT_GT(kPluginHeadersCount, 50);  // every public header: core, io, objectives, problems, solvers, bench
  // Both halves count: another header text or another table layout gives another fingerprint.
  EXPECT_NE(kPluginAbi, plugin_abi_detail::fnv1a(plugin_abi_detail::layout_hash(), kPluginHeadersHash ^ 1));
  EXPECT_NE(kPluginAbi, plugin_abi_detail::fnv1a(plugin_abi_detail::layout_hash() ^ 1, kPluginHeadersHash));
  // The spelled-out function-pointer types enter the layout half.
  using Make = decltype(SolverPluginEntry::make);
  EXPECT_NE(plugin_abi_detail::type_text<Make>(), plugin_abi_detail::type_text<std::unique_ptr<Solver> (*)(void*)>());
  EXPECT_NE(plugin_abi_detail::type_text<Make>().find("areabench::Solver"), std::string_view::npos);
}

TEST(Plugins, FunctionOfAnotherTypeIsRefused) {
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
  EXPECT_NE(r.out.find(bad + "/areabench_plugin_pagmo.so was built for plugin ABI"), std::string::npos) << r.out;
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

}  // namespace
}  // namespace areabench
