// The training side of adaptive routing (solvers/common/routing_train, problems/adaptive_routing):
// the Q recursion on a hand-made simulation, and the problem on its bundled two-regime instance.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

#include "areabench/errors.hpp"
#include "areabench/instance.hpp"
#include "areabench/problems/adaptive_routing.hpp"
#include "areabench/registry.hpp"
#include "areabench/routing/policy.hpp"
#include "areabench/solvers/routing_train.hpp"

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

// features=posterior (issue 26): the projection is the best linear predictor of each child's next
// segment mean from the flown features. Here segment 1 has 2 groups, a and b; the (10->40)
// segment reads 3a + noise-free, the (10->20) one reads b, so both predictors are exact (R² ≈ 1)
// and the standardised posterior features are ±(a - ā)/sd(a) and ±(b - b̄)/sd(b).
TEST(RoutingTraining, PosteriorFeaturesAreTheBestLinearPredictorAndRoundTrip) {
  RoutingSimulation sim;
  const int T = 30;
  sim.truths = T;
  sim.candidates = 2;
  sim.groups = 2;
  const std::vector<std::vector<double>> cands{{5, 10, 20}, {5, 10, 40}};
  sim.segments = {{1, 5, 10}, {2, 10, 20}, {2, 10, 40}};
  sim.features.assign(static_cast<size_t>(T) * 3 * 2, 0.0);
  sim.cost.resize(static_cast<size_t>(T) * 2);
  double am = 0, bm = 0;
  for (int t = 0; t < T; ++t) {
    const double a = 1500 + std::sin(1.3 * t), b = 1500 + std::cos(0.7 * t);
    am += a / T;
    bm += b / T;
    double* f = sim.features.data() + static_cast<size_t>(t) * 6;
    f[0] = a, f[1] = b;
    f[2] = f[3] = b;                    // (10->20): b
    f[4] = f[5] = 3 * (a - 1500) + 1490;  // (10->40): 3a, shifted
    sim.cost[t * 2 + 0] = 1.0 + (b > 1500 ? 1.0 : 0.0);
    sim.cost[t * 2 + 1] = 1.5;
  }
  Instance inst;
  inst.graph.stage_spacing_m = 1000;
  inst.graph.level_spacing_m = 10;
  solvers::RoutingTrainOptions o;
  o.groups = 2;
  o.h = 0;
  o.features = "posterior";
  o.ridge = 1e-6;
  const Policy p = solvers::train_policy(sim, cands, inst, o);
  ASSERT_EQ(p.nodes.size(), 1u);
  const auto& n = p.nodes[0];
  EXPECT_EQ(p.space, FeatureSpace::Posterior);
  ASSERT_EQ(n.projected, 2);  // one target per child (N = 2: no later segments)
  EXPECT_EQ(n.space_dims(), 2);
  const auto sel = nlohmann::json::parse(p.meta_json)["selection"][0]["posterior_features"];
  ASSERT_EQ(sel["targets"].size(), 2u);
  for (const auto& tg : sel["targets"]) EXPECT_GT(tg["r2"].get<double>(), 1 - 1e-5) << tg.dump();
  EXPECT_NEAR(sel["targets"][1]["prior_mean_m_s"].get<double>(), 3 * (am - 1500) + 1490, 1e-9);
  // Child 0's target is b: its standardised feature is (b - b̄)/sd(b) (sign +, no a).
  for (int t = 0; t < T; ++t) {
    const double* f = sim.features.data() + static_cast<size_t>(t) * 6;
    const double xb = (f[1] - n.feature_mean[1]) / n.feature_sd[1];
    EXPECT_NEAR(n.train_x[static_cast<size_t>(t) * 2 + 0], xb, 1e-4) << t;
  }
  EXPECT_NEAR(n.projection[0], 0.0, 1e-4);
  EXPECT_NEAR(n.projection[1], 1.0, 1e-4);
  EXPECT_NEAR(n.projection[2], 1.0, 1e-4);
  EXPECT_NEAR(n.projection[3], 0.0, 1e-4);
  (void)bm;
  // Version 2 file; read back, it decides as the trained one (b > 1500: the branch).
  const std::string text = policy_to_json(p);
  EXPECT_NE(text.find("\"version\":2"), std::string::npos);
  const Policy back = parse_policy(text, "(test)");
  EXPECT_EQ(back.space, FeatureSpace::Posterior);
  EXPECT_EQ(back.nodes[0].projected, 2);
  std::vector<double> scratch(back.nodes[0].scratch_size());
  for (double b : {1499.2, 1500.8}) {
    const double raw[2] = {1500.0, b};
    const Choice c1 = decide(p, p.nodes[0], raw, scratch.data()), c2 = decide(back, back.nodes[0], raw, scratch.data());
    EXPECT_EQ(c1.child, c2.child);
    EXPECT_EQ(c1.child, b > 1500 ? 1 : 0) << b;
  }
  // A version 1 file may not name a space, a version 2 file must.
  auto j = nlohmann::json::parse(text);
  j["version"] = 1;
  EXPECT_THROW(parse_policy(j.dump(), "(v1)"), InputError);
  j["version"] = 2;
  j["features"].erase("space");
  EXPECT_THROW(parse_policy(j.dump(), "(v2)"), InputError);
  j = nlohmann::json::parse(text);
  j["nodes"][0].erase("projection");
  EXPECT_THROW(parse_policy(j.dump(), "(noproj)"), InputError);
  // Raw (the default) stays version 1 with no projection.
  o.features = "raw";
  const Policy r = solvers::train_policy(sim, cands, inst, o);
  EXPECT_EQ(r.nodes[0].projected, 0);
  EXPECT_NE(policy_to_json(r).find("\"version\":1"), std::string::npos);
}

