#include "areabench/runner/solve_json.hpp"

#include <nlohmann/json.hpp>
#include <algorithm>
#include <cmath>

#include "areabench/problems/adaptive_routing.hpp"
#include "areabench/problems/yoyo_params.hpp"
#include "areabench/routing/policy.hpp"

namespace areabench::runner {

using json = nlohmann::json;

json objectives_json(const std::vector<ObjectiveValue>& v) {
  json j = json::object();
  for (const auto& o : v) j[o.name] = {{"value", o.value}, {"unit", o.unit}};
  return j;
}

json summary_json(const SolveSummary& s) {
  json j;
  j["status"] = to_string(s.status);
  j["message"] = s.message;
  j["path_m"] = s.solution.depths_m;
  if (!s.solution.return_depths_m.empty()) j["return_path_m"] = s.solution.return_depths_m;
  if (!s.solution.vehicle_depths_m.empty()) j["paths_m"] = s.solution.vehicle_depths_m;  // fleet: one path per vehicle
  if (!s.solution.params.empty()) j["params"] = s.solution.params;
  j["wall_s"] = s.wall_s;
  j["evaluations"] = s.evaluations;
  j["segment_evaluations"] = s.segment_evaluations;
  j["stats"] = s.stats;
  return j;
}

json params_object(const ParamProblem& p, const std::vector<double>& x) {
  json j = json::object();
  const auto& vars = p.variables();
  for (size_t i = 0; i < vars.size() && i < x.size(); ++i) {
    if (vars[i].integer && std::isfinite(x[i])) j[vars[i].name] = static_cast<long long>(std::llround(x[i]));
    else if (std::isfinite(x[i])) j[vars[i].name] = x[i];
    else j[vars[i].name] = x[i] > 0 ? "inf" : "-inf";  // JSON has no infinity
  }
  return j;
}

namespace {
// routing.power (issue 26): the power calculation on the validation stream, null with power_truths = 0.
json routing_power_json(AdaptiveRoutingProblem& rp, const routing::Policy& pol, const RoutingEvaluation& test) {
  if (rp.sim_options().power_truths < 2) return nullptr;
  const RoutingPower w = rp.validation_power(pol);
  const int n = static_cast<int>(test.policy_cost.size());
  auto side = [&](double m, double sd, double test_diff, double test_se) {
    const long long need = test_truths_needed(sd, m);
    return json{{"validation_mean", m},
                {"validation_sd", sd},
                {"test_truths_needed", need < 0 ? json(nullptr) : json(need)},
                {"min_detectable_effect", min_detectable_effect(sd, n)},
                {"test_diff", test_diff},
                {"test_se", test_se},
                {"significant", test_se > 0 && std::abs(test_diff) > kPowerZ * test_se}};
  };
  json j = {{"stream", "validation"},
            {"key", w.stream.key},
            {"seed", w.stream.seed},
            {"truths", w.truths},
            {"z", kPowerZ},
            {"power", kPower},
            {"test_truths", n},
            {"vs_base", side(w.minus_base_mean, w.minus_base_sd, test.diff_mean, test.diff_se)},
            {"vs_best_static", side(w.minus_best_static_mean, w.minus_best_static_sd, test.diff_vs_best_static,
                                    test.diff_vs_best_static_se)}};
  j["vs_best_static"]["validation_candidate"] = w.best_static;
  j["note"] = "test_truths_needed: test truths for which the validation mean difference is detected at 3 SE with 95 % "
              "power, ((3 + 1.645) sd / |mean|)^2; min_detectable_effect: the smallest difference the " +
              std::to_string(n) + " test truths detect so, (3 + 1.645) sd / sqrt(" + std::to_string(n) + ")";
  return j;
}
}  // namespace

json routing_json(Problem& problem, const SolveSummary& s, const std::string& policy_file) {
  auto* rp = dynamic_cast<AdaptiveRoutingProblem*>(&problem);
  if (!rp || s.solution.policy_json.empty() || s.status == SolveStatus::Invalid) return nullptr;
  const routing::Policy pol = routing::parse_policy(s.solution.policy_json, "(policy)");
  const RoutingEvaluation e = rp->evaluate_policy(pol);
  const RoutingSimulation& sim = rp->test_simulation(pol);
  json r = {{"rule", routing::to_string(pol.rule)},
            {"policy_file", policy_file.empty() ? json(nullptr) : json(policy_file)},
            {"terminal_cost", rp->terminal_cost_kind()},
            {"unit", rp->unit()},
            {"candidates_m", pol.candidates},
            {"test_truths", sim.truth_ids},
            {"regime", sim.regime},
            {"chosen", e.chosen},
            {"policy_cost", e.policy_cost},
            {"base_cost", e.base_cost},
            {"oracle_cost", e.oracle_cost},
            {"candidate_mean_cost", e.candidate_mean},
            {"left_base_fraction", e.left_base_fraction}};
  // Provenance of the base path (candidate 0) from the policy's meta: its source and, for
  // base=best, the validation scores of every non-adaptive path.
  const json meta = json::parse(pol.meta_json.empty() ? "{}" : pol.meta_json, nullptr, false);
  if (meta.is_object() && meta.contains("base_path")) r["base_path"] = meta["base_path"];
  if (meta.is_object() && meta.contains("base_selection")) r["base_selection"] = meta["base_selection"];
  // Which seed stream produced each number (issue 26): the test figures come from `streams.test`,
  // training and every choice from `streams.train` / `streams.validation`.
  if (meta.is_object() && meta.contains("streams")) r["streams"] = meta["streams"];
  if (meta.is_object() && meta.contains("training") && meta["training"].contains("adaptivity"))
    r["adaptivity"] = meta["training"]["adaptivity"];
  if (meta.is_object() && meta.contains("training") && meta["training"].contains("selection"))
    r["nodes"] = meta["training"]["selection"];
  if (meta.is_object() && meta.contains("planning")) r["planning"] = meta["planning"];
  r["figures_stream"] = "test";
  r["best_static"] = {{"candidate", e.best_static},
                      {"mean", e.best_static_mean},
                      {"se", e.best_static_se},
                      {"policy_minus_best_static", e.diff_vs_best_static},
                      {"policy_minus_best_static_se", e.diff_vs_best_static_se},
                      {"significant", e.diff_vs_best_static_se > 0 && std::abs(e.diff_vs_best_static) > kPowerZ * e.diff_vs_best_static_se},
                      {"note", "the best single candidate in hindsight on the test truths: a bound, not a rule"}};
  r["power"] = routing_power_json(*rp, pol, e);
  // The thesis's quantity (Fig. 9-15 / 9-17 compare reductions, dB²): prior − posterior, and the
  // relative gain in it. mc_tl only (the prior is the MC a-priori TLr variance); null otherwise.
  r["reduction"] = nullptr;
  if (rp->sim_options().terminal_cost == TerminalCost::McTl) {
    const double prior = rp->prior_variance();
    auto rel = [&](double ref_mean) { return prior > ref_mean ? (ref_mean - e.policy_mean) / (prior - ref_mean) : 0.0; };
    r["reduction"] = {{"prior", prior},
                      {"prior_realizations", std::max(200, rp->sim_options().realizations)},
                      {"policy", prior - e.policy_mean},
                      {"base", prior - e.base_mean},
                      {"best_static", prior - e.best_static_mean},
                      {"gain_vs_base", rel(e.base_mean)},
                      {"gain_vs_best_static", rel(e.best_static_mean)},
                      {"note", "reduction = prior - posterior mean TLr variance (the thesis's bars); gain_vs_X = (reduction of the "
                               "policy - reduction of X) / reduction of X, the thesis's relative gain"}};
  }
  return r;
}

json yoyo_streams_json(const Problem& problem) {
  const auto* y = dynamic_cast<const YoyoParamsProblem*>(&problem);
  if (!y) return nullptr;
  const YoyoParamsProblem& yp = *y;
  const YoyoStreams& st = yp.streams();
  const auto& v = yp.yoyo_objective().options();
  const auto& t = yp.report_objective().options();
  json j = {{"seeding", to_string(st.seeding)}};
  if (st.seeding == Seeding::Legacy) {
    j["legacy"] = {{"key", st.key}, {"seed", v.seed}, {"truths", v.truths}, {"used_by", "choices and figures"}};
    return j;
  }
  j["validation"] = {{"key", st.key}, {"seed", v.seed}, {"truths", v.truths}, {"used_by", "every choice (solver evaluations)"}};
  j["test"] = {{"key", st.test_key}, {"seed", t.seed}, {"truths", t.truths}, {"used_by", "the reported figures only"}};
  return j;
}

json solve_json(Problem& problem, const std::string& solver_spec, std::uint64_t seed, const RunOutcome& run,
                const json& routing) {
  const SolveSummary& s = run.summary;
  json j = summary_json(s);
  j["solver"] = solver_spec;
  j["problem"] = problem.name();
  j["instance"] = problem.instance().name;
  j["seed"] = seed;
  j["objectives"] = objectives_json(run.objectives);
  if (auto* pp = dynamic_cast<ParamProblem*>(&problem)) j["params"] = params_object(*pp, s.solution.params);
  if (!routing.is_null()) j["routing"] = routing;
  const json ys = yoyo_streams_json(problem);
  if (!ys.is_null()) j["streams"] = ys;
  return j;
}

}  // namespace areabench::runner
