#pragma once
// The adaptive on-board routing problem (thesis Ch. 6.1-6.2, 7.4, Eq. 6.1-6.7): decision = a
// routing policy (Solution.policy_json, the policy file of areabench/routing/policy.hpp) over a
// candidate tree; objective = mean terminal cost g_N = tr{var(TLr|data) ∘ W} (Eq. 6.4) over
// held-out test truths, dB²·m² (or dB² with uniform TL weights), minimised.
//
// Terminal cost (per truth and candidate; problem parameter terminal_cost):
// - mc_tl (default): the Monte-Carlo posterior TLr variance given that truth's CTD data
//   (tl::MonteCarloTl::posterior_given_data: c(+) from the data, `realizations` posterior draws
//   through the PE).
// - relin_tl: the TL re-linearised at the posterior mean of that truth (tl::RelinearisedTl):
//   c(+) from the data as above, A(c(+)) = ∂TLr/∂c by the tangent PE at c(+), cost
//   tr(W A(c(+)) Λc(+) A(c(+))ᵀ) + Λc2 tr(W A(c(+)) A(c(+))ᵀ), the linear_tl posterior total with A
//   moved to c(+) (equal to it when c(+) = c̄). One tangent Jacobian per (truth, candidate); no
//   realizations (cost_se = 0).
// The linearised cost with A at the principal estimate would make every policy static (the
// posterior covariance does not depend on the data), so it is not offered.
//
// Seed streams (problem parameter `seeding`):
// - streams (default): three disjoint streams, truth i of stream S drawn from the TruthSet with
//   seed stream_seed(S, key) = hash(name of S, key) (noise, regime and MC realizations keyed by
//   the same seed and i): `train` and `validation` with key = `seed`, `test` with key =
//   `test_key`. No choice (training, leave-one-out widths, base=best, planning) reads the test
//   stream, so changing test_key changes only the reported figures.
// - legacy (before issue 26): one stream of seed `seed`; test truths t = 0..T_test-1, training
//   t = kTrainTruthBase + i, validation t = kValidationTruthBase + i.
// Simulation (shared by training in the solvers and evaluation here): truths of a stream, each
// flown on every candidate; samples of a segment are measured once per truth
// and shared by every candidate flying it (noise keyed by sample position, sim/truth.hpp), the
// OA gain is cached per candidate data set, and the MC realizations of truth t use one stream
// for every candidate (common random numbers).
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "areabench/problem.hpp"
#include "areabench/random.hpp"
#include "areabench/registry.hpp"