namespace {

Instance bundled(const std::string& name) { return load_instance(std::string(AREABENCH_INSTANCES) + "/" + name + ".json"); }

std::vector<std::vector<double>> regime_tree(const Instance& inst) {
  std::vector<std::vector<double>> c{inst.routing->base_path_m};
  for (const auto& b : inst.routing->branches) {
    auto z = c[0];
    for (size_t j = 0; j < b.depths_m.size(); ++j) z[b.stage + 1 + j] = b.depths_m[j];
    c.push_back(z);
  }
  return c;
}

}  // namespace

TEST(RoutingInstance, RoutingBlockParsedAndNullRejected) {
  const Instance inst = bundled("thermocline-regimes");
  ASSERT_TRUE(inst.routing.has_value());
  EXPECT_EQ(inst.routing->base_path_m.size(), 7u);
  EXPECT_EQ(inst.routing->branches.size(), 5u);
  EXPECT_EQ(inst.routing->regime_shift_m, (std::vector<double>{-15, 15}));
  const std::string text = inst.raw_json;
  // raw_json is the canonical dump (keys sorted): replace the routing member in the parsed document.
  auto with_routing = [&](const std::string& r) {
    nlohmann::json j = nlohmann::json::parse(text);
    j["routing"] = nlohmann::json::parse(r);
    return j.dump();
  };
  auto field_of = [&](const std::string& r) {
    try {
      parse_instance(with_routing(r), "x.json");
    } catch (const InputError& e) {
      return e.field();
    }
    return std::string("(none)");
  };
  EXPECT_EQ(field_of("null"), "routing");
  EXPECT_EQ(field_of("{\"length_stages\":null}"), "routing.length_stages");
  EXPECT_EQ(field_of("{\"base_path_m\":[5,25]}"), "routing.base_path_m");
  EXPECT_EQ(field_of("{\"branches\":[{\"stage\":9,\"depths_m\":[5]}]}"), "routing.branches[0].stage");
  EXPECT_EQ(field_of("{\"offset_levels\":[0]}"), "routing.offset_levels[0]");
  EXPECT_EQ(field_of("{\"truth_regimes\":{\"thermocline_shift_m\":[3]}}"), "routing.truth_regimes.thermocline_shift_m");
  EXPECT_EQ(field_of("{\"decision_stages\":[2]}"), "(none)");
}

