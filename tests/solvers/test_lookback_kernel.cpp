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

// begin_children + pushes below + leaf_gains (the look-back's backward window DFS) against
// pushing each child on the same stack, with and without a prior below the children.
void check_children(const std::string& name, int trials) {
  const Instance inst = load(name);
  const PathGraph g(inst);
  oa::SvpVarianceObjective obj(inst);
  oa::SegmentBlockSet set(obj.model(), obj.model().weights().cwiseSqrt());
  oa::BlockWindow win(set), ref(set);
  std::mt19937_64 rng(5);
  const double dr = g.stage_spacing(), rmax = inst.section.max_range_m;
  const int N = g.stages();
  for (int t = 0; t < trials; ++t) {
    const auto z = random_path(g, rng), prior = random_path(g, rng);
    const int k = 1 + static_cast<int>(rng() % (N - 1));  // children leave stage k
    win.clear();
    ref.clear();
    std::vector<int> prior_ids;
    if (t % 2)
      for (int s = N; s > 0; --s) prior_ids.push_back(set.add(s * dr, prior[s], (s - 1) * dr, prior[s - 1], false));
    for (int id : prior_ids) win.push(id), ref.push(id);
    std::vector<int> kids;
    for (int v : g.successors(g.nodes_of(z)[k]))
      if (v != g.end()) kids.push_back(set.add(k * dr, z[k], (k + 1) * dr, g.nodes()[v].depth_m, (k + 1) * dr >= rmax - 1e-9));
    win.begin_children(kids.data(), static_cast<int>(kids.size()), 0, set.columns());
    for (int j = k; j > 0; --j) {  // history pushed backwards: stage k-1 -> k first
      const int b = set.add((j - 1) * dr, z[j - 1], j * dr, z[j], false);
      win.push(b);
      ref.push(b);
      std::vector<double> gains(kids.size()), want(kids.size());
      win.leaf_gains(gains.data());
      ref.child_gains(kids.data(), static_cast<int>(kids.size()), want.data());
      for (size_t c = 0; c < kids.size(); ++c)
        EXPECT_NEAR(gains[c], want[c], 1e-9 * std::max(std::abs(want[c]), 1e-6 * ref.value())) << name << " trial " << t;
    }
    // Pop back to the children's level and check again.
    for (int j = k; j > 1; --j) win.pop(), ref.pop();
    std::vector<double> gains(kids.size()), want(kids.size());
    win.leaf_gains(gains.data());
    ref.child_gains(kids.data(), static_cast<int>(kids.size()), want.data());
    for (size_t c = 0; c < kids.size(); ++c) EXPECT_NEAR(gains[c], want[c], 1e-9 * std::max(std::abs(want[c]), 1e-6 * ref.value()));
    win.end_children();
  }
}

// add_all (blocks built on 2 threads) against add() one by one: every arc of the graph, the same
// block interval and bit-identical increments on a random window stack; a stop request leaves the
// set unchanged and returns false.
void check_add_all(const std::string& name) {
  const Instance inst = load(name);
  const PathGraph g(inst);
  oa::SvpVarianceObjective obj(inst);
  oa::SegmentBlockSet one(obj.model(), obj.model().weights().cwiseSqrt());
  oa::SegmentBlockSet all(obj.model(), obj.model().weights().cwiseSqrt());
  const double rmax = inst.section.max_range_m;
  std::vector<oa::SegmentSpec> specs;
  for (int u = 0; u < g.node_count(); ++u) {
    if (u == g.end()) continue;
    for (int v : g.successors(u)) {
      if (v == g.end()) continue;
      const double r0 = g.stage_range(g.nodes()[u].stage), r1 = g.stage_range(g.nodes()[v].stage);
      specs.push_back({r0, g.nodes()[u].depth_m, r1, g.nodes()[v].depth_m, r1 >= rmax - 1e-9});
    }
  }
  for (const auto& s : specs) one.add(s.r0, s.z0, s.r1, s.z1, s.include_end);
  EXPECT_FALSE(all.add_all(specs, 2, [] { return true; }));
  EXPECT_EQ(all.size(), 0);
  ASSERT_TRUE(all.add_all(specs, 2));
  ASSERT_EQ(all.size(), one.size());
  for (int b = 0; b < one.size(); ++b) {
    EXPECT_EQ(all.block_rows(b), one.block_rows(b)) << name << " block " << b;
    EXPECT_EQ(all.block_c0(b), one.block_c0(b));
    EXPECT_EQ(all.block_c1(b), one.block_c1(b));
  }
  oa::BlockWindow wa(all), wo(one);
  std::mt19937_64 rng(3);
  int nonzero = 0;
  for (int t = 0; t < 40; ++t) {
    const int b = static_cast<int>(rng() % static_cast<unsigned>(one.size()));
    const double a = wa.push(b), o = wo.push(b);
    EXPECT_EQ(a, o) << name << " push " << t << " block " << b;  // bit-identical, not just close
    nonzero += o > 0;
    if (wa.depth() > 6) wa.clear(), wo.clear();
  }
  EXPECT_GT(nonzero, 10);  // the stack saw real data
}

TEST(LookbackKernel, AddAllMatchesAddSmall) { check_add_all("small"); }
TEST(LookbackKernel, AddAllMatchesAddMb06) { check_add_all("mb06-b5"); }
TEST(LookbackKernel, ChildrenBelowHistoryMb06) { check_children("mb06-b5", 6); }
TEST(LookbackKernel, ChildrenBelowHistorySmall) { check_children("small", 10); }

TEST(LookbackKernel, MatchesGenericEvaluatorSmall) { check_instance("small", 20); }
TEST(LookbackKernel, MatchesGenericEvaluatorMb06) { check_instance("mb06-b5", 8); }
TEST(LookbackKernel, MatchesGenericEvaluatorMb06Lr400) { check_instance("mb06-b5-lr400", 8); }
TEST(LookbackKernel, MatchesGenericEvaluatorDeepShelf) { check_instance("deep-shelf", 4); }

}  // namespace
}  // namespace areabench
