// The look-back fast kernel (objectives/oa lookback_kernel) against the generic incremental
// evaluator of the SVP-variance objective: same increments to 1e-9 relative on random windows,
// outbound and return directions, and whole paths equal to Objective::evaluate().
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "areabench/graph.hpp"
#include "areabench/instance.hpp"
#include "areabench/oa/lookback_kernel.hpp"
#include "areabench/oa/svp_variance.hpp"

namespace areabench {
namespace {

Instance load(const std::string& name) { return load_instance(std::string(AREABENCH_INSTANCES) + "/" + name + ".json"); }

// A random graph path z0..zN.
std::vector<double> random_path(const PathGraph& g, std::mt19937_64& rng) {
  std::vector<int> ids{g.start()};
  for (int k = 0; k < g.stages(); ++k) {
    std::vector<int> s;
    for (int v : g.successors(ids.back()))
      if (v != g.end()) s.push_back(v);
    ids.push_back(s[rng() % s.size()]);
  }
  return g.depths_of(ids);
}

void check_instance(const std::string& name, int paths) {
  const Instance inst = load(name);
  const PathGraph g(inst);
  oa::SvpVarianceObjective obj(inst);
  oa::SegmentBlockSet set(obj.model(), obj.model().weights().cwiseSqrt());
  oa::BlockWindow win(set);
  std::mt19937_64 rng(11);
  const double dr = g.stage_spacing(), rmax = inst.section.max_range_m;
  for (int t = 0; t < paths; ++t) {
    const auto z = random_path(g, rng);
    const int N = g.stages();
    auto ev = obj.incremental();
    win.clear();
    double total = 0;
    for (int k = 0; k < N; ++k) {
      const int b = set.add(k * dr, z[k], (k + 1) * dr, z[k + 1], (k + 1) * dr >= rmax - 1e-9);
      const double a = ev->push(k * dr, z[k], (k + 1) * dr, z[k + 1]);
      const double f = win.push(b);
      total += a;
      EXPECT_NEAR(f, a, 1e-9 * std::max(std::abs(a), 1e-3 * total)) << name << " path " << t << " segment " << k;
    }
    Solution s;
    s.depths_m = z;
    const double full = obj.evaluate(s);
    EXPECT_NEAR(win.value(), full, 1e-9 * full);
    // Return leg on top of the outbound one (r decreasing), then pops back to a prefix.
    const auto back = random_path(g, rng);
    for (int k = N; k > 0; --k) {
      const int b = set.add(k * dr, back[k], (k - 1) * dr, back[k - 1], false);
      const double a = ev->push(k * dr, back[k], (k - 1) * dr, back[k - 1]);
      const double f = win.push(b);
      EXPECT_NEAR(f, a, 1e-9 * std::max(std::abs(a), 1e-3 * full)) << name << " return segment " << k;
    }
    for (int k = 0; k < N + 2; ++k) {
      ev->pop();
      win.pop();
    }
    EXPECT_NEAR(win.value(), ev->value(), 1e-9 * full);
  }
}

TEST(LookbackKernel, MatchesGenericEvaluatorSmall) { check_instance("small", 20); }
TEST(LookbackKernel, MatchesGenericEvaluatorMb06) { check_instance("mb06-b5", 8); }
TEST(LookbackKernel, MatchesGenericEvaluatorMb06Lr400) { check_instance("mb06-b5-lr400", 8); }
TEST(LookbackKernel, MatchesGenericEvaluatorDeepShelf) { check_instance("deep-shelf", 4); }

}  // namespace
}  // namespace areabench