// Segment sharing is exact: a candidate simulated alone gives the same features and cost as in
// the whole tree (same truth, same noise at the same sample position, same MC stream).
TEST(RoutingSimulation, SharedSegmentsEqualSeparateFlightsAndCrn) {
  const Instance inst = bundled("thermocline-regimes");
  RoutingSimOptions so;
  so.realizations = 4;
  AdaptiveRoutingProblem p(inst, so, 4);
  const auto tree = regime_tree(inst);
  const RoutingSimulation all = p.simulate(tree, 3, 0, 3);
  ASSERT_EQ(all.candidates, 6);
  for (int c : {0, 2, 5}) {
    const RoutingSimulation one = p.simulate({tree[c]}, 3, 0, 3);
    for (int t = 0; t < 3; ++t) {
      EXPECT_EQ(one.c(t, 0), all.c(t, c)) << "candidate " << c << " truth " << t;
      for (int s = 1; s <= 6; ++s) {
        const int a = all.segment_index(s, tree[c][s - 1], tree[c][s]), b = one.segment_index(s, tree[c][s - 1], tree[c][s]);
        ASSERT_GE(a, 0);
        ASSERT_GE(b, 0);
        for (int g = 0; g < 3; ++g) EXPECT_EQ(one.segment_features(t, b)[g], all.segment_features(t, a)[g]);
      }
    }
  }
  // Both regimes occur, and the first segment's last group separates them (cold below a
  // shallow thermocline, warm above a deep one): features carry the regime.
  int seen[2] = {0, 0};
  const RoutingSimulation many = p.simulate({tree[0]}, 2, 0, 12);
  const int s1 = many.segment_index(1, tree[0][0], tree[0][1]);
  double lo[2] = {1e9, 1e9}, hi[2] = {-1e9, -1e9};
  for (int t = 0; t < 12; ++t) {
    const int r = many.regime[t];
    ASSERT_TRUE(r == 0 || r == 1);
    ++seen[r];
    lo[r] = std::min(lo[r], many.segment_features(t, s1)[1]);
    hi[r] = std::max(hi[r], many.segment_features(t, s1)[1]);
  }
  EXPECT_GT(seen[0], 0);
  EXPECT_GT(seen[1], 0);
  EXPECT_LT(hi[0], lo[1]);  // shift -15 m (thermocline at 20 m): colder at 12-25 m
}

