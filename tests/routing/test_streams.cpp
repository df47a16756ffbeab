// Issue 26: disjoint seed streams (no choice reads the test stream) and the receding-horizon rules
// (replan, rollout) on the two-regime instance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <string>

#include "areabench/instance.hpp"
#include "areabench/problems/adaptive_routing.hpp"
#include "areabench/registry.hpp"
#include "areabench/routing/policy.hpp"
#include "areabench/runner/solve_json.hpp"
#include "areabench/oa/oa.hpp"
#include "areabench/sim/truth.hpp"
#include "areabench/version.hpp"

using namespace areabench;
using namespace areabench::routing;

namespace {

Instance regimes() { return load_instance(std::string(AREABENCH_INSTANCES) + "/thermocline-regimes.json"); }

struct Solved {
  Policy policy;
  RoutingEvaluation eval;
  nlohmann::json meta;
};

Solved solve(Problem& prob, const std::string& spec) {
  const SolveSummary s = make_solver(spec)->solve(prob, SolveOptions{});
  EXPECT_EQ(s.status, SolveStatus::Feasible) << spec << ": " << s.message;
  Solved out;
  out.policy = parse_policy(s.solution.policy_json, spec);
  out.eval = dynamic_cast<AdaptiveRoutingProblem&>(prob).evaluate_policy(out.policy);
  out.meta = nlohmann::json::parse(out.policy.meta_json);
  return out;
}

// The policy file without its provenance: every trained number (tree, widths, k, training rows).
std::string trained_part(Policy p) {
  p.meta_json = "{}";
  return policy_to_json(p);
}

}  // namespace

// Change the test key, retrain: every choice (base path on validation truths, the tree, kernel
// widths, training rows) is byte for byte the same; the reported test figures change.
TEST(RoutingStreams, ChoicesDoNotReadTheTestKey) {
  const Instance inst = regimes();
  const std::string spec = "kernel_q:T_train=12,base=best,validation_truths=4";
  auto a = make_problem("adaptive_routing:test_truths=6,realizations=3,test_key=1", inst);
  auto b = make_problem("adaptive_routing:test_truths=6,realizations=3,test_key=2", inst);
  const Solved sa = solve(*a, spec), sb = solve(*b, spec);
  EXPECT_EQ(trained_part(sa.policy), trained_part(sb.policy));
  nlohmann::json va = sa.meta["base_selection"], vb = sb.meta["base_selection"];
  va.erase("seconds");
  vb.erase("seconds");
  EXPECT_EQ(va, vb);
  EXPECT_EQ(sa.meta["training"]["selection"], sb.meta["training"]["selection"]);
  EXPECT_EQ(sa.meta["streams"]["train"], sb.meta["streams"]["train"]);
  EXPECT_EQ(sa.meta["streams"]["test"]["key"], 1);
  EXPECT_EQ(sb.meta["streams"]["test"]["key"], 2);
  EXPECT_NE(sa.meta["streams"]["test"]["seed"], sb.meta["streams"]["test"]["seed"]);
  EXPECT_NE(sa.eval.base_cost, sb.eval.base_cost);
  EXPECT_NE(sa.eval.policy_mean, sb.eval.policy_mean);
  // The three streams are different truths: truth 0 of each on the base path.
  auto& rp = dynamic_cast<AdaptiveRoutingProblem&>(*a);
  const std::vector<std::vector<double>> base{sa.policy.candidates[0]};
  const double test0 = rp.simulate(base, 4, TruthStream::Test, 1).c(0, 0);
  EXPECT_EQ(test0, sa.eval.base_cost[0]);
  EXPECT_NE(rp.simulate(base, 4, TruthStream::Train, 1).c(0, 0), test0);
  EXPECT_NE(rp.simulate(base, 4, TruthStream::Validation, 1).c(0, 0), test0);
  // The policy file records the version, the commit and the streams.
  EXPECT_EQ(sa.meta["areabench"]["version"], std::string(kVersion));
  EXPECT_TRUE(sa.meta["areabench"]["commit"].is_string());
  EXPECT_EQ(sa.meta["streams"]["seeding"], "streams");
  // Every node says whether it is adaptive and how many neighbours it averages.
  for (const auto& n : sa.meta["training"]["selection"]) {
    EXPECT_TRUE(n.contains("adaptive"));
    EXPECT_GT(n["effective_neighbours"].get<double>(), 0.99);
    EXPECT_LE(n["effective_neighbours"].get<double>(), 11.0 + 1e-9);
  }
  EXPECT_TRUE(sa.meta["training"]["adaptivity"]["note"].is_string());
  // The posterior-feature projection is a choice too (fitted on training truths): the same for
  // both keys, and it is used (version 2, a projection per node).
  const std::string both = "kernel_q:T_train=12,features=both";
  const Solved pa = solve(*a, both), pb = solve(*b, both);
  EXPECT_EQ(trained_part(pa.policy), trained_part(pb.policy));
  EXPECT_EQ(pa.meta["training"]["selection"], pb.meta["training"]["selection"]);
  EXPECT_EQ(pa.policy.space, FeatureSpace::Both);
  for (const auto& n : pa.policy.nodes) EXPECT_GT(n.projected, 0);
  EXPECT_NE(pa.eval.policy_mean, pb.eval.policy_mean);
}

