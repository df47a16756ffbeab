// The report's "where adaptivity pays" table (report_routing.cpp, issue 26): per family point
// (instance x adaptive_routing problem) the best adaptive rule against the best static path, with
// its CI and the stream, from the runs' stored objectives and policies.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "report_routing.hpp"
#include "test_helpers.hpp"

namespace areabench::runner {
namespace {

StoredRun run(const std::string& problem, const std::string& solver, double mean, double diff, double diff_se, int test_key) {
  StoredRun r;
  r.instance = "thermocline-regimes";
  r.instance_hash = "h1";
  r.problem = problem;
  r.solver = solver;
  r.unit = "dB^2*m^2";
  r.has_value = true;
  r.value = mean;
  r.objectives = {{"routing_mc_tl.policy", mean, r.unit},
                  {"routing_mc_tl.best_static", 1000.0, r.unit},
                  {"routing_mc_tl.best_static_candidate", 5, ""},
                  {"routing_mc_tl.diff_vs_best_static", diff, r.unit},
                  {"routing_mc_tl.diff_vs_best_static_se", diff_se, r.unit},
                  {"routing_mc_tl.test_truths", 100, ""}};
  r.solution_json = R"({"policy":{"meta":{"streams":{"seeding":"streams","train":{"key":1},"test":{"key":)" + std::to_string(test_key) + "}}}}}";
  return r;
}

using test::RecordingPlotter;

}  // namespace

TEST(ReportRouting, WhereAdaptivityPaysPerFamilyPoint) {
  const std::string p0 = "adaptive_routing:regime_scale=0", p1 = "adaptive_routing:regime_scale=1";
  std::vector<StoredRun> runs = {
      // Point 1: no adaptive rule beats the best static path resolvably (z = -1.0).
      run(p0, "static", 1200, 200, 50, 262), run(p0, "kernel_q", 990, -10, 10, 262), run(p0, "knn", 1005, 5, 8, 262),
      run(p0, "oracle", 900, -100, 5, 262),
      // Point 2: kernel_q beats it by 6 SE; knn is better still and is the one reported.
      run(p1, "static", 1500, 500, 60, 262), run(p1, "kernel_q", 700, -300, 50, 262), run(p1, "knn", 680, -320, 40, 262)};
  runs.push_back(run(p1, "static", 1500, 500, 60, 262));
  runs.back().problem = "yoyo_params";  // another problem: not a point
  const auto pts = adaptivity_points(runs);
  ASSERT_EQ(pts.size(), 2u);
  EXPECT_EQ(pts[0].problem, p0);
  EXPECT_EQ(pts[0].best_rule, "kernel_q");
  EXPECT_EQ(pts[0].adaptive_rules, 2);
  EXPECT_DOUBLE_EQ(pts[0].gain, -10);
  EXPECT_DOUBLE_EQ(pts[0].gain_se, 10);
  EXPECT_DOUBLE_EQ(pts[0].oracle_gain, -100);
  EXPECT_EQ(pts[0].stream, "test (streams, key 262)");
  EXPECT_EQ(pts[1].best_rule, "knn");
  EXPECT_DOUBLE_EQ(pts[1].gain, -320);
  EXPECT_TRUE(std::isnan(pts[1].oracle_gain));
  EXPECT_EQ(pts[1].best_static_candidate, 5);
  EXPECT_EQ(pts[1].test_truths, 100);

  const Comparison c;
  RecordingPlotter P;
  ReportContext ctx{runs, c, P, [](const std::string&) { return std::string("#123456"); }};
  const auto secs = routing_sections(ctx);
  ASSERT_FALSE(secs.empty());
  const ReportSection& s = secs.back();
  EXPECT_EQ(s.id, "routing-where-adaptivity-pays");
  // Row 1: -10 ± 10, CI -10 ± 19.6, z -1.00, not significant; row 2: -320 ± 40, z -8.00.
  EXPECT_NE(s.markdown.find("| 1 | thermocline-regimes, `adaptive_routing:regime_scale=0` | `kernel_q (of 2)` | 1000 (c5) | "
                            "-10 ± 10 [-29.6, 9.6] | -1.00 | no | -100 ± 5 | test (streams, key 262) (100) |"),
            std::string::npos)
      << s.markdown;
  EXPECT_NE(s.markdown.find("| 2 | thermocline-regimes, `adaptive_routing:regime_scale=1` | `knn (of 2)` | 1000 (c5) | "
                            "-320 ± 40 [-398.4, -241.6] | -8.00 | yes, pays | - |"),
            std::string::npos)
      << s.markdown;
  EXPECT_NE(s.html.find("<td>-8.00</td><td>yes, pays</td>"), std::string::npos) << s.html;
  EXPECT_EQ(P.files.at("data/routing-where-adaptivity-pays.dat"), "1 -10 19.6 -100\n2 -320 78.4 0\n");
  // The page's chart (issue 21): the same points with their 95 % half-widths, the oracle's room
  // where a point has one, and the zero line across the points.
  ASSERT_EQ(s.charts.size(), 1u);
  const auto& chart = s.charts[0];
  EXPECT_EQ(chart["kind"], "plane");
  const auto& gain = chart["series"][0];
  EXPECT_EQ(gain["points"], nlohmann::json::parse("[[1.0, -10.0], [2.0, -320.0]]"));
  ASSERT_EQ(gain["errors"].size(), 2u);
  EXPECT_NEAR(gain["errors"][0].get<double>(), 19.6, 1e-12);
  EXPECT_NEAR(gain["errors"][1].get<double>(), 78.4, 1e-12);
  EXPECT_EQ(gain["labels"][1], "knn (of 2), z -8.00");
  EXPECT_EQ(chart["series"][1]["points"], nlohmann::json::parse("[[1.0, -100.0]]"));
  EXPECT_EQ(chart["series"][2]["points"], nlohmann::json::parse("[[0.0, 0.0], [3.0, 0.0]]"));
  // No adaptive rule: no table.
  const std::vector<StoredRun> only_static = {runs[0], runs[3]};
  EXPECT_TRUE(adaptivity_points(only_static).empty());
}

// With a validation score stored by every adaptive rule (routing_mc_tl.validation_policy), the
// best adaptive rule is the validation's choice, even where the test figures would pick another;
// the row says which stream chose. One rule without a score: the test's choice, said so.
TEST(ReportRouting, BestAdaptiveRuleIsChosenOnValidation) {
  const std::string p = "adaptive_routing:regime_scale=1";
  std::vector<StoredRun> runs = {run(p, "static", 1500, 500, 60, 262), run(p, "kernel_q", 700, -300, 50, 262),
                                 run(p, "knn", 680, -320, 40, 262)};
  auto add_val = [](StoredRun& r, double v) {
    r.objectives.push_back({"routing_mc_tl.validation_policy", v, r.unit});
    r.objectives.push_back({"routing_mc_tl.validation_truths", 20, ""});
  };
  add_val(runs[1], 650);  // kernel_q: better on validation, worse on test
  add_val(runs[2], 660);
  auto pts = adaptivity_points(runs);
  ASSERT_EQ(pts.size(), 1u);
  EXPECT_EQ(pts[0].best_rule, "kernel_q");
  EXPECT_DOUBLE_EQ(pts[0].gain, -300);  // judged on the test truths
  EXPECT_DOUBLE_EQ(pts[0].gain_se, 50);
  EXPECT_EQ(pts[0].chosen_on, "validation (20 truths)");
  const Comparison c;
  RecordingPlotter P;
  ReportContext ctx{runs, c, P, [](const std::string&) { return std::string("#123456"); }};
  const auto secs = routing_sections(ctx);
  ASSERT_FALSE(secs.empty());
  EXPECT_NE(secs.back().markdown.find("| `kernel_q (of 2)` | 1000 (c5) | -300 ± 50 [-398, -202] | -6.00 | yes, pays | - | "
                                      "test (streams, key 262) (100) | validation (20 truths) |"),
            std::string::npos)
      << secs.back().markdown;
  // knn without a score: the test figures choose (knn), and the row says so.
  runs[2].objectives.resize(runs[2].objectives.size() - 2);
  pts = adaptivity_points(runs);
  EXPECT_EQ(pts[0].best_rule, "knn");
  EXPECT_EQ(pts[0].chosen_on, "test (no validation score stored)");
}

}  // namespace areabench::runner
