// routing_compare (issue 26): every routing rule on ONE adaptive_routing problem object, so the
// rules share the test simulation (and kernel_q / knn their training simulation), scored on the
// same test truths. Prints, per rule, the test mean ± SE, the paired difference to the base path
// and to the best static candidate in hindsight (a bound: picked on the test truths), with z, and
// the oracle; JSON with --json. Which stream produced which number is printed with them. With
// power_truths >= 2 in the problem spec (default 20) each rule is also flown on that many
// validation truths: the power calculation (test truths needed at 3 SE, 95 % power, and the
// smallest effect the test count resolves), and a plain "NOT significant" line when |z| < 3.
//   routing_compare INSTANCE PROBLEM_SPEC SOLVER_SPEC... [--json] [--policy-dir DIR]
// e.g. routing_compare instances/mb06-b5.json adaptive_routing:test_truths=200,realizations=10
//        static oracle kernel_q:T_train=60 knn:T_train=60 replan:R=6 rollout:R=4,M=2 (one line)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "areabench/errors.hpp"
#include "areabench/instance.hpp"
#include "areabench/problems/adaptive_routing.hpp"
#include "areabench/registry.hpp"
#include "areabench/routing/policy.hpp"

using namespace areabench;
using json = nlohmann::json;

namespace {

void paired(const std::vector<double>& a, const std::vector<double>& b, double& mean, double& se) {
  const size_t n = a.size();
  mean = 0;
  for (size_t i = 0; i < n; ++i) mean += (a[i] - b[i]) / static_cast<double>(n);
  double ss = 0;
  for (size_t i = 0; i < n; ++i) ss += std::pow(a[i] - b[i] - mean, 2);
  se = n >= 2 ? std::sqrt(ss / static_cast<double>(n - 1) / static_cast<double>(n)) : 0.0;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  bool as_json = false;
  std::string policy_dir;  // --policy-dir DIR: each rule's policy file as DIR/<index>-<rule>.json
  for (auto it = args.begin(); it != args.end();)
    if (*it == "--json") {
      as_json = true;
      it = args.erase(it);
    } else if (*it == "--policy-dir" && it + 1 != args.end()) {
      policy_dir = *(it + 1);
      it = args.erase(it, it + 2);
    } else {
      ++it;
    }
  if (args.size() < 3) {
    std::cerr << "usage: routing_compare INSTANCE PROBLEM_SPEC SOLVER_SPEC... [--json]\n";
    return 2;
  }
  try {
    const Instance inst = load_instance(args[0]);
    auto prob = make_problem(args[1], inst);
    auto& rp = dynamic_cast<AdaptiveRoutingProblem&>(*prob);
    json out = {{"instance", inst.name}, {"problem", args[1]}, {"unit", rp.unit()}, {"rules", json::array()}};
    const StreamInfo ts = rp.stream_info(TruthStream::Test);
    out["test_stream"] = {{"seeding", to_string(ts.seeding)}, {"key", ts.key}, {"seed", ts.seed}, {"first_truth", ts.first}};
    std::vector<double> best_static;
    routing::Policy first_policy;  // the first rule's (its test simulation: the per-regime table below)
    bool have_first = false;
    for (size_t i = 2; i < args.size(); ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      const SolveSummary s = make_solver(args[i])->solve(*prob, SolveOptions{});
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (s.status != SolveStatus::Feasible) {
        std::cerr << args[i] << ": " << to_string(s.status) << " " << s.message << "\n";
        return 1;
      }
      const routing::Policy pol = routing::parse_policy(s.solution.policy_json, args[i]);
      if (!policy_dir.empty()) {
        std::ofstream f(policy_dir + "/" + std::to_string(i - 1) + "-" + routing::to_string(pol.rule) + ".json");
        f << s.solution.policy_json;
      }
      const RoutingEvaluation e = rp.evaluate_policy(pol);
      const json meta = json::parse(pol.meta_json);
      if (best_static.empty()) {
        first_policy = pol;
        have_first = true;
        best_static.resize(e.base_cost.size());
        const RoutingSimulation& sim = rp.test_simulation(pol);
        for (int t = 0; t < sim.truths; ++t) best_static[t] = sim.c(t, e.best_static);
      }
      double dm, dse, bm, bse;
      paired(e.policy_cost, e.base_cost, bm, bse);
      paired(e.policy_cost, best_static, dm, dse);
      json r = {{"solver", args[i]},
                {"mean", e.policy_mean},
                {"se", e.policy_se},
                {"minus_base", bm},
                {"minus_base_se", bse},
                {"minus_best_static", dm},
                {"minus_best_static_se", dse},
                {"z_best_static", dse > 0 ? dm / dse : 0.0},
                {"left_base", e.left_base_fraction},
                {"base", e.base_mean},
                {"oracle", e.oracle_mean},
                {"oracle_se", e.oracle_se},
                {"best_static_candidate", e.best_static},
                {"best_static", e.best_static_mean},
                {"wall_s", wall},
                {"chosen", e.chosen}};
      if (rp.sim_options().terminal_cost == TerminalCost::McTl) {
        const double prior = rp.prior_variance();
        r["prior"] = prior;
        r["reduction"] = prior - e.policy_mean;
        r["base_reduction"] = prior - e.base_mean;
      }
      if (meta.contains("training") && meta["training"].contains("adaptivity")) r["adaptivity"] = meta["training"]["adaptivity"];
      for (const auto& [k, v] : s.stats) r["stats"][k] = v;
      const int n = static_cast<int>(e.policy_cost.size());
      const bool sig_static = dse > 0 && std::abs(dm) > kPowerZ * dse, sig_base = bse > 0 && std::abs(bm) > kPowerZ * bse;
      r["significant_vs_best_static"] = sig_static;
      r["significant_vs_base"] = sig_base;
      std::string power_line;
      if (rp.sim_options().power_truths >= 2 && pol.rule != routing::Rule::Static) {
        const RoutingPower w = rp.validation_power(pol);
        const long long need_b = test_truths_needed(w.minus_base_sd, w.minus_base_mean);
        const long long need_s = test_truths_needed(w.minus_best_static_sd, w.minus_best_static_mean);
        const double mde_b = min_detectable_effect(w.minus_base_sd, n), mde_s = min_detectable_effect(w.minus_best_static_sd, n);
        r["power"] = {{"stream", "validation"}, {"key", w.stream.key}, {"truths", w.truths},
                      {"vs_base", {{"validation_mean", w.minus_base_mean}, {"validation_sd", w.minus_base_sd},
                                   {"test_truths_needed", need_b < 0 ? json(nullptr) : json(need_b)}, {"min_detectable_effect", mde_b}}},
                      {"vs_best_static", {{"validation_candidate", w.best_static}, {"validation_mean", w.minus_best_static_mean},
                                          {"validation_sd", w.minus_best_static_sd},
                                          {"test_truths_needed", need_s < 0 ? json(nullptr) : json(need_s)},
                                          {"min_detectable_effect", mde_s}}}};
        auto need_text = [](long long k) { return k < 0 ? std::string("no count (zero effect)") : std::to_string(k); };
        char buf[512];
        std::snprintf(buf, sizeof buf,
                      "    power (validation, %d truths): vs base %.2f (sd %.2f) needs %s test truths, vs best static "
                      "(c%d on validation) %.2f (sd %.2f) needs %s; %d test truths resolve |diff| >= %.2f vs best "
                      "static, %.2f vs base (3 SE, 95 %% power)\n",
                      w.truths, w.minus_base_mean, w.minus_base_sd, need_text(need_b).c_str(), w.best_static,
                      w.minus_best_static_mean, w.minus_best_static_sd, need_text(need_s).c_str(), n, mde_s, mde_b);
        power_line = buf;
      }
      std::string regime_line;
      if (meta.contains("evaluation") && meta["evaluation"].contains("regime_weights")) {
        // prior=mixture: how often the regime weights of the last decision put most weight on the truth's regime.
        const json& rw = meta["evaluation"]["regime_weights"];
        const json& reg = meta["evaluation"]["regime"];
        int hit = 0, n_w = 0;
        double on_true = 0;
        for (size_t t = 0; t < rw.size() && t < reg.size(); ++t) {
          const int g = reg[t].get<int>();
          if (g < 0 || rw[t].empty()) continue;
          size_t arg = 0;
          for (size_t m = 1; m < rw[t].size(); ++m)
            if (rw[t][m].get<double>() > rw[t][arg].get<double>()) arg = m;
          hit += static_cast<int>(arg) == g ? 1 : 0;
          on_true += rw[t][static_cast<size_t>(g)].get<double>();
          ++n_w;
        }
        r["regime_identified"] = n_w ? static_cast<double>(hit) / n_w : 0.0;
        r["regime_weight_on_truth"] = n_w ? on_true / n_w : 0.0;
        char buf[256];
        std::snprintf(buf, sizeof buf,
                      "    mixture prior: the last decision's largest regime weight is the truth's regime on %d of %d test "
                      "truths (mean weight on it %.3f)\n",
                      hit, n_w, n_w ? on_true / n_w : 0.0);
        regime_line = buf;
      }
      out["rules"].push_back(r);
      if (!as_json) {
        std::printf("%-34s %10.2f ± %7.2f  −base %9.2f ± %6.2f  −best_static(c%d) %9.2f ± %6.2f (z %5.2f)  left %3.0f %%  "
                    "oracle %9.2f  %6.0f s\n",
                    args[i].c_str(), e.policy_mean, e.policy_se, bm, bse, e.best_static, dm, dse, dse > 0 ? dm / dse : 0.0,
                    100 * e.left_base_fraction, e.oracle_mean, wall);
        if (pol.rule != routing::Rule::Static && pol.rule != routing::Rule::Oracle) {
          std::printf("    vs best static: %s (z %.2f); vs base: %s (z %.2f)\n",
                      sig_static ? (dm < 0 ? "better by more than 3 SE" : "WORSE by more than 3 SE") : "NOT significant at 3 SE",
                      dse > 0 ? dm / dse : 0.0,
                      sig_base ? (bm < 0 ? "better by more than 3 SE" : "WORSE by more than 3 SE") : "NOT significant at 3 SE",
                      bse > 0 ? bm / bse : 0.0);
          std::fputs(power_line.c_str(), stdout);
          std::fputs(regime_line.c_str(), stdout);
          // kernel_q / knn: per decision node, whether it adapts (the leave-one-out decisions
          // differ between training truths) or averages uniformly (largest width, or >= 95 % of the
          // neighbours), as in the JSON's `adaptivity` and the policy's meta.training.selection.
          if (meta.contains("training") && meta["training"].contains("selection")) {
            const json& ad = meta["training"].value("adaptivity", json::object());
            std::printf("    nodes: %d of %d adaptive, %d uniform%s%s\n", ad.value("adaptive_nodes", 0), ad.value("nodes", 0),
                        ad.value("uniform_nodes", 0), ad.contains("note") ? "; " : "",
                        ad.contains("note") ? ad["note"].get<std::string>().c_str() : "");
            int j = 0;
            for (const json& nd : meta["training"]["selection"]) {
              std::printf("      node %d (stage %d): %s, %s, L %g, k %d, effective neighbours %.1f\n", j++, nd.value("stage", -1),
                          nd.value("adaptive", false) ? "adaptive" : "not adaptive", nd.value("uniform", false) ? "UNIFORM" : "not uniform",
                          nd.value("L", 0.0), nd.value("k", 0), nd.value("effective_neighbours", 0.0));
            }
          }
        }
      }
      std::fflush(stdout);
    }
    // Per truth regime (routing.truth_regimes): each candidate's test mean, and the best candidate
    // per regime: the bound of a vehicle told the regime (chosen in hindsight on the test truths).
    if (have_first && inst.routing && !inst.routing->regime_shift_m.empty()) {
      const RoutingSimulation* sim = &rp.test_simulation(first_policy);
      const int R = static_cast<int>(inst.routing->regime_shift_m.size());
      json per = json::array();
      std::vector<double> told(sim->truths, 0.0), bs(sim->truths, 0.0);
      for (int g = 0; g < R; ++g) {
        std::vector<double> mean(sim->candidates, 0.0);
        int n = 0;
        for (int t = 0; t < sim->truths; ++t)
          if (sim->regime[t] == g) {
            ++n;
            for (int c = 0; c < sim->candidates; ++c) mean[c] += sim->c(t, c);
          }
        int best = 0;
        for (int c = 0; c < sim->candidates; ++c) {
          mean[c] /= std::max(1, n);
          if (mean[c] < mean[best]) best = c;
        }
        for (int t = 0; t < sim->truths; ++t)
          if (sim->regime[t] == g) told[t] = sim->c(t, best);
        per.push_back({{"regime", g}, {"shift_m", inst.routing->regime_shift_m[g]}, {"truths", n}, {"candidate_mean", mean}, {"best", best}});
        if (!as_json) {
          std::printf("regime %d (shift %g m, %d test truths): candidate means", g, inst.routing->regime_shift_m[g], n);
          for (int c = 0; c < sim->candidates; ++c) std::printf(" c%d %.0f", c, mean[c]);
          std::printf("; best c%d\n", best);
        }
      }
      double dm, dse;
      for (int t = 0; t < sim->truths; ++t) bs[t] = best_static[t];
      paired(told, bs, dm, dse);
      out["regime_told"] = {{"regimes", per}, {"minus_best_static", dm}, {"minus_best_static_se", dse}};
      if (!as_json)
        std::printf("regime told (best candidate per regime, in hindsight) − best static: %.2f ± %.2f (z %.2f)\n", dm, dse,
                    dse > 0 ? dm / dse : 0.0);
    }
    if (as_json) std::cout << out.dump(1) << "\n";
    else
      std::printf("test stream: %s, key %llu, seed %llu (figures above); training / validation streams: key = seed\n",
                  to_string(ts.seeding), static_cast<unsigned long long>(ts.key), static_cast<unsigned long long>(ts.seed));
    return 0;
  } catch (const InputError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "routing_compare: " << e.what() << "\n";
    return 1;
  }
}
