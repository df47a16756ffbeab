// The memo tables of the yoyo objective and of the parameter solvers are bounded (lru_cache.hpp):
// with a cap far below what the run needs, the tables stay within it, entries are evicted, and
// every value is bit-identical to the run with the default cap.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "areabench/params.hpp"
#include "areabench/problems/yoyo_params.hpp"
#include "areabench/registry.hpp"
#include "helpers.hpp"
#include "yoyo_test_helpers.hpp"

namespace areabench {
namespace {

using test::params;

// The objective behind report() (the test stream under seeding=streams), whose memo the reports fill.
const yoyo::YoyoObjective& yoyo_of(Problem& p) { return dynamic_cast<YoyoParamsProblem&>(p).report_objective(); }

void expect_within_cap(const LruCacheStats& s, const char* what, bool evicted = true) {
  SCOPED_TRACE(what);
  if (evicted) {
    EXPECT_GT(s.evictions, 0);
  }
  // The cap holds, except that the newest entry is kept even when it alone is larger.
  EXPECT_TRUE(s.bytes <= s.capacity_bytes || s.entries == 1) << s.bytes << " bytes in " << s.entries << " entries, cap "
                                                            << s.capacity_bytes;
}

// 16 grid points and gamma = inf, visited twice (the second pass re-reads evicted points), 4
// truths. memo_mb = 0.004 (4 KB; 1 KB for the scores, about 3 of the 4-truth scores, and one
// per-truth data set of about 5.5 KB, kept alone) and 0.03 (about 20 scores and 4 data sets): both
// tables evict and every figure equals the run with the default cap.
TEST(YoyoMemo, CappedTablesHoldTheCapAndGiveIdenticalResults) {
  const Instance inst = test::bundled("mb06-b5.json");
  for (const auto& [ev, mb] : std::vector<std::pair<std::string, double>>{{"svp", 0.004}, {"svp", 0.03}, {"linear", 0.03}}) {
    SCOPED_TRACE(ev + " memo_mb=" + std::to_string(mb));
    auto ref = make_problem("yoyo_params:evaluator=" + ev + ",truths=4,threads=1", inst);
    auto cap = make_problem("yoyo_params:evaluator=" + ev + ",truths=4,threads=1,memo_mb=" + format_number(mb), inst);
    std::vector<std::pair<double, double>> pts;
    for (int p : inst.yoyo.grid_p)
      for (double g : inst.yoyo.grid_gamma_per_s) pts.emplace_back(p, g);
    pts.emplace_back(20, HUGE_VAL);
    for (int pass = 0; pass < 2; ++pass)
      for (const auto& [p, g] : pts) {
        const auto a = ref->report(params(p, g)), b = cap->report(params(p, g));
        ASSERT_EQ(a.size(), b.size());
        for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].value, b[i].value) << a[i].name << " at p=" << p << " gamma=" << g;
        const auto sa = yoyo_of(*ref).score(static_cast<int>(p), g), sb = yoyo_of(*cap).score(static_cast<int>(p), g);
        ASSERT_EQ(sa.per_truth.size(), 4u);
        for (size_t t = 0; t < sa.per_truth.size(); ++t) EXPECT_EQ(sa.per_truth[t].posterior, sb.per_truth[t].posterior);
      }
    const LruCacheStats sc = yoyo_of(*cap).score_memo_stats(), tc = yoyo_of(*cap).truth_memo_stats();
    const auto bytes = static_cast<std::size_t>(mb * 1024 * 1024);
    EXPECT_EQ(sc.capacity_bytes, bytes / 4);
    EXPECT_EQ(tc.capacity_bytes, bytes / 4 * 3);
    expect_within_cap(sc, "scores", mb < 0.01);
    expect_within_cap(tc, "per-truth");
    if (mb < 0.01) {
      EXPECT_LT(sc.entries, pts.size());
    } else {
      EXPECT_GE(tc.entries, 2u);
    }
    // The default cap (256 MB) holds the whole run: 17 scores, nothing evicted, and the second
    // pass is answered from the score table.
    const LruCacheStats sr = yoyo_of(*ref).score_memo_stats();
    EXPECT_EQ(sr.entries, pts.size());
    EXPECT_EQ(sr.evictions, 0);
    EXPECT_GE(sr.hits, static_cast<long long>(pts.size()));
    EXPECT_EQ(sr.capacity_bytes, std::size_t{256} * 1024 * 1024 / 4);
    EXPECT_EQ(yoyo_of(*ref).truth_memo_stats().evictions, 0);
  }
}