namespace areabench {

namespace routing {
struct Policy;
struct CtdSample;
}
namespace sim {
class TruthField;
class TruthSet;
}

inline constexpr int kTrainTruthBase = 1000000;       // training truth t = kTrainTruthBase + i (i < 10^6)
inline constexpr int kValidationTruthBase = 2000000;  // base-path validation truth t = kValidationTruthBase + i

enum class TerminalCost { McTl, RelinTl };
const char* to_string(TerminalCost c);  // "mc_tl" | "relin_tl"

// Seeding (streams | legacy) and stream_seed(): areabench/random.hpp.
enum class TruthStream { Test, Train, Validation };
const char* to_string(TruthStream s);  // "test" | "train" | "validation"

// Where the truths of a stream come from: truth i (i = 0..count-1) is truth first + i of the
// sim::TruthSet with seed `seed`.
struct StreamInfo {
  TruthStream stream = TruthStream::Test;
  Seeding seeding = Seeding::Streams;
  std::uint64_t key = 0;   // streams: test_key (test) or seed (train, validation); legacy: seed
  std::uint64_t seed = 0;  // the TruthSet / noise / realization seed
  int first = 0;           // first truth id (legacy: 0, kTrainTruthBase, kValidationTruthBase)
};

struct RoutingSimOptions {
  int realizations = 20;       // MC posterior realizations per (truth, candidate), >= 2
  std::uint64_t seed = 1;      // truth and realization streams
  int threads = 0;             // MC / tangent threads (0: hardware concurrency)
  TerminalCost terminal_cost = TerminalCost::McTl;
  Seeding seeding = Seeding::Streams;
  std::uint64_t test_key = 1;  // seeding=streams: key of the test stream (read by the evaluation only)
  int power_truths = 20;       // validation truths of the power calculation (0: none)
  double regime_scale = 1;     // factor on routing.truth_regimes shifts (the "where adaptivity pays" walk)
};

// Features and terminal costs of a set of truths flown on every candidate of a tree.
struct RoutingSimulation {
  int truths = 0, candidates = 0, groups = 0;
  std::vector<int> truth_ids;    // truth index within the stream (legacy: the truth id t)
  StreamInfo stream;             // which stream the truths come from
  std::vector<double> cost;      // truths x candidates, terminal-cost unit
  std::vector<double> cost_se;   // jackknife SE over the realizations, same layout (0 for relin_tl)
  // Distinct segments of the tree: (stage s, z_{s-1}, z_s); raw group features per truth.
  struct Segment {
    int stage = 0;
    double z_from = 0, z_to = 0;
  };
  std::vector<Segment> segments;
  std::vector<double> features;  // truths x segments x groups, m/s
  std::vector<int> regime;       // per truth: index into routing.truth_regimes (-1: none)
  long long pe_runs = 0;         // mc_tl: PE runs of the realizations
  long long jacobians = 0;       // relin_tl: tangent Jacobians (one per truth and candidate)
  double jacobian_seconds = 0;   // relin_tl: wall seconds in them
  double seconds = 0;
  double c(int t, int cand) const { return cost[static_cast<size_t>(t) * candidates + cand]; }
  int segment_index(int stage, double z_from, double z_to) const;  // -1 if absent
  const double* segment_features(int t, int seg) const {
    return features.data() + (static_cast<size_t>(t) * segments.size() + seg) * groups;
  }
};

// Per-test-truth outcome of a policy and the summary figures (all costs in unit()).
struct RoutingEvaluation {
  std::vector<int> chosen;          // candidate flown per test truth
  std::vector<int> oracle_chosen;   // best candidate in hindsight per test truth
  std::vector<double> policy_cost, base_cost, oracle_cost;
  double policy_mean = 0, policy_se = 0, base_mean = 0, base_se = 0, oracle_mean = 0, oracle_se = 0;
  double diff_mean = 0, diff_se = 0;   // paired policy - base
  double left_base_fraction = 0;       // share of test truths not flown on the base path
  double oracle_gap_closed = 0;        // (base - policy) / (base - oracle); 0 when base == oracle
  std::vector<double> candidate_mean;  // mean cost of each candidate flown statically
  int best_static = 0;                 // the candidate with the smallest mean (hindsight on the test truths)
  double best_static_mean = 0, best_static_se = 0;
  double diff_vs_best_static = 0, diff_vs_best_static_se = 0;  // paired policy - best static
};

// Power calculation (issue 26): the policy flown on `truths` truths of the validation stream (never
// the test stream), paired differences per truth. The test count needed to detect an effect delta
// at kPowerZ SE with probability kPower is n = ((kPowerZ + z_power) sd / delta)^2; the smallest
// effect the test count n resolves so is (kPowerZ + z_power) sd / sqrt(n).
inline constexpr double kPowerZ = 3.0;
inline constexpr double kPower = 0.95;
inline constexpr double kPowerZQuantile = 1.6448536269514722;  // Phi^-1(kPower)
struct RoutingPower {
  StreamInfo stream;   // validation
  int truths = 0;
  int best_static = 0;  // the candidate with the smallest validation mean (a choice on validation)
  double policy_mean = 0;  // the policy's mean terminal cost on the validation truths (its validation score)
  double minus_base_mean = 0, minus_base_sd = 0;                // policy − base per truth
  double minus_best_static_mean = 0, minus_best_static_sd = 0;  // policy − best_static per truth
};
// Smallest effect resolved at kPowerZ SE with power kPower by n test truths.
double min_detectable_effect(double sd, int n);
// Test truths needed for an effect of |delta| (0 when sd = 0 and delta != 0; -1 when delta = 0:
// no count resolves a zero effect).
long long test_truths_needed(double sd, double delta);

// Receding-horizon planning on the OA posterior (rules replan and rollout, problems/routing/README.md):
// parameters read from the policy's meta.planning.
// prior (meta.planning.prior): "oa" (default) plans on the OA prior alone, whose mean has no
// regimes; "mixture" plans on the truths' generative prior when the instance has
// routing.truth_regimes: regime j (shift s_j = thermocline_shift_m[j] · regime_scale, equal shifts
// merged, prior weights equal as the truths draw them) has mean c̄(r, max(0, z − s_j)) and the OA
// covariance; the flown data give the regime weights (regime_weights) and every candidate's
// score is the weighted mean of its per-regime scores (regimes below kMixtureMinWeight skipped).
struct PlanningOptions {
  int realizations = 10;  // MC realizations per planning estimate (>= 2)
  // Posterior-predictive completions of the future data: rollout per child (>= 1, default 4);
  // replan per candidate (0, its default: certainty equivalence, the future data at their mean).
  int completions = 4;
  bool mixture = false;   // prior = mixture (above)
};
inline constexpr double kMixtureMinWeight = 1e-6;
// Posterior regime weights w_j ∝ prior_j · exp(−q_j / 2), q_j = e_jᵀ C⁻¹ e_j: the Gaussian likelihood
// of the flown data (innovation e_j under regime j, covariance C common to all regimes, so its
// determinant cancels), normalised by log-sum-exp. Throws std::invalid_argument on mismatched
// sizes, an empty or non-positive prior.
std::vector<double> regime_weights(const std::vector<double>& quad, const std::vector<double>& prior);
// The same from C (m x m, row-major, symmetric positive definite) and the innovations e_j (m each).
std::vector<double> regime_weights(const std::vector<double>& cov, const std::vector<std::vector<double>>& innovations,
                                   const std::vector<double>& prior);

class AdaptiveRoutingProblem : public Problem {
 public:
  AdaptiveRoutingProblem(const Instance& inst, RoutingSimOptions sim, int test_truths);
  ~AdaptiveRoutingProblem() override;
  std::string name() const override { return "adaptive_routing"; }
  std::vector<DecisionSpace> spaces() const override { return {DecisionSpace::Policy}; }
  const Instance& instance() const override;
  Objective& objective() override;
  // Parses the policy and checks its tree against the instance (graph levels, arcs, start).
  void check(const Solution& s) const override;
  std::vector<ObjectiveValue> report(const Solution& s) override;

