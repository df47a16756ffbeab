// Branch and bound (solvers/bnb): equals exhaustive search on the bundled small instances and on
// randomised variants of them (correlation lengths, noise, pitch), with and without an initial
// incumbent, and its bounds are never below the optimum (a pruned optimum would show as a
// smaller value).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "areabench/instance.hpp"
#include "areabench/registry.hpp"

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
  std::vector<std::string> specs = {"bnb", "bnb:init_lookback=-1,bound_stages=1"};
  if (every_node) specs.push_back("bnb:init_lookback=-1,bound_stages=20");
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
  SolveSummary s;
  solve_value(load("fig7-10"), "bnb:bound_stages=20", &s);
  EXPECT_GT(s.stats.at("subtrees_pruned"), 0);
  EXPECT_LT(s.stats.at("leaves_evaluated"), 139);  // fewer than the 139 paths of Fig. 7-10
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
  auto p = make_problem("svp_path", inst);
  SolveOptions o;
  o.budget.max_evaluations = 3;
  SolveSummary s = make_solver("bnb:init_lookback=-1")->solve(*p, o);
  ASSERT_EQ(s.status, SolveStatus::Timeout) << s.message;
  EXPECT_GE(s.stats.at("bound"), opt * (1 - 1e-12));
  EXPECT_GE(s.stats.at("gap_rel"), 0.0);
}

}  // namespace
}  // namespace areabench