// The mc evaluator's per-(truth, data set, values) table under memo_mb = 0.001: identical values
// (the realization stream of truth t does not depend on what was computed before).
TEST(YoyoMemo, CappedMonteCarloTableGivesIdenticalResults) {
  Instance inst = test::bundled("mb06-b5.json");
  inst.acoustics.pe.dr_m = 40;  // coarse PE: the test is about the memo, not the acoustics
  inst.acoustics.pe.dz_m = 1;
  inst.acoustics.pe.pade_terms = 3;
  auto ref = make_problem("yoyo_params:evaluator=mc,truths=2,realizations=2,threads=1", inst);
  auto cap = make_problem("yoyo_params:evaluator=mc,truths=2,realizations=2,threads=1,memo_mb=0.001", inst);
  for (int pass = 0; pass < 2; ++pass)
    for (const auto& [p, g] : std::vector<std::pair<double, double>>{{20, 0.5}, {40, 1.3}, {20, HUGE_VAL}}) {
      const auto a = ref->report(params(p, g)), b = cap->report(params(p, g));
      for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].value, b[i].value) << a[i].name;
    }
  expect_within_cap(yoyo_of(*cap).truth_memo_stats(), "mc per-truth");
  expect_within_cap(yoyo_of(*cap).score_memo_stats(), "mc scores");
}

TEST(YoyoMemo, MemoMbIsValidatedAndReadFromTheEnvironment) {
  const Instance inst = test::bundled("small.json");
  EXPECT_THROW(make_problem("yoyo_params:evaluator=svp,memo_mb=-1", inst), std::exception);
  ::setenv("AREABENCH_MEMO_MB", "2", 1);
  auto p = make_problem("yoyo_params:evaluator=svp,truths=2", inst);
  EXPECT_EQ(yoyo_of(*p).score_memo_stats().capacity_bytes, std::size_t{2} * 1024 * 1024 / 4);
  auto q = make_problem("yoyo_params:evaluator=svp,truths=2,memo_mb=8", inst);  // the parameter wins
  EXPECT_EQ(yoyo_of(*q).truth_memo_stats().capacity_bytes, std::size_t{8} * 1024 * 1024 / 4 * 3);
  ::setenv("AREABENCH_MEMO_MB", "lots", 1);
  EXPECT_THROW(make_problem("yoyo_params:evaluator=svp,truths=2", inst), std::exception);
  ::unsetenv("AREABENCH_MEMO_MB");
}

// The solvers' point memo (ParamEvaluator) under AREABENCH_MEMO_MB = 0.0005 (524 bytes, about 3
// points): lattice descent revisits neighbours, so points are evicted and scored again, yet the
// answer is the same as with the default cap; the stats keep only the points still in the memo
// and say how many were dropped.
TEST(YoyoMemo, SolverPointMemoIsCappedWithTheSameAnswer) {
  const Instance inst = test::bundled("mb06-b5.json");
  auto run = [&](const char* env) {
    if (env) ::setenv("AREABENCH_MEMO_MB", env, 1);
    auto problem = make_problem("yoyo_params:evaluator=svp,truths=4,threads=1", inst);
    const SolveSummary s = make_solver("lattice")->solve(*problem, SolveOptions{});
    ::unsetenv("AREABENCH_MEMO_MB");
    return std::make_pair(s, problem->objective().evaluations());
  };
  const auto [ref, ref_evals] = run(nullptr);
  const auto [cap, cap_evals] = run("0.0005");
  ASSERT_EQ(ref.status, SolveStatus::Feasible) << ref.message;
  ASSERT_EQ(cap.status, SolveStatus::Feasible) << cap.message;
  EXPECT_EQ(cap.solution.params, ref.solution.params);
  EXPECT_EQ(ref.stats.count("memo_evicted"), 0u);
  ASSERT_EQ(cap.stats.count("memo_evicted"), 1u);
  EXPECT_GT(cap.stats.at("memo_evicted"), 0);
  EXPECT_GT(cap_evals, ref_evals);  // evicted points were scored again
  int f_ref = 0, f_cap = 0;
  for (const auto& [k, v] : ref.stats) f_ref += k.rfind("f(", 0) == 0;
  for (const auto& [k, v] : cap.stats) {
    if (k.rfind("f(", 0) != 0) continue;
    ++f_cap;
    EXPECT_EQ(v, ref.stats.at(k)) << k;  // a point kept has the value of the uncapped run
  }
  EXPECT_EQ(static_cast<long long>(f_ref), ref_evals);
  EXPECT_LE(f_cap, 4);
  EXPECT_GE(f_cap, 1);
}

}  // namespace
}  // namespace areabench
