#pragma once
// Shared by the adaptive_routing solvers (kernel_q, knn, static, oracle, replan, rollout; thesis Ch. 7.4): the
// candidate tree (base path + branches, Fig. 7-15), offline training on simulated truths (Q
// factors by backward recursion, Eq. 7.6-7.7) and the policy file. Each solver is
// routing_solver_info(name, summary, rule): a thin SolverInfo around solve_routing().
#include <string>
#include <vector>

#include "areabench/params.hpp"
#include "areabench/registry.hpp"
#include "areabench/problems/adaptive_routing.hpp"
#include "areabench/routing/policy.hpp"
#include "areabench/solver.hpp"

namespace areabench::solvers {

struct RoutingTrainOptions {
  routing::Rule rule = routing::Rule::KernelQ;
  // Tree (used when the instance's routing block does not say).
  int candidates = 6;       // generated tree: base + candidates-1 branches (thesis Fig. 9-15: 6)
  int offset_levels = 1;    // generated branches: graph levels off the base path
  int length_stages = 2;    // generated branches: segments before rejoining the base
  int lookback_n = 2;       // base path: n-step look-back on linear_tl_path
  std::string base = "auto";  // auto (routing.base_path_m, else look-back) | lookback | yoyo | predetermined | best
  int validation_truths = 40; // base=best: truths t = kValidationTruthBase + i scoring the non-adaptive paths
  // Training.
  int train_truths = 100;   // T_train
  int groups = 4;           // g: feature groups per segment
  int window = 0;           // feature history in segments (0: all flown segments)
  double L = 0;             // kernel width, standardised units²; 0: leave-one-out choice per node
  double h = 0.002;         // conservatism relative to the reference child's mean Q
  int k = 0;                // knn neighbours; 0: leave-one-out choice per node
  // Distance space (issue 26): raw (the thesis's segment features) | posterior (posterior-mean
  // features, a linear map fitted on the training truths) | both.
  std::string features = "raw";
  double ridge = 0.1;       // posterior features: ridge added to the training correlation matrix of the raw features
  // Receding horizon (replan, rollout): no training.
  int plan_realizations = 10;  // MC realizations per planning estimate
  int completions = 4;         // rollout: completions of the future data per child
  int replan_completions = 0;  // replan: completions per candidate (0: certainty equivalence)
  // Planning prior: "oa" (the OA prior, the default) | "mixture" (the truths' regime mixture;
  // areabench/problems/adaptive_routing.hpp, PlanningOptions).
  std::string plan_prior = "oa";
};

std::vector<ParamSpec> routing_param_specs(routing::Rule rule);
RoutingTrainOptions routing_options(routing::Rule rule, const Params& p);

struct RoutingTree {
  std::vector<std::vector<double>> candidates;  // [0] = base path
  std::string base_source;                      // "instance", "lookback:n=<n>", "yoyo" or "predetermined"
  std::string base_selection_json;              // base=best: the validation scores (JSON object), else empty
};
// Base path and branches. Throws InputError naming routing.branches[i] for an infeasible branch.
// base=best simulates the non-adaptive paths on o.validation_truths validation truths first.
RoutingTree build_tree(SolveContext& ctx, AdaptiveRoutingProblem& p, const RoutingTrainOptions& o);
// Branches of a base path on the graph: `stages` x `offsets`, each `length` segments long
// (clamped to the levels; infeasible, duplicate or base-equal ones dropped); at most max_count.
std::vector<std::vector<double>> generate_branches(const Instance& inst, const std::vector<double>& base,
                                                   const std::vector<int>& stages, const std::vector<int>& offsets,
                                                   int length, int max_count);

// Training features and Q factors on a simulation of training truths; L / k chosen by
// leave-one-out when 0. meta_json is stored verbatim in the policy.
routing::Policy train_policy(const RoutingSimulation& train, const std::vector<std::vector<double>>& candidates,
                             const Instance& inst, const RoutingTrainOptions& o);

// The whole solve: tree, training simulation (kernel_q, knn), policy, test evaluation.
SolveSummary solve_routing(Problem& p, const SolveOptions& so, const RoutingTrainOptions& o);

// The registry entry of a routing solver: its parameters (routing_param_specs(rule)) and a Solver
// that supports adaptive_routing and runs solve_routing() with the rule.
SolverInfo routing_solver_info(const std::string& name, const std::string& summary, routing::Rule rule);

}  // namespace areabench::solvers