// The four rules on the two-regime instance with a small budget: static = base path, the oracle
// is the per-truth minimum, and the kernel policy is between them and leaves the base path.
// Regression guard of the adaptivity (issue 10): at this size (16 test truths, 4 realizations,
// T_train = 24; the legacy single stream, seeding=legacy, on which it was measured) kernel_q beats the base path by 2.6 paired SE; the test
// asserts more than 2 SE (diff + 2 SE < 0), so a change that loses the regime signal (features,
// kernel, training, segment sharing) fails it, while the ordering oracle <= policy < static holds
// per construction and by the SE margin. The full-size figure (160 test truths: 6.8 SE) is in
// problems/routing/README.md.
TEST(RoutingProblem, RulesOrderedOnTheRegimeInstance) {
  const Instance inst = bundled("thermocline-regimes");
  auto prob = make_problem("adaptive_routing:test_truths=16,realizations=4,seeding=legacy", inst);
  auto& rp = dynamic_cast<AdaptiveRoutingProblem&>(*prob);
  std::map<std::string, RoutingEvaluation> ev;
  const std::string kq = "kernel_q:T_train=24", kn = "knn:T_train=24";
  for (const std::string& spec : {std::string("static"), std::string("oracle"), kq, kn}) {
    const SolveSummary s = make_solver(spec)->solve(*prob, SolveOptions{});
    ASSERT_EQ(s.status, SolveStatus::Feasible) << spec << ": " << s.message;
    EXPECT_NO_THROW(prob->check(s.solution));
    const Policy pol = parse_policy(s.solution.policy_json, spec);
    ev[spec] = rp.evaluate_policy(pol);
    const auto rep = prob->report(s.solution);
    EXPECT_EQ(rep.front().name, "routing_mc_tl.policy");
    EXPECT_DOUBLE_EQ(rep.front().value, ev[spec].policy_mean);
  }
  const auto& st = ev["static"];
  EXPECT_DOUBLE_EQ(st.policy_mean, st.base_mean);
  EXPECT_EQ(st.left_base_fraction, 0.0);
  EXPECT_EQ(st.diff_mean, 0.0);
  EXPECT_DOUBLE_EQ(ev["oracle"].policy_mean, st.oracle_mean);
  EXPECT_LT(st.oracle_mean, st.base_mean - 2 * st.base_se);  // adaptivity can pay on this instance
  for (const auto& [spec, e] : ev) {
    EXPECT_DOUBLE_EQ(e.base_mean, st.base_mean) << spec;  // common random numbers
    EXPECT_LE(e.oracle_mean, e.policy_mean + 1e-9) << spec;
    for (size_t t = 0; t < e.chosen.size(); ++t) EXPECT_LE(e.oracle_cost[t], e.policy_cost[t]) << spec;
  }
  const auto& k = ev[kq];
  EXPECT_GT(k.left_base_fraction, 0.25);
  EXPECT_GT(k.diff_se, 0.0);
  EXPECT_LT(k.diff_mean + 2 * k.diff_se, 0.0) << "kernel_q - base = " << k.diff_mean << " +- " << k.diff_se;
  EXPECT_GT(k.oracle_gap_closed, 0.5);
  // knn reads the same features; it must at least not lose to the base path beyond 1 SE.
  EXPECT_LT(ev[kn].diff_mean, ev[kn].diff_se);
}

// base=best (issue 10): the non-adaptive paths (instance base, look-back, predetermined, yoyo) are
// scored on validation truths t = 2000000 + i with the problem's terminal cost; the smallest mean
// becomes candidate 0, its scores are in the policy's meta and reproduce from a separate flight.
TEST(RoutingTree, BaseBestIsTheSmallestValidationMean) {
  const Instance inst = bundled("thermocline-regimes");
  auto prob = make_problem("adaptive_routing:test_truths=2,realizations=4", inst);
  auto& rp = dynamic_cast<AdaptiveRoutingProblem&>(*prob);
  const SolveSummary s = make_solver("static:base=best,validation_truths=6")->solve(*prob, SolveOptions{});
  ASSERT_EQ(s.status, SolveStatus::Feasible) << s.message;
  const Policy pol = parse_policy(s.solution.policy_json, "best");
  const nlohmann::json meta = nlohmann::json::parse(pol.meta_json);
  ASSERT_TRUE(meta.contains("base_selection"));
  const auto& sel = meta["base_selection"];
  EXPECT_EQ(sel["validation_truths"], 6);
  EXPECT_EQ(sel["stream"]["stream"], "validation");
  EXPECT_EQ(sel["stream"]["seeding"], "streams");
  EXPECT_EQ(sel["first_truth"], 0);
  EXPECT_EQ(sel["terminal_cost"], "mc_tl");
  const auto& c = sel["candidates"];
  ASSERT_EQ(c.size(), 4u);
  EXPECT_EQ(c[0]["base"], "instance");
  EXPECT_EQ(c[1]["base"], "lookback:n=2");
  EXPECT_EQ(c[2]["base"], "predetermined");
  EXPECT_EQ(c[3]["base"], "yoyo");
  size_t best = 0;
  for (size_t i = 0; i < c.size(); ++i)
    if (c[i]["mean"].get<double>() < c[best]["mean"].get<double>()) best = i;
  EXPECT_EQ(sel["chosen"], c[best]["base"]);
  EXPECT_EQ(meta["base_path"], c[best]["base"]);
  const auto path = c[best]["path_m"].get<std::vector<double>>();
  EXPECT_EQ(pol.candidates[0], path);
  // The instance's own branches belong to its base path; another base gets generated ones.
  if (c[best]["base"] != "instance") {
    EXPECT_NE(pol.candidates, regime_tree(inst));
  }
  // The recorded means are those of the path flown alone on the validation truths.
  for (size_t i = 0; i < c.size(); ++i) {
    const RoutingSimulation v = rp.simulate({c[i]["path_m"].get<std::vector<double>>()}, 4, TruthStream::Validation, 6);
    double m = 0;
    for (int t = 0; t < 6; ++t) m += v.c(t, 0) / 6;
    EXPECT_NEAR(c[i]["mean"].get<double>(), m, 1e-12 * m) << c[i]["base"];
  }
  // Validation truths are not test truths: the test evaluation is untouched.
  const RoutingEvaluation e = rp.evaluate_policy(pol);
  EXPECT_EQ(rp.test_simulation(pol).truth_ids, (std::vector<int>{0, 1}));
  EXPECT_DOUBLE_EQ(e.policy_mean, e.base_mean);
}