// seeding=legacy is the single stream of before: test truths 0.., training 1000000.. of `seed`.
TEST(RoutingStreams, LegacySeedingIsTheOldSingleStream) {
  const Instance inst = regimes();
  auto p = make_problem("adaptive_routing:test_truths=2,realizations=3,seeding=legacy", inst);
  auto& rp = dynamic_cast<AdaptiveRoutingProblem&>(*p);
  const std::vector<std::vector<double>> base{inst.routing->base_path_m};
  const RoutingSimulation a = rp.simulate(base, 4, TruthStream::Train, 2), b = rp.simulate(base, 4, kTrainTruthBase, 2);
  EXPECT_EQ(a.cost, b.cost);
  EXPECT_EQ(a.features, b.features);
  EXPECT_EQ(rp.stream_info(TruthStream::Test).first, 0);
  EXPECT_EQ(rp.stream_info(TruthStream::Validation).first, kValidationTruthBase);
  const RoutingSimulation t = rp.simulate(base, 4, TruthStream::Test, 2), u = rp.simulate(base, 4, 0, 2);
  EXPECT_EQ(t.cost, u.cost);
  // The streams seeding draws other truths.
  auto q = make_problem("adaptive_routing:test_truths=2,realizations=3", inst);
  EXPECT_NE(dynamic_cast<AdaptiveRoutingProblem&>(*q).simulate(base, 4, TruthStream::Test, 2).cost, t.cost);
}

// replan / rollout (no training): they re-plan at every decision node on their path. The planning
// PE runs are exactly Σ over the nodes the vehicle reaches of (candidates through the node) x R
// (replan) or (children) x M x R (rollout); they are not flyable on board; the oracle bounds
// them per truth; and they read the data (not the same candidate for every truth).
TEST(RoutingPlanning, ReplanAndRolloutDecideAtEveryNodeOnThePosterior) {
  const Instance inst = regimes();
  for (const std::string spec : {"replan:R=3", "rollout:R=2,M=2"}) {
    auto prob = make_problem("adaptive_routing:test_truths=6,realizations=3,threads=1", inst);
    const SolveSummary s = make_solver(spec)->solve(*prob, SolveOptions{});
    ASSERT_EQ(s.status, SolveStatus::Feasible) << spec << ": " << s.message;
    const Policy pol = parse_policy(s.solution.policy_json, spec);
    const bool rollout = pol.rule == Rule::Rollout;
    EXPECT_EQ(pol.rule, rollout ? Rule::Rollout : Rule::Replan);
    EXPECT_THROW(route(pol, {}), std::invalid_argument);
    const nlohmann::json meta = nlohmann::json::parse(pol.meta_json);
    EXPECT_EQ(meta["planning"]["realizations"], rollout ? 2 : 3);
    const RoutingEvaluation e = dynamic_cast<AdaptiveRoutingProblem&>(*prob).evaluate_policy(pol);
    long long expected = 0;
    for (size_t t = 0; t < e.chosen.size(); ++t) {
      EXPECT_LE(e.oracle_cost[t], e.policy_cost[t]);
      for (const auto& n : pol.nodes) {
        bool on_path = false;
        size_t through = 0;
        for (const auto& cc : n.child_candidates) {
          through += cc.size();
          on_path = on_path || std::find(cc.begin(), cc.end(), e.chosen[t]) != cc.end();
        }
        if (on_path) expected += rollout ? static_cast<long long>(n.child_count()) * 2 * 2 : static_cast<long long>(through) * 3;
      }
    }
    EXPECT_EQ(s.stats.at("plan_pe_runs"), static_cast<double>(expected)) << spec;
    // Replan reads the data on this instance (the regime); rollout at this tiny size (M = 2
    // completions of 2 realizations) stays on one candidate, so only its structure is checked.
    std::set<int> distinct(e.chosen.begin(), e.chosen.end());
    if (!rollout) {
      EXPECT_GE(distinct.size(), 2u) << spec << ": the same candidate for every truth";
    }
  }
}

