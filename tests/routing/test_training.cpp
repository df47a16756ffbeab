// The training side of adaptive routing (solvers/common/routing_train, problems/adaptive_routing):
// the Q recursion on a hand-made simulation, and the problem on its bundled two-regime instance.
#include <gtest/gtest.h>

#include <cmath>

#include "areabench/instance.hpp"
#include "areabench/problems/adaptive_routing.hpp"
#include "areabench/routing/policy.hpp"
#include "common/routing_train.hpp"

using namespace areabench;
using namespace areabench::routing;

// The training recursion on a hand-made simulation: 3 candidates, a node at waypoint 1 with a
// branch that has a further branch (Eq. 7.7: Q of a child = min over its continuations).
TEST(RoutingTraining, QFactorsByBackwardRecursionAndLooKernel) {
  RoutingSimulation sim;
  sim.truths = 20;
  sim.candidates = 3;
  sim.groups = 1;
  const std::vector<std::vector<double>> cands{{5, 10, 20, 20}, {5, 10, 40, 40}, {5, 10, 40, 30}};
  // Distinct segments: stage 1 (5->10), stage 2 (10->20), (10->40), stage 3 (20->20), (40->40), (40->30).
  sim.segments = {{1, 5, 10}, {2, 10, 20}, {2, 10, 40}, {3, 20, 20}, {3, 40, 40}, {3, 40, 30}};
  sim.features.assign(20 * 6, 0.0);
  sim.cost.resize(20 * 3);
  for (int t = 0; t < 20; ++t) {
    const bool a = t < 10;
    sim.features[t * 6 + 0] = a ? 1500.0 + 0.01 * t : 1510.0 + 0.01 * t;  // segment 1 says which cluster
    sim.features[t * 6 + 2] = a ? 0.5 : (t % 2 ? 1.0 : 0.0);             // segment (10->40) says which of 1, 2
    sim.cost[t * 3 + 0] = a ? 1.0 : 3.0;
    sim.cost[t * 3 + 1] = a ? 2.0 : (t % 2 ? 1.5 : 2.5);
    sim.cost[t * 3 + 2] = a ? 2.0 : (t % 2 ? 2.5 : 1.5);
  }
  Instance inst;
  inst.graph.stage_spacing_m = 1000;
  inst.graph.level_spacing_m = 10;
  solvers::RoutingTrainOptions o;
  o.groups = 1;
  o.h = 0;
  const Policy p = solvers::train_policy(sim, cands, inst, o);
  ASSERT_EQ(p.nodes.size(), 2u);
  const auto& n1 = p.nodes[0];
  EXPECT_EQ(n1.stage, 1);
  ASSERT_EQ(n1.child_count(), 2);
  for (int t = 0; t < 20; ++t) {
    EXPECT_DOUBLE_EQ(n1.train_q[t * 2 + 0], sim.cost[t * 3 + 0]);
    EXPECT_DOUBLE_EQ(n1.train_q[t * 2 + 1], std::min(sim.cost[t * 3 + 1], sim.cost[t * 3 + 2]));
  }
  EXPECT_DOUBLE_EQ(n1.q_scale, 2.0);
  // Standardisation: training mean of segment 1's feature.
  EXPECT_NEAR(n1.feature_mean[0], 1505.095, 1e-9);
  // The trained policy sends cluster A to candidate 0 and cluster B into the branch.
  struct Src : FeatureSource {
    double f[6];
    const double* segment(int s, double zf, double zt) const override {
      if (s == 1) return &f[0];
      if (s == 2) return zt == 20 ? &f[1] : &f[2];
      return zf == 20 ? &f[3] : (zt == 40 ? &f[4] : &f[5]);
    }
  } src;
  for (double& v : src.f) v = 0;
  int cand = -1;
  src.f[0] = 1500.05;
  walk(p, src, 3, &cand);
  EXPECT_EQ(cand, 0);
  src.f[0] = 1510.05;
  src.f[2] = 1.0;  // in cluster B, odd truths (feature 1) have candidate 1 better
  walk(p, src, 3, &cand);
  EXPECT_EQ(cand, 1);
}
