// Statistics of compare/report (bench/runner/include/areabench/runner/statistics.hpp) against
// textbook examples and published tables. Reference p-values were cross-checked with SciPy 1.10
// (scipy.stats.wilcoxon / mannwhitneyu / friedmanchisquare), which implements the same tests.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <fmt/format.h>

#include "areabench/runner/statistics.hpp"

namespace st = areabench::runner::stats;

TEST(Statistics, QuantileType7) {
  EXPECT_DOUBLE_EQ(st::median({3, 1, 2}), 2);
  EXPECT_DOUBLE_EQ(st::median({4, 1, 2, 3}), 2.5);
  EXPECT_DOUBLE_EQ(st::quantile({1, 2, 3, 4, 5}, 0.25), 2);
  EXPECT_DOUBLE_EQ(st::quantile({10, 20}, 0.1), 11);
  EXPECT_THROW(st::quantile({}, 0.5), std::invalid_argument);
  EXPECT_THROW(st::quantile({1, NAN}, 0.5), std::invalid_argument);
}

TEST(Statistics, AverageRanks) {
  const auto r = st::average_ranks({10, 20, 10, 30, 20, 20});
  const std::vector<double> want{1.5, 4, 1.5, 6, 4, 4};
  for (size_t i = 0; i < want.size(); ++i) EXPECT_DOUBLE_EQ(r[i], want[i]);
}

// Hollander & Wolfe (1999) Example 3.1, Hamilton depression scale of 9 patients before/after:
// W+ = 40, exact two-sided p = 2·5/512 = 0.0390625.
TEST(Statistics, WilcoxonExactHollanderWolfe) {
  const std::vector<double> x{1.83, 0.50, 1.62, 2.48, 1.68, 1.88, 1.55, 3.06, 1.30};
  const std::vector<double> y{0.878, 0.647, 0.598, 2.05, 1.06, 1.29, 1.06, 3.14, 1.29};
  const auto t = st::wilcoxon_signed_rank(x, y);
  EXPECT_TRUE(t.exact);
  EXPECT_EQ(t.n, 9);
  EXPECT_DOUBLE_EQ(t.statistic, 40);
  EXPECT_NEAR(t.p, 0.0390625, 1e-12);
  // Symmetric in the sign of the differences.
  EXPECT_NEAR(st::wilcoxon_signed_rank(y, x).p, 0.0390625, 1e-12);
}

// Wikipedia's signed-rank example (10 pairs, one zero difference dropped, one tie in |d|):
// W+ = 27, W- = 18, normal approximation with tie and continuity corrections p = 0.63529.
TEST(Statistics, WilcoxonNormalWithTiesAndZero) {
  const std::vector<double> x{125, 115, 130, 140, 140, 115, 140, 125, 140, 135};
  const std::vector<double> y{110, 122, 125, 120, 140, 124, 123, 137, 135, 145};
  const auto t = st::wilcoxon_signed_rank(x, y);
  EXPECT_FALSE(t.exact);
  EXPECT_EQ(t.n, 9);
  EXPECT_DOUBLE_EQ(t.statistic, 27);
  EXPECT_NEAR(t.p, 0.6352893188352069, 1e-9);
}

TEST(Statistics, WilcoxonExactLargerN) {
  std::vector<double> x, y;
  for (int i = 0; i < 40; ++i) {
    x.push_back(i + 1.0);
    y.push_back(i + 1.0 + (i % 3 ? 0.5 : -2.0) * (1 + i * 0.01));
  }
  const auto t = st::wilcoxon_signed_rank(x, y);
  EXPECT_TRUE(t.exact);
  EXPECT_DOUBLE_EQ(t.statistic, 469);
  EXPECT_NEAR(t.p, 0.4358124383925315, 1e-9);
  EXPECT_DOUBLE_EQ(st::wilcoxon_signed_rank(x, x).p, 1.0);
}

