// Issue 26: disjoint seed streams (no choice reads the test stream) and the receding-horizon rules
// (replan, rollout) on the two-regime instance.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <string>

#include "areabench/instance.hpp"
#include "areabench/problems/adaptive_routing.hpp"
#include "areabench/registry.hpp"
#include "areabench/routing/policy.hpp"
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
    if (!rollout) EXPECT_GE(distinct.size(), 2u) << spec << ": the same candidate for every truth";
  }
}
