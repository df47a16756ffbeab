// Branch and bound (solvers/bnb): equals exhaustive search on the bundled small instances and on
// randomised variants of them (correlation lengths, noise, pitch), with and without an initial
// incumbent, with the window and the monotonicity bound, and its bounds are never below the
// optimum (a pruned optimum would show as a smaller value). The window bound itself: exact when
// the window is the whole path, >= the reduction of every path otherwise, and its DP maximum is
// the largest path bound.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "areabench/bench/long_section.hpp"
#include "areabench/graph.hpp"
#include "areabench/instance.hpp"
#include "areabench/oa/svp_variance.hpp"
#include "areabench/registry.hpp"
#include "areabench/solvers/bnb_bound.hpp"

namespace areabench {
namespace {

Instance load(const std::string& name) { return load_instance(std::string(AREABENCH_INSTANCES) + "/" + name + ".json"); }

double solve_value(const Instance& inst, const std::string& spec, SolveSummary* out = nullptr) {
  auto p = make_problem("svp_path", inst);
  SolveSummary s = make_solver(spec)->solve(*p, SolveOptions{});
  EXPECT_EQ(s.status, SolveStatus::Optimal) << spec << ": " << s.message;
  if (out) *out = s;
  return p->report(s.solution).front().value;
}

// every_node: the bound at every node (costly on small.json, where the dominating blocks are big).
void expect_equals_exhaustive(const Instance& inst, const std::string& label, bool every_node) {
  const double opt = solve_value(inst, "exhaustive");
  std::vector<std::string> specs = {"bnb", "bnb:init_lookback=-1,window_before=0,window_after=1",
                                    "bnb:init_lookback=-1,window_before=1,window_after=2,threads=2",
                                    "bnb:bound=monotone", "bnb:bound=monotone,init_lookback=-1,bound_stages=1"};
  if (every_node) specs.push_back("bnb:bound=monotone,init_lookback=-1,bound_stages=20");
  for (const std::string& spec : specs) {
    SolveSummary s;
    const double v = solve_value(inst, spec, &s);
    EXPECT_NEAR(v, opt, 1e-9 * std::abs(opt)) << label << " " << spec;
    EXPECT_GE(s.stats.at("root_bound"), opt * (1 - 1e-12)) << label << " " << spec;
    EXPECT_GE(s.stats.at("bound"), opt * (1 - 1e-12)) << label << " " << spec;
    EXPECT_NEAR(s.stats.at("gap_rel"), 0.0, 1e-12) << label;
  }
}

TEST(Bnb, EqualsExhaustiveOnBundledInstances) {
  expect_equals_exhaustive(load("fig7-10"), "fig7-10", true);
  expect_equals_exhaustive(load("small"), "small", false);
}

TEST(Bnb, PrunesOnFig710) {
  for (const std::string spec : {"bnb:bound=monotone,bound_stages=20", "bnb", "bnb:window_before=0,window_after=1"}) {
    SolveSummary s;
    solve_value(load("fig7-10"), spec, &s);
    EXPECT_GT(s.stats.at("subtrees_pruned"), 0) << spec;
    EXPECT_LT(s.stats.at("leaves_evaluated"), 139) << spec;  // fewer than the 139 paths of Fig. 7-10
  }
}

TEST(Bnb, NeverPrunesTheOptimumOnRandomisedInstances) {
  std::mt19937 rng(20261216);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 6; ++trial) {
    const bool small = trial % 3 == 2;
    Instance inst = load(small ? "small" : "fig7-10");
    inst.svp.Lr_m *= 0.4 + 1.6 * u(rng);
    inst.svp.Lz_m *= 0.5 + 2.0 * u(rng);
    inst.svp.noise_variance *= std::pow(10.0, -1 + 2 * u(rng));
    expect_equals_exhaustive(inst, "trial " + std::to_string(trial), !small);
  }
}

TEST(Bnb, BudgetGivesBestPathAndValidBound) {
  const Instance inst = load("small");
  const double opt = solve_value(inst, "exhaustive");
  for (const std::string spec : {"bnb:bound=monotone,init_lookback=-1", "bnb:init_lookback=-1,window_before=0,window_after=1"}) {
    auto p = make_problem("svp_path", inst);
    SolveOptions o;
    o.budget.max_evaluations = 3;
    SolveSummary s = make_solver(spec)->solve(*p, o);
    ASSERT_EQ(s.status, SolveStatus::Timeout) << spec << ": " << s.message;
    EXPECT_LE(s.evaluations, 3) << spec;
    EXPECT_GE(s.stats.at("bound"), opt * (1 - 1e-12)) << spec;
    EXPECT_GE(s.stats.at("gap_rel"), 0.0) << spec;
    EXPECT_LE(s.stats.at("bound"), s.stats.at("root_bound")) << spec;
  }
}

// Every start-end path of g (node sequences start .. stage N).
std::vector<std::vector<int>> all_paths(const PathGraph& g) {
  std::vector<std::vector<int>> out;
  std::vector<int> nodes{g.start()};
  auto dfs = [&](auto&& self, int u) -> void {
    if (static_cast<int>(nodes.size()) == g.stages() + 1) {
      out.push_back(nodes);
      return;
    }
    for (int v : g.successors(u))
      if (v != g.end()) {
        nodes.push_back(v);
        self(self, v);
        nodes.pop_back();
      }
  };
  dfs(dfs, g.start());
  return out;
}

// path_bound >= R(path) for the paths (every `stride`-th), root() = the largest path bound >= the
// optimum, and the prefix decomposition step + completion agrees with the DP.
// The window sizes and table threads; max_tuples and stop at their defaults.
solvers::WindowBoundOptions window(int before, int after, int threads) {
  solvers::WindowBoundOptions o;
  o.before = before;
  o.after = after;
  o.threads = threads;
  return o;
}

void expect_valid_window_bound(const Instance& inst, const solvers::WindowBoundOptions& o, int stride,
                               const std::string& label) {
  const PathGraph g(inst);
  const oa::SvpVarianceObjective obj(inst);
  const solvers::WindowBound wb(g, obj.model(), o);
  const std::vector<std::vector<int>> paths = all_paths(g);
  ASSERT_EQ(static_cast<double>(paths.size()), g.path_count().to_double()) << label;
  double best_bound = -1, best_value = -1;
  for (size_t i = 0; i < paths.size(); ++i) {
    const double b = wb.path_bound(paths[i]);
    best_bound = std::max(best_bound, b);
    if (i % stride != 0) continue;
    const double r = obj.reduction(g.depths_of(paths[i]));
    best_value = std::max(best_value, r);
    EXPECT_GE(b, r * (1 - 1e-10)) << label << " path " << i;
    // The closed terms of a prefix plus the DP value bound the path (k = 0 .. N).
    double closed = 0;
    for (int k = 0; k <= g.stages(); ++k) {
      if (k > 0) closed += wb.step(paths[i], k);
      EXPECT_GE(closed + wb.completion(paths[i], k), b * (1 - 1e-12)) << label << " path " << i << " k " << k;
    }
  }
  EXPECT_NEAR(wb.root(), best_bound, 1e-12 * best_bound) << label;
  EXPECT_GE(wb.root(), best_value) << label;
}

TEST(Bnb, WindowBoundIsExactWhenTheWindowIsThePath) {
  for (const std::string name : {"fig7-10", "small"}) {
    const Instance inst = load(name);
    const PathGraph g(inst);
    const oa::SvpVarianceObjective obj(inst);
    const solvers::WindowBound wb(g, obj.model(), window(g.stages(), g.stages(), 1));
    const std::vector<std::vector<int>> paths = all_paths(g);
    for (size_t i = 0; i < paths.size(); i += name == "small" ? 97 : 1) {
      const double r = obj.reduction(g.depths_of(paths[i]));
      EXPECT_NEAR(wb.path_bound(paths[i]), r, 1e-9 * r) << name << " path " << i;
    }
  }
}

TEST(Bnb, WindowBoundAboveEveryPathOnRandomisedInstances) {
  std::mt19937 rng(20261218);
  std::uniform_real_distribution<double> u(0, 1);
  expect_valid_window_bound(load("small"), window(2, 2, 2), 13, "small 2/2");
  for (int trial = 0; trial < 8; ++trial) {
    Instance inst = load("fig7-10");
    inst.svp.Lr_m *= 0.3 + 2.7 * u(rng);
    inst.svp.Lz_m *= 0.3 + 2.7 * u(rng);
    inst.svp.noise_variance *= std::pow(10.0, -2 + 3 * u(rng));
    const solvers::WindowBoundOptions o = window(trial % 3, 1 + trial % 2, 1);
    expect_valid_window_bound(inst, o, 1,
                              "trial " + std::to_string(trial) + " window " + std::to_string(o.before) + "/" +
                                  std::to_string(o.after));
  }
}

// Stopped before any table: every column's term is R_c(all dominating data), so the root is the
// monotonicity root bound R(U) (computed by the other code path) and still above every path.
TEST(Bnb, StoppedTablesFallBackToTheMonotoneRoot) {
  const Instance inst = load("small");
  const PathGraph g(inst);
  const oa::SvpVarianceObjective obj(inst);
  solvers::WindowBoundOptions o = window(2, 2, 1);
  o.stop = [] { return true; };
  const solvers::WindowBound wb(g, obj.model(), o);
  EXPECT_FALSE(wb.complete());
  EXPECT_EQ(wb.incomplete_columns(), wb.columns());
  SolveSummary mono;
  solve_value(inst, "bnb:bound=monotone,safety=0", &mono);  // the raw R(U)
  EXPECT_NEAR(wb.root(), mono.stats.at("root_bound"), 1e-9 * wb.root());
  for (const auto& path : all_paths(g))
    EXPECT_NEAR(wb.path_bound(path), wb.root(), 1e-9 * wb.root());
  EXPECT_GT(wb.root(), solve_value(inst, "exhaustive"));
}

TEST(Bnb, WindowsNarrowToTheTupleLimit) {
  const Instance inst = load("small");
  const PathGraph g(inst);
  const oa::SvpVarianceObjective obj(inst);
  solvers::WindowBoundOptions o = window(3, 3, 1);
  o.max_tuples = 1;  // nothing fits: narrowed to the one-segment minimum
  const solvers::WindowBound wb(g, obj.model(), o);
  EXPECT_EQ(wb.before() + wb.after(), 1);
  EXPECT_GE(wb.root(), solve_value(inst, "exhaustive"));
}


// The set-up under a time budget that fits every column's conditioning is the unlimited one:
// the same tables (every path bound bit-identical), and bnb with that budget returns the same
// proven optimum and path as without.
TEST(Bnb, WindowBoundUnderAFittingBudgetIsTheUnlimitedOne) {
  const Instance inst = load("small");
  const PathGraph g(inst);
  const oa::SvpVarianceObjective obj(inst);
  const solvers::WindowBound free(g, obj.model(), window(2, 2, 1));
  solvers::WindowBoundOptions o = window(2, 2, 1);
  o.seconds_left = [] { return 1e6; };
  const solvers::WindowBound timed(g, obj.model(), o);
  EXPECT_EQ(timed.monotone_columns(), 0);
  EXPECT_EQ(timed.prior_columns(), 0);
  EXPECT_TRUE(timed.complete());
  EXPECT_EQ(timed.root(), free.root());
  for (const auto& path : all_paths(g)) ASSERT_EQ(timed.path_bound(path), free.path_bound(path));
  auto p1 = make_problem("svp_path", inst), p2 = make_problem("svp_path", inst);
  SolveOptions limited;
  limited.budget.time_limit_s = 600;
  const SolveSummary a = make_solver("bnb")->solve(*p1, SolveOptions{}), b = make_solver("bnb")->solve(*p2, limited);
  ASSERT_EQ(a.status, SolveStatus::Optimal);
  ASSERT_EQ(b.status, SolveStatus::Optimal);
  EXPECT_EQ(a.solution.depths_m, b.solution.depths_m);
  EXPECT_EQ(a.stats.at("bound"), b.stats.at("bound"));
  EXPECT_EQ(b.stats.at("window_columns_monotone"), 0);
  EXPECT_NEAR(p1->report(a.solution).front().value, solve_value(inst, "exhaustive"), 1e-9 * b.stats.at("bound"));
}

// No time for any conditioning: every column takes R_c(U) from the banded OA (raised by its stated
// error), so the root is the monotonicity root R(U) of the dense code path to 1e-9 and bounds
// every path; no column falls back to the prior.
TEST(Bnb, UnaffordableColumnsTakeTheBandedMonotoneTerm) {
  const Instance inst = load("small");
  const PathGraph g(inst);
  const oa::SvpVarianceObjective obj(inst);
  solvers::WindowBoundOptions o = window(2, 2, 1);
  o.seconds_left = [] { return 1e-6; };
  const solvers::WindowBound wb(g, obj.model(), o);
  EXPECT_EQ(wb.monotone_columns(), wb.columns());
  EXPECT_EQ(wb.prior_columns(), 0);
  EXPECT_EQ(wb.windows(), 0);
  SolveSummary mono;
  solve_value(inst, "bnb:bound=monotone,safety=0", &mono);
  EXPECT_NEAR(wb.root(), mono.stats.at("root_bound"), 1e-9 * wb.root());
  EXPECT_LT(wb.root(), obj.model().prior_total());
  const std::vector<std::vector<int>> paths = all_paths(g);
  for (size_t i = 0; i < paths.size(); i += 37) EXPECT_GE(wb.path_bound(paths[i]), obj.reduction(g.depths_of(paths[i])));
}

// A 40-stage section (mb06-b5 mirrored to 40 km): the conditioning of one column would be a
// Cholesky of ~8000 dominating data, so under a 6-s budget bnb tables none, bounds every column
// by R_c(U) and returns at its budget with a proven gap of a few per cent (the set-up is the
// look-back and one banded OA: seconds, linear in the stages).
TEST(Bnb, LongSectionReturnsAProvenGapWithinItsBudget) {
  const Instance inst = bench::long_section(40, AREABENCH_INSTANCES);
  auto p = make_problem("svp_path", inst);
  SolveOptions so;
  so.budget.time_limit_s = 6;
  const auto t0 = std::chrono::steady_clock::now();
  const SolveSummary s = make_solver("bnb:threads=1")->solve(*p, so);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(s.status, SolveStatus::Timeout) << s.message;
  // Within its budget but for the parts that are not interruptible (the look-back's last window
  // units, the one banded OA of R(U)): about 2 s of CPU here, stretched by the machine's load.
  EXPECT_LT(wall, 2 * 6 + 6.0);
  EXPECT_EQ(s.stats.at("window_columns_monotone"), 41);
  EXPECT_EQ(s.stats.at("window_columns_prior"), 0);
  const double value = p->report(s.solution).front().value;
  EXPECT_GE(s.stats.at("bound"), value);
  EXPECT_GT(s.stats.at("gap_rel"), 0.005);
  EXPECT_LT(s.stats.at("gap_rel"), 0.08);
  EXPECT_NE(s.message.find("R_c(all dominating data)"), std::string::npos) << s.message;
}

// The same section with bound=monotone: R(U) of ~8000 dominating data does not fit a dense
// Cholesky in 6 s, so the root bound comes from the banded OA (not the prior variance) and still
// bounds the incumbent.
TEST(Bnb, LongSectionMonotoneRootIsTheBandedRU) {
  const Instance inst = bench::long_section(40, AREABENCH_INSTANCES);
  auto p = make_problem("svp_path", inst);
  SolveOptions so;
  so.budget.time_limit_s = 6;
  const SolveSummary s = make_solver("bnb:bound=monotone")->solve(*p, so);
  EXPECT_EQ(s.status, SolveStatus::Timeout) << s.message;
  EXPECT_EQ(s.stats.at("root_bound_banded"), 1.0);
  EXPECT_EQ(s.stats.at("root_bound_prior"), 0.0);
  const oa::SvpVarianceObjective obj(inst);
  EXPECT_LT(s.stats.at("root_bound"), obj.model().prior_total());
  const double value = p->report(s.solution).front().value;
  EXPECT_GE(s.stats.at("bound"), value);
  EXPECT_LT(s.stats.at("gap_rel"), 0.08);
}

}  // namespace
}  // namespace areabench
