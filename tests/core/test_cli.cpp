// End-to-end tests of the areabench binary: exit codes, messages, JSON contract.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <sys/stat.h>
#include <vector>

#include "helpers.hpp"
#include "scratch.hpp"

namespace {

struct Result {
  int code;
  std::string out;
};

Result run(const std::string& args, bool merge_stderr = true) {
  const auto c = areabench::test::capture(std::string(AREABENCH_CLI) + " " + args + (merge_stderr ? " 2>&1" : " 2>/dev/null"));
  return {c.code, c.out};
}

std::string inst(const char* name) { return areabench::test::instance_path(name); }

std::string write_tmp(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / name;
  std::ofstream(p) << text;
  return p.string();
}

TEST(Cli, GraphJsonContract) {
  const Result r = run("graph " + inst("fig7-10.json") + " --json", false);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["nodes"], 17);
  EXPECT_EQ(j["arcs"], 46);
  EXPECT_EQ(j["paths"], 139);
}

TEST(Cli, PathCountBecomesAStringWhenNotExactAsDouble) {
  std::string t = areabench::test::tiny_instance_text();
  // 5 levels, all reachable per stage, 400 stages of 5 m: 5^400 paths.
  t.replace(t.find("\"max_pitch_deg\": 2"), 18, "\"max_pitch_deg\": 85");
  t.replace(t.find("\"stage_spacing_m\": 500"), 22, "\"stage_spacing_m\": 5");
  const Result r = run("graph " + write_tmp("areabench_big.json", t) + " --json", false);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j["paths"].is_string());
  EXPECT_EQ(j["paths"].get<std::string>().size(), 280u);  // 5^400 has 280 digits
}

TEST(Cli, ValidateAndBadInput) {
  EXPECT_EQ(run("validate " + inst("mb06-b5.json")).code, 0);
  const std::string ok = areabench::test::tiny_instance_text();
  struct Case {
    std::string text, field;
  };
  auto sub = [&](const std::string& a, const std::string& b) {
    std::string s = ok;
    s.replace(s.find(a), a.size(), b);
    return s;
  };
  const std::vector<Case> cases = {
      {"{ not json", "(document)"},
      {sub("\"Lz_m\": 5.000000,", ""), "svp.Lz_m"},
      {sub("\"max_pitch_deg\": 2", "\"max_pitch_deg\": \"steep\""), "auv.max_pitch_deg"},
      {sub("\"range_step_m\": 125", "\"range_step_m\": -125"), "oa_grid.range_step_m"},
      {sub("\"depth_min_m\": 5", "\"depth_min_m\": 50"), "auv.depth_max_m"},
  };
  int i = 0;
  for (const auto& c : cases) {
    const std::string f = write_tmp("areabench_bad" + std::to_string(i++) + ".json", c.text);
    const Result r = run("validate " + f);
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(r.out.find(f), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(c.field), std::string::npos) << r.out;
  }
  EXPECT_EQ(run("validate /nonexistent/x.json").code, 2);
}

TEST(Cli, EvaluateAndSolveAgree) {
  const Result s = run("solve " + inst("small.json") + " --solver exhaustive --json", false);
  ASSERT_EQ(s.code, 0) << s.out;
  const auto js = nlohmann::json::parse(s.out);
  EXPECT_EQ(js["status"], "optimal");
  EXPECT_EQ(js["solver"], "exhaustive");
  EXPECT_GT(js["evaluations"].get<long long>(), 4000);
  EXPECT_GE(js["wall_s"].get<double>(), 0);
  std::string path;
  for (const auto& z : js["path_m"]) {
    if (!path.empty()) path += ',';
    path += std::to_string(z.get<double>());
  }
  const Result e = run("evaluate " + inst("small.json") + " --path " + path + " --json", false);
  ASSERT_EQ(e.code, 0) << e.out;
  const auto je = nlohmann::json::parse(e.out);
  const double a = js["objectives"]["svp_variance.reduction"]["value"], b = je["objectives"]["svp_variance.reduction"]["value"];
  EXPECT_NEAR(a, b, 1e-9 * a);
  EXPECT_EQ(je["objectives"]["svp_variance.reduction"]["unit"], "(m/s)^2*m^2");
  // Maps: one prior and one posterior σ per SVP point in the water, posterior <= prior.
  const Result m = run("evaluate " + inst("small.json") + " --path " + path + " --json --maps", false);
  const auto jm = nlohmann::json::parse(m.out)["maps"];
  ASSERT_EQ(jm["prior_sigma_m_s"].size(), jm["posterior_sigma_m_s"].size());
  for (size_t i = 0; i < jm["prior_sigma_m_s"].size(); ++i)
    EXPECT_LE(jm["posterior_sigma_m_s"][i].get<double>(), jm["prior_sigma_m_s"][i].get<double>() + 1e-12);
  // The grid form holds the same values at (depth, range) of each flat point, null elsewhere.
  const auto& g = jm["grid"];
  const auto& rr = g["range_m"];
  const auto& zz = g["depth_m"];
  size_t filled = 0;
  for (size_t iz = 0; iz < zz.size(); ++iz)
    for (size_t ir = 0; ir < rr.size(); ++ir) filled += g["prior_sigma_m_s"][iz][ir].is_null() ? 0 : 1;
  EXPECT_EQ(filled, jm["prior_sigma_m_s"].size());
  for (size_t i = 0; i < jm["prior_sigma_m_s"].size(); ++i) {
    const double r = jm["svp_points"]["range_m"][i], z = jm["svp_points"]["depth_m"][i];
    size_t ir = 0, iz = 0;
    while (ir < rr.size() && rr[ir].get<double>() != r) ++ir;
    while (iz < zz.size() && zz[iz].get<double>() != z) ++iz;
    ASSERT_LT(ir, rr.size());
    ASSERT_LT(iz, zz.size());
    EXPECT_EQ(g["posterior_sigma_m_s"][iz][ir].get<double>(), jm["posterior_sigma_m_s"][i].get<double>());
  }
  // --maps without --json used to be ignored silently: now an error naming the fix.
  const Result nm = run("evaluate " + inst("small.json") + " --path " + path + " --maps");
  EXPECT_EQ(nm.code, 2);
  EXPECT_NE(nm.out.find("--json"), std::string::npos) << nm.out;
}

