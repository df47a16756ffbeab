// Report scaling section (report_scaling.cpp): the log-log fit against known power laws, the
// grouping by family series, and no section when the family does not grade the graph size.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "report_scaling.hpp"
#include "test_helpers.hpp"

namespace areabench::runner {
namespace {

// A run of a generated member "generate:<family>/1/<index>" with the given graph and costs.
StoredRun run(const std::string& family, int index, long long nodes, double cpu_s, long long evaluations,
              const std::string& solver = "lookback", SolveStatus status = SolveStatus::Feasible) {
  StoredRun r;
  r.instance = family + "-1-" + std::to_string(index);
  r.instance_hash = "h-" + r.instance;
  r.instance_source = "generate:" + family + "/1/" + std::to_string(index);
  r.problem = "svp_path";
  r.solver = solver;
  r.status = status;
  r.nodes = nodes;
  r.cpu_s = cpu_s;
  r.wall_s = cpu_s;
  r.evaluations = evaluations;
  return r;
}

// size-1..size-4, two instances each, two repetitions: cpu_s = 3e-5·nodes² and evaluations =
// 7·nodes exactly; the repetitions differ by ±10 % around that (the median is the middle value of
// three), plus runs that must not enter (an error with an absurd time, a bundled instance).
std::vector<StoredRun> power_law_runs() {
  std::vector<StoredRun> v;
  for (int level = 1; level <= 4; ++level)
    for (int i = 0; i < 2; ++i) {
      const long long nodes = 20LL * level * level + 7 * i;
      const double c = 3e-5 * static_cast<double>(nodes * nodes);
      for (double f : {0.9, 1.0, 1.1}) v.push_back(run("size-" + std::to_string(level), i, nodes, c * f, 7 * nodes));
      v.push_back(run("size-" + std::to_string(level), i, nodes, 1e6, 1, "lookback", SolveStatus::Error));
      v.push_back(run("size-" + std::to_string(level), i, nodes, 2.0 * c, 1000, "ga", SolveStatus::Timeout));
    }
  StoredRun b = run("x", 0, 5000, 1e3, 1);
  b.instance_source = "instances/mb06-b5.json";
  v.push_back(b);
  return v;
}

TEST(ReportScaling, LogLogFitRecoversAnExactPowerLaw) {
  const LogLogFit f = loglog_fit({10, 20, 40, 80, 160}, {3e-3 * 100, 3e-3 * 400, 3e-3 * 1600, 3e-3 * 6400, 3e-3 * 25600});
  ASSERT_TRUE(f.valid);
  EXPECT_NEAR(f.slope, 2.0, 1e-12);
  EXPECT_NEAR(f.intercept, std::log(3e-3), 1e-10);
  EXPECT_NEAR(f.se, 0.0, 1e-7);
  // Noisy: log y = 1 + 0.5 log x + e, e = ±0.1 alternating, at log x = a = 0..3.
  const std::vector<double> a = {0, 1, 2, 3}, e = {0.1, -0.1, 0.1, -0.1};
  std::vector<double> x, y;
  for (int i = 0; i < 4; ++i) x.push_back(std::exp(a[i])), y.push_back(std::exp(1 + 0.5 * a[i] + e[i]));
  const LogLogFit g = loglog_fit(x, y);
  // ā = 1.5, Σ(a - ā)² = 5, Σ(a - ā)e = -0.15 + 0.05 + 0.05 - 0.15 = -0.2: slope 0.46.
  EXPECT_NEAR(g.slope, 0.46, 1e-12);
  // SSR = Σe² - (Σ(a - ā)e)² / Σ(a - ā)² = 0.04 - 0.008 (Σe = 0); se² = SSR / (n - 2) / Σ(a - ā)².
  EXPECT_NEAR(g.se, std::sqrt(0.032 / 2 / 5), 1e-12);
  // t(0.975, 2) = 4.302653.
  EXPECT_NEAR(g.hi - g.slope, 4.302653 * g.se, 1e-5);
  EXPECT_FALSE(loglog_fit({1, 2}, {1, 4}).valid);        // 2 points: no residual degree of freedom
  EXPECT_FALSE(loglog_fit({5, 5, 5}, {1, 2, 3}).valid);  // x all equal
  EXPECT_FALSE(loglog_fit({1, 2, 3}, {1, 0, 3}).valid);  // log 0
}

TEST(ReportScaling, FitsCpuSquaredAndEvaluationsLinearInTheNodes) {
  const auto fits = scaling_fits(power_law_runs());
  ASSERT_EQ(fits.size(), 2u);  // ga, lookback (sorted by solver)
  const ScalingFit& ga = fits[0];
  const ScalingFit& lb = fits[1];
  EXPECT_EQ(lb.solver, "lookback");
  EXPECT_EQ(lb.series, "size");
  EXPECT_EQ(lb.levels, (std::vector<int>{1, 2, 3, 4}));
  ASSERT_EQ(lb.points.size(), 8u);
  EXPECT_EQ(lb.points.front().runs, 3);  // the error run is left out
  EXPECT_NEAR(lb.points.front().cpu_s, 3e-5 * 20 * 20, 1e-15);
  ASSERT_TRUE(lb.cpu.valid);
  EXPECT_NEAR(lb.cpu.slope, 2.0, 1e-9);
  EXPECT_NEAR(lb.cpu.se, 0.0, 1e-6);
  ASSERT_TRUE(lb.evaluations.valid);
  EXPECT_NEAR(lb.evaluations.slope, 1.0, 1e-9);
  // The budget-stopped solver: its timeouts count; evaluations constant (exponent 0).
  EXPECT_EQ(ga.solver, "ga");
  EXPECT_NEAR(ga.cpu.slope, 2.0, 1e-9);
  EXPECT_NEAR(ga.evaluations.slope, 0.0, 1e-9);
}

TEST(ReportScaling, NoFitWithTooFewSizesOrAFamilyThatDoesNotGradeTheGraph) {
  std::vector<StoredRun> two;
  for (const auto& r : power_law_runs())
    if (r.instance_source.find("size-1/") != std::string::npos || r.instance_source.find("size-2/") != std::string::npos)
      two.push_back(r);
  EXPECT_TRUE(scaling_fits(two).empty());
  // corr-1, -3, -5: three points on graphs of one size distribution (the same nodes at each point).
  std::vector<StoredRun> corr;
  for (int level : {1, 3, 5})
    for (int i = 0; i < 3; ++i) corr.push_back(run("corr-" + std::to_string(level), i, 30 + 10 * i, 0.01 * (i + 1), 100));
  EXPECT_TRUE(scaling_fits(corr).empty());
}

using test::RecordingPlotter;

TEST(ReportScaling, SectionTableAndLogLogFigure) {
  const std::vector<StoredRun> runs = power_law_runs();
  const Comparison c;
  RecordingPlotter P;
  ReportContext ctx{runs, c, P, [](const std::string&) { return std::string("#123456"); }};
  const auto secs = scaling_sections(ctx);
  ASSERT_EQ(secs.size(), 1u);
  const ReportSection& s = secs[0];
  EXPECT_EQ(s.id, "scaling-size-svp-path");
  EXPECT_NE(s.html.find("<td><code>lookback</code></td><td>size-1..4</td><td>8</td><td>20-327</td><td>2.00 ± 0.00 [2.00, 2.00]</td>"
                        "<td>1.00 ± 0.00 [1.00, 1.00]</td>"),
            std::string::npos)
      << s.html;
  EXPECT_NE(s.markdown.find("| `lookback` | size-1..4 | 8 | 20-327 | 2.00 ± 0.00 [2.00, 2.00] | 1.00 ± 0.00 [1.00, 1.00] |"),
            std::string::npos)
      << s.markdown;
  ASSERT_EQ(s.figures.size(), 1u);
  const std::string& body = P.figures.at(s.id);
  EXPECT_NE(body.find("set logscale xy"), std::string::npos);
  EXPECT_NE(body.find("x**2"), std::string::npos) << body;
  EXPECT_EQ(P.files.size(), 2u);  // one point file per solver
  // No section without a family that grades the graph.
  const std::vector<StoredRun> none = {runs.back()};
  ReportContext ctx2{none, c, P, ctx.color};
  EXPECT_TRUE(scaling_sections(ctx2).empty());
}

}  // namespace
}  // namespace areabench::runner