// The power calculation (solve --json routing.power) reads the validation stream only: the same
// whatever test_key, and its figures follow from the validation paired differences:
// min_detectable_effect = (3 + 1.645) sd / sqrt(test truths), test_truths_needed =
// ceil(((3 + 1.645) sd / |mean|)^2). routing.best_static.significant says whether |diff| > 3 SE.
TEST(RoutingStreams, PowerCalculationReadsTheValidationStreamOnly) {
  const Instance inst = regimes();
  const std::string spec = "kernel_q:T_train=12";
  auto a = make_problem("adaptive_routing:test_truths=6,realizations=3,test_key=1,power_truths=8", inst);
  auto b = make_problem("adaptive_routing:test_truths=6,realizations=3,test_key=2,power_truths=8", inst);
  const SolveSummary sa = make_solver(spec)->solve(*a, SolveOptions{});
  const SolveSummary sb = make_solver(spec)->solve(*b, SolveOptions{});
  ASSERT_EQ(sa.status, SolveStatus::Feasible) << sa.message;
  const nlohmann::json ja = runner::routing_json(*a, sa, ""), jb = runner::routing_json(*b, sb, "");
  const nlohmann::json pa = ja.at("power"), pb = jb.at("power");
  EXPECT_EQ(pa.at("stream"), "validation");
  EXPECT_EQ(pa.at("truths"), 8);
  EXPECT_EQ(pa.at("test_truths"), 6);
  for (const char* side : {"vs_base", "vs_best_static"}) {
    SCOPED_TRACE(side);
    for (const char* k : {"validation_mean", "validation_sd", "test_truths_needed", "min_detectable_effect"})
      EXPECT_EQ(pa.at(side).at(k), pb.at(side).at(k)) << k;
    EXPECT_NE(pa.at(side).at("test_diff"), pb.at(side).at("test_diff"));  // the test figures do move
    const double sd = pa.at(side).at("validation_sd").get<double>(), m = pa.at(side).at("validation_mean").get<double>();
    EXPECT_GT(sd, 0.0);
    EXPECT_NEAR(pa.at(side).at("min_detectable_effect").get<double>(), (3 + 1.6448536269514722) * sd / std::sqrt(6.0),
                1e-12 * sd);
    ASSERT_TRUE(pa.at(side).at("test_truths_needed").is_number_integer());
    EXPECT_EQ(pa.at(side).at("test_truths_needed").get<long long>(),
              static_cast<long long>(std::ceil(std::pow((3 + 1.6448536269514722) * sd / std::abs(m), 2))));
    const double d = pa.at(side).at("test_diff").get<double>(), se = pa.at(side).at("test_se").get<double>();
    EXPECT_EQ(pa.at(side).at("significant").get<bool>(), se > 0 && std::abs(d) > 3 * se);
  }
  EXPECT_EQ(ja.at("best_static").at("significant"), pa.at("vs_best_static").at("significant"));
  // The thesis's quantity: reduction = prior - posterior, from the problem's MC prior and the test means.
  {
    auto& ra = dynamic_cast<AdaptiveRoutingProblem&>(*a);
    const RoutingEvaluation ea = ra.evaluate_policy(parse_policy(sa.solution.policy_json, spec));
    const nlohmann::json red = ja.at("reduction");
    const double prior = ra.prior_variance();
    EXPECT_GT(prior, ea.base_mean);
    EXPECT_EQ(red.at("prior").get<double>(), prior);
    EXPECT_EQ(red.at("prior_realizations"), 200);
    EXPECT_DOUBLE_EQ(red.at("policy").get<double>(), prior - ea.policy_mean);
    EXPECT_DOUBLE_EQ(red.at("best_static").get<double>(), prior - ea.best_static_mean);
    EXPECT_DOUBLE_EQ(red.at("gain_vs_base").get<double>(), (ea.base_mean - ea.policy_mean) / (prior - ea.base_mean));
    EXPECT_DOUBLE_EQ(red.at("gain_vs_best_static").get<double>(),
                     (ea.best_static_mean - ea.policy_mean) / (prior - ea.best_static_mean));
  }
  // The oracle's validation differences, recomputed from the validation simulation itself:
  // min over candidates minus the base, per truth; sd of those over the 8 truths.
  auto& rp = dynamic_cast<AdaptiveRoutingProblem&>(*a);
  const Policy pol = parse_policy(sa.solution.policy_json, spec);
  Policy oracle = pol;
  oracle.rule = Rule::Oracle;
  const RoutingPower w = rp.validation_power(oracle);
  EXPECT_EQ(w.stream.stream, TruthStream::Validation);
  EXPECT_EQ(w.truths, 8);
  const RoutingSimulation vs = rp.simulate(pol.candidates, pol.groups, TruthStream::Validation, 8);
  std::vector<double> d(8);
  double m = 0;
  for (int t = 0; t < 8; ++t) {
    double best = vs.c(t, 0);
    for (int c = 1; c < vs.candidates; ++c) best = std::min(best, vs.c(t, c));
    d[t] = best - vs.c(t, 0);
    m += d[t] / 8;
  }
  double ss = 0;
  for (double v : d) ss += (v - m) * (v - m);
  EXPECT_LT(m, 0.0);
  EXPECT_NEAR(w.minus_base_mean, m, 1e-9 * std::abs(m));
  EXPECT_NEAR(w.minus_base_sd, std::sqrt(ss / 7), 1e-9 * std::abs(m));
  // The static rule equals its base on every truth: zero effect, no count resolves it.
  Policy stat = pol;
  stat.rule = Rule::Static;
  const RoutingPower z = rp.validation_power(stat);
  EXPECT_EQ(z.minus_base_mean, 0.0);
  EXPECT_EQ(z.minus_base_sd, 0.0);
  EXPECT_EQ(test_truths_needed(z.minus_base_sd, z.minus_base_mean), -1);
  // power_truths = 0: no power block.
  auto c = make_problem("adaptive_routing:test_truths=6,realizations=3,power_truths=0", inst);
  const SolveSummary sc = make_solver(spec)->solve(*c, SolveOptions{});
  EXPECT_TRUE(runner::routing_json(*c, sc, "").at("power").is_null());
  EXPECT_THROW(dynamic_cast<AdaptiveRoutingProblem&>(*c).validation_power(pol), std::invalid_argument);
}