TEST(Statistics, MannWhitneyExactAndTies) {
  const auto e = st::mann_whitney_u({19, 22, 16, 29, 24}, {20, 11, 17, 12});
  EXPECT_TRUE(e.exact);
  EXPECT_DOUBLE_EQ(e.statistic, 17);
  EXPECT_NEAR(e.p, 1.0 / 9.0, 1e-12);
  const auto t = st::mann_whitney_u({1, 2, 2, 3, 4, 5, 5, 6}, {3, 3, 4, 6, 7, 7, 8, 9, 9});
  EXPECT_FALSE(t.exact);
  EXPECT_DOUBLE_EQ(t.statistic, 13);
  EXPECT_NEAR(t.p, 0.029372326110207306, 1e-9);
}

TEST(Statistics, HolmAdjust) {
  const auto a = st::holm_adjust({0.01, 0.04, 0.03, 0.005});
  const std::vector<double> want{0.03, 0.06, 0.06, 0.02};
  for (size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(a[i], want[i], 1e-15);
  EXPECT_DOUBLE_EQ(st::holm_adjust({0.6, 0.9})[1], 1.0);
}

// 10 blocks x 3 treatments without ties: chi2 = 11.4, p = 0.0033460; with ties (6 x 4):
// tie-corrected chi2 = 2.946428..., p = 0.39996.
TEST(Statistics, Friedman) {
  const std::vector<std::vector<double>> d{{9, 7, 6},     {9.5, 6.5, 8}, {5, 7, 4},   {7.5, 5, 6},   {9.5, 8, 5.5},
                                           {7.5, 7, 6},   {8, 5.5, 6.5}, {7, 6.5, 4}, {8.5, 7, 6.5}, {6, 7, 3}};
  const auto f = st::friedman(d, true);
  EXPECT_NEAR(f.chi2, 11.4, 1e-12);
  EXPECT_NEAR(f.p, 0.003345965457471265, 1e-12);
  EXPECT_NEAR(f.mean_ranks[0], 2.8, 1e-12);  // treatment 0 has the largest values: worst
  const auto g = st::friedman(d, false);
  EXPECT_NEAR(g.chi2, 11.4, 1e-12);
  EXPECT_NEAR(g.mean_ranks[0], 1.2, 1e-12);
  const std::vector<std::vector<double>> t{{1, 2, 2, 4}, {3, 1, 2, 2}, {1, 1, 3, 4}, {2, 3, 1, 4}, {4, 2, 3, 1}, {1, 2, 3, 3}};
  const auto h = st::friedman(t, true);
  EXPECT_NEAR(h.chi2, 2.946428571428571, 1e-12);
  EXPECT_NEAR(h.p, 0.3999588002523413, 1e-10);
  EXPECT_THROW(st::friedman({{1, 2}}, true), std::invalid_argument);
}

// Demšar (2006), Table 5: q_alpha = studentized range quantile / sqrt(2), infinite df, given to 3
// decimals (some entries truncated, hence 1e-3); SciPy 1.10's studentized_range agrees to 1e-8.
TEST(Statistics, StudentizedRangeMatchesDemsarTable) {
  const double q05[] = {1.960, 2.343, 2.569, 2.728, 2.850, 2.949, 3.031, 3.102, 3.164};
  const double q10[] = {1.645, 2.052, 2.291, 2.459, 2.589, 2.693, 2.780, 2.855, 2.920};
  for (int k = 2; k <= 10; ++k) {
    EXPECT_NEAR(st::studentized_range_quantile(k, 0.05) / std::sqrt(2.0), q05[k - 2], 1e-3) << "k=" << k;
    EXPECT_NEAR(st::studentized_range_quantile(k, 0.10) / std::sqrt(2.0), q10[k - 2], 1e-3) << "k=" << k;
  }
  EXPECT_NEAR(st::studentized_range_quantile(3, 0.05) / std::sqrt(2.0), 2.343700586378409, 1e-8);
  EXPECT_NEAR(st::studentized_range_quantile(7, 0.05) / std::sqrt(2.0), 2.9483200175296744, 1e-8);
  EXPECT_NEAR(st::studentized_range_quantile(10, 0.10) / std::sqrt(2.0), 2.9198888400615384, 1e-8);
  // Demšar's example: k = 4 classifiers on N = 14 data sets, CD = 1.25 at alpha 0.05.
  EXPECT_NEAR(st::nemenyi_cd(4, 14, 0.05), 1.25, 0.005);
}

TEST(Statistics, PosthocHolm) {
  st::FriedmanResult f;
  f.blocks = 14;
  f.treatments = 4;
  f.mean_ranks = {3.143, 2.000, 2.893, 1.964};  // Demšar (2006) Sec. 3.2.4 example
  const auto ph = st::friedman_posthoc_holm(f, 0.05);
  ASSERT_EQ(ph.size(), 6u);
  const double se = std::sqrt(4 * 5 / (6.0 * 14));
  EXPECT_NEAR(ph[0].z, (3.143 - 2.000) / se, 1e-12);
  // Largest difference (pair 0-3): z = 2.416, p = 0.0157. Demšar's Holm compares against one
  // control (3 hypotheses: 3 x 0.0157 < 0.05); over all 6 pairs Holm multiplies it by 6, so no
  // pair is significant at 0.05 here.
  const auto& top = ph[2];
  ASSERT_EQ(top.a, 0);
  ASSERT_EQ(top.b, 3);
  EXPECT_NEAR(top.z, 2.41623, 1e-4);
  EXPECT_NEAR(top.p, 0.015682, 1e-5);
  EXPECT_NEAR(top.p_holm, 6 * top.p, 1e-12);
  int significant = 0;
  for (const auto& r : ph) significant += r.significant;
  EXPECT_EQ(significant, 0);
  for (const auto& r : ph) EXPECT_GE(r.p_holm, r.p);
}

// Newcombe (1998), Table II, method 3 (Wilson score).
TEST(Statistics, WilsonInterval) {
  auto a = st::wilson_interval(81, 263);
  EXPECT_NEAR(a.lo, 0.2553, 1e-4);
  EXPECT_NEAR(a.hi, 0.3662, 1e-4);
  a = st::wilson_interval(15, 148);
  EXPECT_NEAR(a.lo, 0.0624, 1e-4);
  EXPECT_NEAR(a.hi, 0.1605, 1e-4);
  a = st::wilson_interval(0, 20);
  EXPECT_DOUBLE_EQ(a.lo, 0);
  EXPECT_NEAR(a.hi, 0.1611, 1e-4);
}

// Coverage of the percentile bootstrap of the median on simulated normal samples (n = 30):
// nominal 95 %; percentile intervals of a median run close to nominal at this n.
TEST(Statistics, BootstrapCoverage) {
  std::mt19937_64 rng(42);
  std::normal_distribution<double> nd(10.0, 2.0);
  const int reps = 300;
  int covered = 0;
  for (int r = 0; r < reps; ++r) {
    std::vector<double> v(30);
    for (auto& x : v) x = nd(rng);
    const auto ci = st::bootstrap_ci(v, 0.05, 1000, 1000 + r);
    EXPECT_LE(ci.lo, ci.hi);
    covered += (ci.lo <= 10.0 && 10.0 <= ci.hi);
  }
  const double c = covered / static_cast<double>(reps);
  EXPECT_GT(c, 0.90);
  EXPECT_LT(c, 0.99);
  EXPECT_EQ(st::bootstrap_ci({5.0}).lo, 5.0);
  const auto m = st::bootstrap_ci({1, 2, 3, 4, 5, 6, 7, 8}, 0.05, 2000, 3, true);
  EXPECT_LT(m.lo, 4.5);
  EXPECT_GT(m.hi, 4.5);
}

// significance() on synthetic runs: 15 generated instances of one family; "good" beats "bad" by
// a clear margin, "twin" has the same distribution as "good"; two deterministic baselines.
#include "areabench/runner/significance.hpp"

namespace {
areabench::runner::StoredRun make_run(int inst, const std::string& solver, int rep, double value) {
  areabench::runner::StoredRun r;
  r.instance = "fam-1-" + std::to_string(inst);
  r.instance_hash = "h" + std::to_string(inst);
  r.instance_source = "generate:fam/1/" + std::to_string(inst);
  r.problem = "svp_path";
  r.solver = solver;
  r.repetition = rep;
  r.status = areabench::SolveStatus::Feasible;
  r.objective = "svp_variance";
  r.unit = "(m/s)^2*m^2";
  r.sense = areabench::Sense::Maximize;
  r.has_value = true;
  r.value = value;
  r.objectives = {{"svp_variance.reduction", value, r.unit}};
  return r;
}
}  // namespace

TEST(Significance, SeparatesRealDifferencesFromLuck) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<areabench::runner::StoredRun> runs;
  for (int i = 0; i < 15; ++i) {
    const double base = 100 + 10 * i;
    for (int k = 0; k < 10; ++k) {
      runs.push_back(make_run(i, "good", k, base + noise(rng)));
      runs.push_back(make_run(i, "twin", k, base + noise(rng)));
      runs.push_back(make_run(i, "bad", k, base - 5 + noise(rng)));
    }
    runs.push_back(make_run(i, "lookback", 0, base - 2));
    runs.push_back(make_run(i, "predetermined", 0, i < 12 ? 0.8 * base : base - 3));
  }
  const auto cmp = areabench::runner::compare(runs);
  const auto s = areabench::runner::significance(cmp, runs);
  auto group = [&](const std::string& inst, const std::string& a, const std::string& b) {
    for (const auto& t : s.group_tests)
      if (t.scope == inst && ((t.a == a && t.b == b) || (t.a == b && t.b == a))) return t;
    ADD_FAILURE() << "no test " << a << " vs " << b;
    return areabench::runner::PairTest{};
  };
  // Per instance (10 vs 10 runs): good vs bad is significant, good vs twin is not.
  const auto gb = group("fam-1-3", "good", "bad");
  EXPECT_EQ(gb.test, "mann-whitney");
  EXPECT_TRUE(gb.significant);
  EXPECT_EQ(gb.better, "good");
  EXPECT_FALSE(group("fam-1-3", "good", "twin").significant);
  // Deterministic vs stochastic: one-sample signed-rank, all 10 runs above the baseline.
  const auto gl = group("fam-1-3", "good", "lookback");
  EXPECT_EQ(gl.test, "wilcoxon-one-sample");
  EXPECT_NEAR(gl.p, 2.0 / 1024, 1e-12);
  EXPECT_EQ(group("fam-1-3", "lookback", "predetermined").test, "deterministic");
  // Family: Friedman over 15 instances; good and twin rank first, predetermined last.
  ASSERT_EQ(s.families.size(), 1u);
  const auto& f = s.families[0];
  EXPECT_EQ(f.family, "fam");
  EXPECT_EQ(f.instances, 15);
  EXPECT_LT(f.p, 1e-6);
  std::map<std::string, double> rank;
  for (size_t i = 0; i < f.solvers.size(); ++i) rank[f.solvers[i]] = f.mean_ranks[i];
  EXPECT_LT(rank["good"], rank["bad"]);
  EXPECT_LT(rank["twin"], rank["lookback"]);
  EXPECT_GT(rank["predetermined"], rank["bad"]);
  bool good_bad = false, good_twin = true;
  for (const auto& t : s.family_tests) {
    if ((t.a == "good" && t.b == "bad") || (t.a == "bad" && t.b == "good")) good_bad = t.significant;
    if ((t.a == "good" && t.b == "twin") || (t.a == "twin" && t.b == "good")) good_twin = t.significant;
  }
  EXPECT_TRUE(good_bad);
  EXPECT_FALSE(good_twin);
  // Claims: lookback >> predetermined holds on the 12 instances where it is 0.8 x base.
  bool found = false;
  for (const auto& c : s.claims)
    if (c.claim == "lookback >> predetermined") {
      found = true;
      EXPECT_EQ(c.instances, 15);
      EXPECT_EQ(c.holds, 12);
      EXPECT_LT(c.lo, 0.8);
      EXPECT_GT(c.hi, 0.8);
    }
  EXPECT_TRUE(found);
  EXPECT_NE(areabench::runner::format_significance_markdown(s).find("Friedman"), std::string::npos);
}

