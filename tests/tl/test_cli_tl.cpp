// The `areabench tl` subcommand and the TL additions to `areabench evaluate`.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>

#include "helpers.hpp"

namespace {

using json = nlohmann::json;

struct CliRun {
  int code = -1;
  std::string out;     // stdout followed by stderr (messages)
  std::string stdout_;  // stdout alone (JSON output; stderr may announce a Jacobian computation)
};

// Runs the CLI in a scratch working directory with the Jacobian cache there.
CliRun cli(const std::string& args) {
  const std::string dir = ::testing::TempDir() + "/areabench_tl_cli";
  std::filesystem::create_directories(dir);
  const std::string err = dir + "/stderr.txt";
  const std::string cmd = "cd '" + dir + "' && AREABENCH_CACHE_DIR='" + dir + "/cache' '" + std::string(AREABENCH_CLI) + "' " +
                          args + " 2>'" + err + "'";
  CliRun r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.stdout_.append(buf, n);
  const int st = pclose(p);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  std::ifstream e(err);
  r.out = r.stdout_ + std::string(std::istreambuf_iterator<char>(e), std::istreambuf_iterator<char>());
  return r;
}

std::vector<std::pair<double, double>> read_line_file(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::pair<double, double>> v;
  double r, t;
  while (in >> r >> t) v.emplace_back(r, t);
  return v;
}

std::string tmp(const std::string& name) { return ::testing::TempDir() + "/" + name; }

std::string quoted(const std::string& s) {
  std::string q(1, '\'');
  q.append(s);
  q.push_back('\'');
  return q;
}

// RAM users bring ram.in unchanged: RAM's standard test within 0.05 dB mean |ΔTL| of RAM's output.
TEST(TlCli, RamInWritesRamStyleTlLine) {
  const std::string line = tmp("tl_cli_test.line"), grid = tmp("tl_cli_test.grid");
  std::filesystem::remove(line);
  const CliRun r = cli("tl --ram-in '" + std::string(AREABENCH_RAM_STANDARD) + "/ram.in' --line '" + line + "' --grid '" + grid + "'");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto ours = read_line_file(line), ref = read_line_file(std::string(AREABENCH_RAM_STANDARD) + "/tl_ref.line");
  ASSERT_EQ(ours.size(), ref.size());
  double sum = 0;
  for (size_t i = 0; i < ref.size(); ++i) {
    ASSERT_NEAR(ours[i].first, ref[i].first, 1e-3);
    sum += std::abs(ours[i].second - ref[i].second);
  }
  EXPECT_LE(sum / ref.size(), 0.05);
  EXPECT_TRUE(std::filesystem::exists(grid));
}

TEST(TlCli, InstanceFieldJson) {
  const std::string out = tmp("tl_cli_small.json");
  const CliRun r = cli("tl '" + areabench::test::instance_path("small.json") + "' --json --out '" + out + "'");
  ASSERT_EQ(r.code, 0) << r.out;
  const json j = json::parse(r.stdout_);
  const auto& ranges = j["tl_grid"]["ranges_m"];
  const auto& depths = j["tl_grid"]["depths_m"];
  ASSERT_EQ(ranges.size(), 24u);  // 250 m steps to 6 km
  ASSERT_EQ(j["tlr_db"].size(), depths.size());
  ASSERT_EQ(j["tlr_db"][0].size(), ranges.size());
  // Spherical spreading at least: TL >= 20 log10(r) - a few dB of focusing, finite in the water.
  const double tl = j["tl_db"][3][0].get<double>();
  EXPECT_GT(tl, 20 * std::log10(ranges[0].get<double>()) - 10);
  EXPECT_LT(tl, 120);
  // The deepest row is below the 90 m shelf at short range: null there.
  EXPECT_TRUE(j["tlr_db"][depths.size() - 1][0].is_null());
  std::ifstream f(out);
  std::stringstream ss;
  ss << f.rdbuf();
  EXPECT_EQ(json::parse(ss.str()), j);
}

TEST(TlCli, EvaluateRunsLinearByDefaultAndMcOnRequest) {
  const std::string inst = quoted(areabench::test::instance_path("fig7-10.json"));
  const std::string path = " --path 5,15,25,35,35 --json";
  CliRun r = cli("evaluate " + inst + path);
  ASSERT_EQ(r.code, 0) << r.out;
  json j = json::parse(r.stdout_);
  EXPECT_TRUE(j["objectives"].contains("svp_variance.reduction"));
  EXPECT_TRUE(j["objectives"].contains("linear_tl.reduction"));
  EXPECT_FALSE(j["objectives"].contains("mc_tl.posterior"));
  EXPECT_EQ(j["objectives"]["linear_tl.reduction"]["unit"], "dB^2*m^2");
  const double lin_tlr = j["objectives"]["linear_tl.reduction"]["value"].get<double>();

  r = cli("evaluate " + inst + path + " --objective mc_tl:truths=2,realizations=6 --objective linear_tl:field=tl --tl-maps --tl-maps-mc 6");
  ASSERT_EQ(r.code, 0) << r.out;
  j = json::parse(r.stdout_);
  EXPECT_GT(j["objectives"]["mc_tl.posterior"]["value"].get<double>(), 0.0);
  EXPECT_EQ(j["objectives"]["mc_tl.pe_runs"]["value"].get<double>(), 12.0);
  // linear_tl given explicitly replaces the default one (TL instead of TLr: nulls make it larger).
  EXPECT_GT(j["objectives"]["linear_tl.reduction"]["value"].get<double>(), lin_tlr);
  const json& m = j["tl_maps"];
  const size_t q = m["tl_points"]["range_m"].size();
  ASSERT_GT(q, 0u);
  ASSERT_EQ(m["linear_var_tlr_db2"].size(), q);
  ASSERT_EQ(m["mc_var_tl_db2"].size(), q);
  double total = 0;
  for (size_t i = 0; i < q; ++i) total += m["tl_points"]["weight"][i].get<double>() * m["linear_var_tlr_db2"][i].get<double>();
  EXPECT_NEAR(total, m["totals"]["linear_tlr"]["value"].get<double>(), 1e-9 * total);
  EXPECT_EQ(m["mc_realizations"], 6);
}

TEST(TlCli, BadInputExitsTwo) {
  const std::string inst = quoted(areabench::test::instance_path("fig7-10.json"));
  CliRun r = cli("evaluate " + inst + " --path 5,15,25,35,35 --objective nosuch");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("nosuch"), std::string::npos) << r.out;
  r = cli("evaluate " + inst + " --path 5,15,25,35,35 --objective mc_tl:realizations=1");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("realizations"), std::string::npos) << r.out;
  r = cli("tl");
  EXPECT_EQ(r.code, 2) << r.out;
  r = cli("tl --ram-in /nonexistent/ram.in");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("/nonexistent/ram.in"), std::string::npos) << r.out;
}

}  // namespace