  // Candidates must be graph paths (PathGraph::nodes_of); throws InfeasibleSolution otherwise.
  void check_candidates(const std::vector<std::vector<double>>& candidates) const;
  // Flies truths 0..count-1 of a stream on every candidate. progress(done, total) after each
  // truth (may be empty). Thread-safe w.r.t. other const calls. Test is the evaluation's stream:
  // solvers use Train and Validation only.
  RoutingSimulation simulate(const std::vector<std::vector<double>>& candidates, int groups, TruthStream stream, int count,
                             const std::function<void(int, int)>& progress = {}) const;
  // The same for truth ids [first, first + count) of the legacy single stream (seed `seed`).
  RoutingSimulation simulate(const std::vector<std::vector<double>>& candidates, int groups, int first, int count,
                             const std::function<void(int, int)>& progress = {}) const;
  // Truths i = first..first+count-1 of `stream` under the problem's seeding (legacy: truth ids
  // stream_info(stream).first + i of the single stream).
  RoutingSimulation simulate_truths(const std::vector<std::vector<double>>& candidates, int groups, TruthStream stream,
                                    int first, int count) const;
  // The CTD samples (r, z, measured c) that truth i of `stream` (simulate_truths(candidates, groups,
  // stream, i, 1)) gives on a graph path z0..zN, in flight order: the values the simulation
  // measures there (same truth, regime shift and noise). The Python RoutingEnv flies a tree step
  // by step with them (python/README.md). With seeding=legacy and the test stream, i is the
  // legacy truth id (as before issue 26).
  std::vector<routing::CtdSample> measure_path(const std::vector<double>& path, int i,
                                               TruthStream stream = TruthStream::Test) const;
  // The regime of truth i of `stream` (index into routing.regime_shift_m), -1 without regimes.
  int regime_of(int i, TruthStream stream = TruthStream::Test) const;
  // simulate(stream) kept in memory per (tree, groups, stream, count): rules trained on one
  // problem object share their training simulation.
  std::shared_ptr<const RoutingSimulation> simulate_cached(const std::vector<std::vector<double>>& candidates, int groups,
                                                           TruthStream stream, int count,
                                                           const std::function<void(int, int)>& progress = {}) const;
  StreamInfo stream_info(TruthStream s) const;
  // The test-truth evaluation of a policy (test simulation cached per tree and group count).
  RoutingEvaluation evaluate_policy(const routing::Policy& p);
  const RoutingSimulation& test_simulation(const routing::Policy& p);
  // The power calculation on power_truths validation truths (simulation cached); throws
  // std::invalid_argument when power_truths < 2.
  RoutingPower validation_power(const routing::Policy& p);
  // The same on the first `truths` validation truths (>= 2): the objective figures' validation
  // score uses min(power_truths, test_truths).
  RoutingPower validation_power(const routing::Policy& p, int truths);
  int test_truths() const { return test_truths_; }
  const RoutingSimOptions& sim_options() const { return sim_; }
  std::string unit() const;
  std::string terminal_cost_kind() const { return to_string(sim_.terminal_cost); }
  // One line for the policy file / JSON: what the terminal cost is.
  std::string terminal_cost_what() const;
  // mc_tl: the a-priori MC TLr variance (max(200, realizations) realizations, cached), the
  // reference of the thesis's reduction = prior - posterior.
  double prior_variance();
  // Receding-horizon rules (replan, rollout): planning cost of the decisions (PE runs, seconds).
  long long planning_pe_runs() const;
  double planning_seconds() const;
  // replan / rollout with prior=mixture: per test truth, the regime weights (over
  // routing.truth_regimes, merged regimes share their weight equally) at the last decision the
  // vehicle made on it; empty for other rules and prior=oa.
  std::vector<std::vector<double>> plan_regime_weights(const routing::Policy& p);

 private:
  // A sample's measured sound speed on truth t (truth, regime shift, noise), m/s.
  double measured_c(const sim::TruthSet& truths, const sim::TruthField& field, int t, double shift, double r_m,
                    double z_m) const;
  RoutingSimulation simulate_stream(const std::vector<std::vector<double>>& candidates, int groups, const StreamInfo& si,
                                    int count, const std::function<void(int, int)>& progress) const;
  // replan / rollout: the candidate flown per test truth (cached per policy tree and planning options).
  std::vector<int> plan_choices(const routing::Policy& p, const RoutingSimulation& test);
  // The policy flown on the truths of simulation s (any stream).
  RoutingEvaluation evaluate_on(const routing::Policy& p, const RoutingSimulation& s);
  struct Impl;
  std::unique_ptr<Impl> impl_;
  RoutingSimOptions sim_;
  int test_truths_;
};

ProblemInfo adaptive_routing_info();

}  // namespace areabench