// regime_scale scales the truth regimes' thermocline shifts: at 0 every truth of the test stream
// measures its own field plus the CTD noise (no shift), at 1 the shifted regimes differ from it.
TEST(RoutingStreams, RegimeScaleZeroIsTheUnshiftedTruth) {
  const Instance inst = regimes();
  auto p0 = make_problem("adaptive_routing:test_truths=2,realizations=3,regime_scale=0", inst);
  auto p1 = make_problem("adaptive_routing:test_truths=2,realizations=3", inst);
  auto& r0 = dynamic_cast<AdaptiveRoutingProblem&>(*p0);
  auto& r1 = dynamic_cast<AdaptiveRoutingProblem&>(*p1);
  const oa::OaModel model(inst);
  sim::TruthOptions to;
  to.seed = r0.stream_info(TruthStream::Test).seed;
  const sim::TruthSet truths(model, to);
  const std::vector<double>& path = inst.routing->base_path_m;
  int shifted = 0;
  for (int t = 0; t < 4; ++t) {
    const auto a = r0.measure_path(path, t), b = r1.measure_path(path, t);
    ASSERT_EQ(a.size(), b.size());
    const sim::TruthField f = truths.truth(t);
    double maxdiff = 0;
    for (size_t i = 0; i < a.size(); ++i) {
      EXPECT_NEAR(a[i].c_m_s, f.c(a[i].r_m, a[i].z_m) + truths.noise_at(t, a[i].r_m, a[i].z_m), 1e-9);
      maxdiff = std::max(maxdiff, std::abs(a[i].c_m_s - b[i].c_m_s));
    }
    shifted += maxdiff > 0.5;  // a 15 m shift of a 25 m/s thermocline drop moves some samples by metres per second
  }
  EXPECT_EQ(shifted, 4);
}