// The claims are scoped by problem: on adaptive_routing (minimised) the Fig. 9-15/9-17 claims
// "kernel_q >= static" and "kernel_q >= static:base=yoyo" match kernel_q by its bare name (the
// routing suites write "kernel_q:T_train=24"), and the path orderings of Fig. 9-13/9-16 are not
// applied there. On 8 instances the policy costs less than the base path on 6 and than the yoyo
// on all 8.
TEST(Significance, RoutingClaimsMatchBareSolverNamesOnTheirProblemOnly) {
  std::vector<areabench::runner::StoredRun> runs;
  for (int i = 0; i < 8; ++i) {
    const double base = 1000 + 100 * i;
    auto add = [&](const std::string& solver, double v) {
      auto r = make_run(i, solver, 0, v);
      r.problem = "adaptive_routing:test_truths=16,realizations=4";
      r.objective = "routing.mean_terminal_cost";
      r.unit = "dB^2*m^2";
      r.sense = areabench::Sense::Minimize;
      r.objectives = {{r.objective, v, r.unit}};
      runs.push_back(r);
    };
    add("static", base);
    add("static:base=yoyo", base + 50);
    add("kernel_q:T_train=24", i < 6 ? base - 10 : base + 10);
    add("lookback", base);  // a path spec on this problem: no path claim may use it
    add("predetermined", 2 * base);
  }
  const auto s = areabench::runner::significance(areabench::runner::compare(runs), runs);
  std::map<std::string, areabench::runner::ClaimResult> by;
  for (const auto& c : s.claims) by[c.claim] = c;
  ASSERT_EQ(by.size(), 2u);
  EXPECT_EQ(by["kernel_q >= static"].holds, 6);
  EXPECT_EQ(by["kernel_q >= static"].instances, 8);
  EXPECT_EQ(by["kernel_q >= static"].figure, "9-15, 9-17");
  EXPECT_EQ(by["kernel_q >= static:base=yoyo"].holds, 8);
  // Two configurations of kernel_q on one instance: ambiguous, that instance is left out.
  auto extra = runs[2];
  extra.solver = "kernel_q:T_train=50";
  runs.push_back(extra);
  const auto s2 = areabench::runner::significance(areabench::runner::compare(runs), runs);
  for (const auto& c : s2.claims) EXPECT_EQ(c.instances, 7) << c.claim;
  EXPECT_NE(areabench::runner::format_significance_markdown(s).find("| 9-15, 9-17 |"), std::string::npos);
}

