// Thesis Ch. 9 orderings on the bundled synthetic MB06-like instances (orders, not values: the
// thesis's fields are not public) and the gap of each look-back order on the small instance.
// Values are in (m/s)²·m², recomputed by the shared SVP-variance objective.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "areabench/instance.hpp"
#include "areabench/registry.hpp"

namespace areabench {
namespace {

Instance load(const std::string& name) { return load_instance(std::string(AREABENCH_INSTANCES) + "/" + name + ".json"); }

struct Result {
  double value = 0;
  std::vector<double> path;
};

Result solve_with(Problem& p, const std::string& spec) {
  const SolveSummary s = make_solver(spec)->solve(p, SolveOptions{});
  EXPECT_TRUE(s.status == SolveStatus::Feasible || s.status == SolveStatus::Optimal) << spec << ": " << s.message;
  Result r;
  if (s.solution.depths_m.empty()) return r;
  r.value = p.report(s.solution).front().value;
  r.path = s.solution.depths_m;
  return r;
}

double mean(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / v.size(); }

// Fig. 9-13 (Lr = 1 km): thesis 2-step 2.3295e10 >= yoyo 2.3284e10 >= 1-step 2.3078e10 >>
// predetermined 1.4338e10 (62 % of the best). Measured here: 2-step 2.1025e5 >= yoyo 2.1011e5
// (+0.06 %) >= 1-step 2.0655e5 >> predetermined 1.3028e5 (62 % of the best).
TEST(ThesisFig913, TwoStepAboveYoyoAboveOneStepFarAbovePredetermined) {
  auto p = make_problem("svp_path", load("mb06-b5"));
  const Result one = solve_with(*p, "lookback:n=1"), two = solve_with(*p, "lookback:n=2"), yoyo = solve_with(*p, "yoyo"),
            pre = solve_with(*p, "predetermined");
  EXPECT_GE(two.value, yoyo.value);
  EXPECT_GE(yoyo.value, one.value);
  const double best = std::max({one.value, two.value, yoyo.value});
  EXPECT_LE(pre.value, 0.75 * best);
  EXPECT_GE(one.value, 1.5 * pre.value);
  EXPECT_GE(yoyo.value, 1.5 * pre.value);
  RecordProperty("lookback1", std::to_string(one.value));
  RecordProperty("lookback2", std::to_string(two.value));
  RecordProperty("yoyo", std::to_string(yoyo.value));
  RecordProperty("predetermined", std::to_string(pre.value));
}

// Longer history does not hurt here: the 3-step look-back (about 20 CPU-s) is at least the 2-step
// (measured 2.1039e5, the path GA and local search also find).
TEST(ThesisFig913, ThreeStepAtLeastTwoStep) {
  auto p = make_problem("svp_path", load("mb06-b5"));
  const Result two = solve_with(*p, "lookback:n=2"), three = solve_with(*p, "lookback:n=3");
  EXPECT_GE(three.value, two.value);
}

// Fig. 9-16 (Lr = 400 m): thesis 1-step 1.378e10 > yoyo 1.240e10 (+11 %) > predetermined
// 1.041e10, the look-back staying in the upper layer. Measured here: 1-step 1.906e5, yoyo
// 1.318e5 (+45 %), predetermined 1.188e5; look-back mean depth 20.3 m vs the yoyo's 39.1 m.
TEST(ThesisFig916, LookbackClearlyAboveYoyoAndShallow) {
  auto p = make_problem("svp_path", load("mb06-b5-lr400"));
  const Result one = solve_with(*p, "lookback:n=1"), yoyo = solve_with(*p, "yoyo"), pre = solve_with(*p, "predetermined");
  EXPECT_GE(one.value, 1.15 * yoyo.value);  // a clear margin: at least 15 % (measured 45 %)
  EXPECT_GT(yoyo.value, pre.value);
  EXPECT_LT(mean(one.path), mean(yoyo.path) - 10.0);
  // Upper layer: no waypoint in the bottom third of [UB, LB] = [5, 80] m.
  EXPECT_LT(*std::max_element(one.path.begin(), one.path.end()), 55.0);
}

// The gap (optimum - look-back) / optimum for n = 0..N on small.json (N = 6). Measured: 3.0 %,
// 1.7 %, 0.42 %, then 0 from n = 3 on.
TEST(ThesisLookbackOrder, GapToExhaustiveOnSmall) {
  const Instance inst = load("small");
  auto p = make_problem("svp_path", inst);
  const double opt = solve_with(*p, "exhaustive").value;
  const int N = inst.stages();
  std::vector<double> gap;
  for (int n = 0; n <= N; ++n) gap.push_back((opt - solve_with(*p, "lookback:n=" + std::to_string(n)).value) / opt);
  for (int n = 0; n <= N; ++n) {
    SCOPED_TRACE(n);
    EXPECT_GE(gap[n], -1e-9);  // nothing beats exhaustive
    if (n > 0) {
      EXPECT_LE(gap[n], gap[n - 1] + 1e-9);  // longer history never hurt here (verified)
    }
  }
  EXPECT_GT(gap[0], 0.01);  // isolated segments leave a real gap
  EXPECT_NEAR(gap[N - 1], 0.0, 1e-9);
  EXPECT_NEAR(gap[N], 0.0, 1e-9);
}

}  // namespace
}  // namespace areabench