// The mixture planner's regime weights (replan / rollout prior=mixture) are the Gaussian
// posterior over regimes: w_j ∝ prior_j exp(−e_jᵀ C⁻¹ e_j / 2), computed without underflow.
TEST(RoutingPlanning, MixtureRegimeWeightsAreTheGaussianPosterior) {
  // One datum, variance 2: q = 1/2 and 9/2, w_1 = 1 / (1 + e^-2).
  auto w = regime_weights(std::vector<double>{2.0}, {{1.0}, {3.0}}, {0.5, 0.5});
  ASSERT_EQ(w.size(), 2u);
  EXPECT_NEAR(w[0], 1.0 / (1.0 + std::exp(-2.0)), 1e-15);
  EXPECT_NEAR(w[0] + w[1], 1.0, 1e-15);
  // Unequal prior: w_1 = 0.25 e^-1/4 / (0.25 e^-1/4 + 0.75 e^-9/4).
  w = regime_weights(std::vector<double>{2.0}, {{1.0}, {3.0}}, {0.25, 0.75});
  EXPECT_NEAR(w[0], 0.25 * std::exp(-0.25) / (0.25 * std::exp(-0.25) + 0.75 * std::exp(-2.25)), 1e-15);
  // Correlated pair C = [[2, 1], [1, 2]]: C⁻¹ = [[2, −1], [−1, 2]] / 3, q = 2/3 and 8/3, w_1 = 1 / (1 + e^-1).
  w = regime_weights(std::vector<double>{2, 1, 1, 2}, {{1.0, 0.0}, {0.0, 2.0}}, {0.5, 0.5});
  EXPECT_NEAR(w[0], 1.0 / (1.0 + std::exp(-1.0)), 1e-14);
  // Thousands of data: quadratic forms far past exp's range still give the ratio e^-1.
  w = regime_weights(std::vector<double>{1e4, 1e4 + 2}, {0.5, 0.5});
  EXPECT_NEAR(w[0], 1.0 / (1.0 + std::exp(-1.0)), 1e-12);
  EXPECT_THROW(regime_weights(std::vector<double>{1.0}, {0.5, 0.5}), std::invalid_argument);
  EXPECT_THROW(regime_weights(std::vector<double>{1.0, 2.0}, {0.5, 0.0}), std::invalid_argument);
  EXPECT_THROW(regime_weights(std::vector<double>{2.0, 0.0}, {{1.0}}, {1.0}), std::invalid_argument);
}

// On the two-regime instance the mixture planner identifies each test truth's regime from the
// flown data (its last decision puts > 99 % on the truth's regime), and the planning choices do
// not read the test key (the policy is the same file for two keys). With regime_scale = 0 both
// regimes are the OA prior: the weights are 1/2 each and the choices are those of prior=oa.
TEST(RoutingPlanning, MixturePriorIdentifiesTheRegimeAndReducesToOaWithoutShift) {
  const Instance inst = regimes();
  auto a = make_problem("adaptive_routing:test_truths=6,realizations=3,threads=1,test_key=1", inst);
  auto b = make_problem("adaptive_routing:test_truths=6,realizations=3,threads=1,test_key=2", inst);
  const Solved sa = solve(*a, "replan:R=2,prior=mixture"), sb = solve(*b, "replan:R=2,prior=mixture");
  EXPECT_EQ(sa.meta["planning"]["prior"], "mixture");
  EXPECT_EQ(trained_part(sa.policy), trained_part(sb.policy));
  EXPECT_EQ(sa.meta["planning"], sb.meta["planning"]);
  auto& ra = dynamic_cast<AdaptiveRoutingProblem&>(*a);
  const auto wts = ra.plan_regime_weights(sa.policy);
  ASSERT_EQ(wts.size(), 6u);
  const RoutingSimulation& ts = ra.test_simulation(sa.policy);
  std::set<int> seen;
  for (int t = 0; t < 6; ++t) {
    ASSERT_EQ(wts[t].size(), 2u);
    ASSERT_GE(ts.regime[t], 0);
    seen.insert(ts.regime[t]);
    EXPECT_GT(wts[t][ts.regime[t]], 0.99) << "truth " << t;
    EXPECT_NEAR(wts[t][0] + wts[t][1], 1.0, 1e-12);
  }
  EXPECT_EQ(sa.meta["evaluation"]["regime_weights"].size(), 6u);
  EXPECT_EQ(seen.size(), 2u);  // both regimes among the test truths, so the check is not one-sided
  // prior=oa (the default) carries no regime weights.
  const Solved so = solve(*a, "replan:R=2");
  EXPECT_EQ(so.meta["planning"]["prior"], "oa");
  EXPECT_TRUE(ra.plan_regime_weights(so.policy).empty());
  // No shift: the mixture is the OA prior.
  auto z = make_problem("adaptive_routing:test_truths=6,realizations=3,threads=1,regime_scale=0", inst);
  const Solved zm = solve(*z, "replan:R=2,prior=mixture"), zo = solve(*z, "replan:R=2");
  EXPECT_EQ(zm.eval.chosen, zo.eval.chosen);
  EXPECT_EQ(zm.eval.policy_cost, zo.eval.policy_cost);
  for (const auto& wt : dynamic_cast<AdaptiveRoutingProblem&>(*z).plan_regime_weights(zm.policy)) {
    ASSERT_EQ(wt.size(), 2u);
    EXPECT_DOUBLE_EQ(wt[0], 0.5);
    EXPECT_DOUBLE_EQ(wt[1], 0.5);
  }
}