// terminal_cost=relin_tl: one tangent Jacobian per (truth, candidate) at the truth's posterior
// mean, no realizations; the trained policy says which cost it was trained on. (The value at
// c(+) = c̄ is the linear_tl posterior total exactly: tests/tl/test_relin_tl.cpp.)
TEST(RoutingProblem, RelinearisedTerminalCost) {
  const Instance inst = bundled("fig7-10");
  auto prob = make_problem("adaptive_routing:test_truths=3,terminal_cost=relin_tl", inst);
  auto& rp = dynamic_cast<AdaptiveRoutingProblem&>(*prob);
  EXPECT_EQ(rp.terminal_cost_kind(), "relin_tl");
  const SolveSummary s = make_solver("kernel_q:T_train=4,candidates=3")->solve(*prob, SolveOptions{});
  ASSERT_EQ(s.status, SolveStatus::Feasible) << s.message;
  const Policy pol = parse_policy(s.solution.policy_json, "relin");
  ASSERT_EQ(pol.candidates.size(), 3u);
  const nlohmann::json meta = nlohmann::json::parse(pol.meta_json);
  EXPECT_EQ(meta["terminal_cost"]["kind"], "relin_tl");
  EXPECT_FALSE(meta["terminal_cost"].contains("realizations"));
  EXPECT_EQ(meta["training"]["jacobians"], 4 * 3);
  EXPECT_EQ(meta["training"]["pe_runs"], 0);
  const RoutingSimulation& ts = rp.test_simulation(pol);
  EXPECT_EQ(ts.jacobians, 3 * 3);
  EXPECT_EQ(ts.pe_runs, 0);
  std::printf("fig7-10 relin_tl: %.3f s per (truth, candidate) Jacobian\n", ts.jacobian_seconds / ts.jacobians);
  for (int t = 0; t < ts.truths; ++t)
    for (int c = 0; c < ts.candidates; ++c) {
      EXPECT_GT(ts.c(t, c), 0.0);
      EXPECT_EQ(ts.cost_se[static_cast<size_t>(t) * ts.candidates + c], 0.0);
    }
  // The MC cost of the same tree and truths is another number (same unit, same order).
  auto mc = make_problem("adaptive_routing:test_truths=3,realizations=4", inst);
  const RoutingSimulation& ms = dynamic_cast<AdaptiveRoutingProblem&>(*mc).test_simulation(pol);
  EXPECT_EQ(ms.jacobians, 0);
  for (int t = 0; t < ts.truths; ++t) {
    EXPECT_NE(ms.c(t, 0), ts.c(t, 0));
    EXPECT_LT(ts.c(t, 0), 10 * ms.c(t, 0));
    EXPECT_GT(ts.c(t, 0), 0.1 * ms.c(t, 0));
    for (int g = 0; g < ts.groups; ++g) EXPECT_EQ(ms.segment_features(t, 0)[g], ts.segment_features(t, 0)[g]);
  }
}
