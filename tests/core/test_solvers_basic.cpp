#include <gtest/gtest.h>

#include <functional>

#include "areabench/errors.hpp"
#include "areabench/graph.hpp"
#include "areabench/oa/svp_variance.hpp"
#include "areabench/registry.hpp"
#include "areabench/solvers/baselines.hpp"
#include "helpers.hpp"

namespace areabench {
namespace {

// Independent brute force: every level sequence, checked with check_path, scored by a full
// (non-incremental) evaluation.
double brute_force(const Instance& inst, std::vector<double>* best_path) {
  oa::SvpVarianceObjective obj(inst);
  const int N = inst.stages();
  std::vector<double> levels;
  for (double z = inst.auv.depth_min_m; z <= inst.auv.depth_max_m + 1e-9; z += inst.graph.level_spacing_m) levels.push_back(z);
  std::vector<double> z(N + 1, inst.auv.start_depth_m);
  double best = -1;
  std::function<void(int)> rec = [&](int k) {
    if (k > N) {
      try {
        check_path(inst, z);
      } catch (const InfeasibleSolution&) {
        return;
      }
      const double v = obj.reduction(z);
      if (v > best) best = v, *best_path = z;
      return;
    }
    for (double l : levels) {
      z[k] = l;
      if (std::abs(z[k] - z[k - 1]) > inst.graph.stage_spacing_m * std::tan(inst.auv.max_pitch_deg * M_PI / 180) + 1e-6) continue;
      rec(k + 1);
    }
  };
  rec(1);
  return best;
}

SolveSummary run(const std::string& solver, Problem& p, SolveOptions o = {}) {
  return make_solver(solver)->solve(p, o);
}

TEST(Exhaustive, EqualsIndependentBruteForce) {
  for (const char* name : {"fig7-10.json", "small.json"}) {
    const Instance inst = test::bundled(name);
    auto p = make_problem("svp_path", inst);
    const SolveSummary s = run("exhaustive", *p);
    ASSERT_EQ(s.status, SolveStatus::Optimal) << s.message;
    std::vector<double> bp;
    const double bf = brute_force(inst, &bp);
    const double v = p->report(s.solution).front().value;
    EXPECT_NEAR(v, bf, 1e-9 * bf) << name;
    EXPECT_EQ(s.evaluations, static_cast<long long>(PathGraph(inst).path_count().to_uint64()));
  }
}

TEST(Exhaustive, RefusesTooManyPaths) {
  const Instance inst = test::bundled("mb06-b5.json");
  auto p = make_problem("svp_path", inst);
  const SolveSummary s = run("exhaustive", *p);
  EXPECT_EQ(s.status, SolveStatus::Unsupported);
  EXPECT_NE(s.message.find("3486784401"), std::string::npos) << s.message;
  EXPECT_TRUE(s.solution.empty());
  const SolveSummary t = run("exhaustive:max_paths=100", *make_problem("svp_path", test::bundled("small.json")));
  EXPECT_EQ(t.status, SolveStatus::Unsupported);
}

TEST(Exhaustive, HonoursEvaluationBudget) {
  const Instance inst = test::bundled("small.json");
  auto p = make_problem("svp_path", inst);
  SolveOptions o;
  o.budget.max_evaluations = 300;
  const SolveSummary s = run("exhaustive", *p, o);
  EXPECT_EQ(s.status, SolveStatus::Timeout);
  EXPECT_LE(s.evaluations, 300 + 256);
  EXPECT_FALSE(s.solution.empty());
}

TEST(Baselines, YoyoBouncesAtMaxPitch) {
  const Instance inst = test::bundled("mb06-b5.json");
  const PathGraph g(inst);
  EXPECT_EQ(solvers::yoyo_path(g), (std::vector<double>{5, 80, 5, 80, 5, 80, 5, 80, 5, 80, 5}));
  const Instance s = test::bundled("small.json");  // two 10 m levels per stage
  EXPECT_EQ(solvers::yoyo_path(PathGraph(s)), (std::vector<double>{5, 25, 45, 65, 45, 25, 5}));
}

TEST(Baselines, PredeterminedStaysAtLargestPriorError) {
  const Instance inst = test::bundled("mb06-b5.json");
  const PathGraph g(inst);
  const auto z = solvers::predetermined_path(g, inst);
  // The level of largest mean σ² along the section, found independently on a 100 m grid.
  double best = -1, target = 0;
  for (double l : g.levels_m()) {
    double s = 0;
    for (double r = 0; r <= 10000; r += 100) s += std::pow(inst.svp.sigma_m_s.at(r, l), 2);
    if (s > best) best = s, target = l;
  }
  for (size_t k = 1; k < z.size(); ++k) EXPECT_DOUBLE_EQ(z[k], target) << k;
}

TEST(Registry, UnknownNamesAndParametersListTheKnownOnes) {
  try {
    make_solver("nosuch");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("exhaustive"), std::string::npos) << e.what();
  }
  try {
    make_solver("exhaustive:foo=1");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_paths"), std::string::npos) << e.what();
  }
  EXPECT_THROW(make_solver("exhaustive:max_paths=abc"), std::invalid_argument);
  EXPECT_THROW(make_solver("exhaustive:max_paths"), std::invalid_argument);
  EXPECT_THROW(make_problem("nosuch", test::bundled("small.json")), std::invalid_argument);
}

TEST(Objective, CountsItsOwnEvaluations) {
  const Instance inst = test::bundled("small.json");
  auto p = make_problem("svp_path", inst);
  Solution s;
  s.depths_m = {5, 25, 45, 65, 45, 25, 5};
  const long long before = p->objective().evaluations();
  p->objective().evaluate(s);
  p->objective().evaluate(s);
  EXPECT_EQ(p->objective().evaluations() - before, 2);
  const auto d = p->report(s);  // reporting does not count
  EXPECT_EQ(p->objective().evaluations() - before, 2);
  ASSERT_EQ(d.front().name, "svp_variance.reduction");
  EXPECT_EQ(d.front().unit, "(m/s)^2*m^2");
  auto fig = [&](const std::string& n) {
    for (const auto& x : d)
      if (x.name == n) return x.value;
    ADD_FAILURE() << "no figure " << n;
    return 0.0;
  };
  const double prior = fig("svp_variance.prior_total"), post = fig("svp_variance.posterior_total");
  // posterior = prior - reduction + unresolved (Λc2 = 0 here)
  EXPECT_NEAR(post, prior - d[0].value + fig("svp_variance.unresolved_total"), 1e-9 * prior);
}

}  // namespace
}  // namespace areabench