// main.cpp sets up only the command being run (its table name must be the name its adder adds):
// every subcommand of the full help is reachable alone, with its own help and its subcommands.
TEST(Cli, EachCommandSetsUpAlone) {
  const Result all = run("--help", false);
  ASSERT_EQ(all.code, 0) << all.out;
  const auto at = all.out.find("Subcommands:\n");
  ASSERT_NE(at, std::string::npos) << all.out;
  std::vector<std::string> names;
  std::istringstream lines(all.out.substr(at + 13));
  for (std::string line; std::getline(lines, line) && line.rfind("  ", 0) == 0;) names.push_back(line.substr(2, line.find(' ', 2) - 2));
  ASSERT_GE(names.size(), 16u) << all.out;
  for (const auto& name : names) {
    const Result r = run(name + " --help", false);
    EXPECT_EQ(r.code, 0) << name << ": " << r.out;
    EXPECT_NE(r.out.find(name), std::string::npos) << name << ": " << r.out;
  }
  // A group keeps every member (export: runs from one adder, waypoints and ram-in from another).
  const Result ex = run("export --help", false);
  for (const char* sub : {"runs", "waypoints", "ram-in"}) EXPECT_NE(ex.out.find(sub), std::string::npos) << ex.out;
  // --plugin's FILE is not the command name; an unknown word still lists every command.
  const Result bad = run("--plugin /nonexistent.so tl --help");
  EXPECT_EQ(bad.code, 0) << bad.out;  // help exits before the plugins load
  const Result unknown = run("frobnicate");
  EXPECT_EQ(unknown.code, 2) << unknown.out;
}

TEST(Cli, VersionNamesTheBuildCommit) {
  const Result v = run("--version", false);
  ASSERT_EQ(v.code, 0);
  EXPECT_EQ(v.out.rfind("areabench 0.", 0), 0u) << v.out;
  EXPECT_NE(v.out.find("(commit "), std::string::npos) << v.out;
}

TEST(Cli, NumbersInMessagesAsAPersonWritesThem) {
  // Too few waypoints: the message names the stage spacing, 500 m, not "500.000000 m".
  const Result r = run("evaluate " + inst("small.json") + " --path 5,25");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("m stage"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("00000 m"), std::string::npos) << r.out;
}

TEST(Cli, TlOutputFilesAreWorldReadable) {
  const auto dir = std::filesystem::temp_directory_path() / "areabench_tl_mode";
  std::filesystem::create_directories(dir);
  const std::string line = (dir / "tl.line").string(), grid = (dir / "tl.grid").string();
  const Result r = run("tl --ram-in " + std::string(AREABENCH_INSTANCES) + "/../tests/pe/data/ram.in --line " + line + " --grid " + grid);
  ASSERT_EQ(r.code, 0) << r.out;
  // The mode an ordinary open() gives under the current umask (022: 0644), not mkstemp's 0600.
  const mode_t mask = umask(0);
  umask(mask);
  for (const auto& f : {line, grid}) {
    struct stat st {};
    ASSERT_EQ(stat(f.c_str(), &st), 0) << f;
    EXPECT_EQ(st.st_mode & 0777, 0666 & ~mask) << f;
  }
}

TEST(Cli, InfeasiblePathAndUnknownSolverExitTwo) {
  Result r = run("evaluate " + inst("small.json") + " --path 5,25,65,45,35,25,15");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("segment 2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("pitch"), std::string::npos) << r.out;
  r = run("evaluate " + inst("small.json") + " --path 5,x,65");
  EXPECT_EQ(r.code, 2);
  r = run("solve " + inst("small.json") + " --solver nosuch");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("exhaustive"), std::string::npos) << r.out;
  r = run("solve " + inst("small.json") + " --solver exhaustive:bogus=1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("max_paths"), std::string::npos) << r.out;
  EXPECT_EQ(run("frobnicate").code, 2);
  EXPECT_EQ(run("--help").code, 0);
  EXPECT_EQ(run("solve --help").code, 0);
}

TEST(Cli, ListAndUnsupported) {
  const Result r = run("list solvers --json", false);
  ASSERT_EQ(r.code, 0);
  const auto j = nlohmann::json::parse(r.out);
  bool found = false;
  for (const auto& s : j) found |= s["name"] == "exhaustive";
  EXPECT_TRUE(found);
  const Result u = run("solve " + inst("mb06-b5.json") + " --solver exhaustive --json", false);
  EXPECT_EQ(u.code, 3);  // distinct exit code, the JSON result is still printed
  EXPECT_EQ(nlohmann::json::parse(u.out)["status"], "unsupported");
}

}  // namespace