// Fig. 9-18 / 9-19 across evaluators: the (p, gamma) a cheap evaluator's grid run chooses, scored
// by the Monte-Carlo grid run of the same instance, against the instance's own empirical pair
// (scored the same way), and whether it is the MC optimum. MC grid f: (30, 0.9) = 90 (optimum),
// (20, 0.5) = 100, (10, 0.5) = 110, others 120. Instance 3's empirical pair is (30, 0.9), instance
// 4's (25, 0.5) is off the grid (left out of the first claim), instance 5 has no MC run. Standard
// errors 2 at every point (none on instance 2); a paired one (dse) on instance 0 only.
TEST(Significance, YoyoClaimsScoreTheCheapChoiceByMonteCarlo) {
  std::vector<areabench::runner::StoredRun> runs;
  auto grid_run = [&](int inst, const std::string& problem, double p, double g, double value) {
    auto r = make_run(inst, "grid", 0, value);
    r.problem = problem;
    r.objective = "yoyo.posterior";
    r.unit = "dB^2*m^2";
    r.sense = areabench::Sense::Minimize;
    r.objectives = {{r.objective, value, r.unit}};
    r.params = {p, g};
    auto in = std::make_shared<areabench::Instance>();
    if (inst == 3) in->yoyo.empirical_p = 30, in->yoyo.empirical_gamma_per_s = 0.9;
    if (inst == 4) in->yoyo.empirical_p = 25;
    r.parsed = in;
    return r;
  };
  const std::string mc = "yoyo_params:evaluator=mc,realizations=5,truths=20";
  const double choice[6][2] = {{30, 0.9}, {10, 0.5}, {20, 0.5}, {20, 0.5}, {30, 0.9}, {30, 0.9}};
  for (int i = 0; i < 6; ++i) {
    runs.push_back(grid_run(i, "yoyo_params", choice[i][0], choice[i][1], 1.0));
    if (i == 5) continue;
    auto m = grid_run(i, mc, 30, 0.9, 90);
    for (double p : {10, 20, 30})
      for (double g : {0.5, 0.9}) {
        const double f = p == 30 && g == 0.9 ? 90 : p == 20 && g == 0.5 ? 100 : p == 10 && g == 0.5 ? 110 : 120;
        areabench::runner::ScoredPoint q;  // the typed grid (runs.study_json)
        q.x = {p, g};
        q.f = f;
        if (i != 2) q.se = 2;
        if (i == 0 && p == 30 && g == 0.9) q.dse = 3;  // paired: a gain of 10 is 3.3 se
        m.study.points.push_back(q);
      }
    runs.push_back(m);
  }
  runs.push_back(grid_run(0, "yoyo_params:evaluator=svp", 10, 0.5, 1.0));
  const auto s = areabench::runner::significance(areabench::runner::compare(runs), runs);
  std::map<std::string, areabench::runner::ClaimResult> by;
  for (const auto& c : s.claims) by[c.claim] = c;
  ASSERT_EQ(by.size(), 7u);
  const auto& emp = by["grid[linear] >= empirical, scored by mc"];
  EXPECT_EQ(emp.instances, 4);
  EXPECT_EQ(emp.holds, 2);
  EXPECT_EQ(emp.family, "fam");
  EXPECT_EQ(emp.problem, "yoyo_params -> " + mc);
  EXPECT_EQ(emp.figure, "9-18, 9-19");
  EXPECT_LT(emp.lo, 0.5);
  EXPECT_GT(emp.hi, 0.5);
  const auto& opt = by["grid[linear] = grid[mc] (chooses the mc optimum)"];
  EXPECT_EQ(opt.instances, 5);
  EXPECT_EQ(opt.holds, 2);
  // Decided: instance 0 by its paired se (10 > 1.96 x 3); instances 1 and 3 (no dse) by the
  // unpaired sqrt(2² + 2²), both losing; instance 2 has no se at all.
  const auto& paired = by["grid[linear] > empirical by >= 1.96 paired se, scored by mc"];
  EXPECT_EQ(paired.instances, 1);
  EXPECT_EQ(paired.holds, 1);
  const auto& unpaired = by["grid[linear] > empirical by >= 1.96 unpaired se, scored by mc"];
  EXPECT_EQ(unpaired.instances, 2);
  EXPECT_EQ(unpaired.holds, 0);
  EXPECT_EQ(by["grid[svp] >= empirical, scored by mc"].instances, 1);
  EXPECT_EQ(by["grid[svp] >= empirical, scored by mc"].holds, 0);
  EXPECT_NE(areabench::runner::format_significance_markdown(s).find("| 9-18, 9-19 |"), std::string::npos);
}
