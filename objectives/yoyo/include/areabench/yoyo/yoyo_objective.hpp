#pragma once
// Objective of the yoyo_params problem (thesis Eq. 6.8-6.10): for the thermocline-oriented yoyo
// controller with parameters (p, gamma),
//   f(p, gamma) = E_truth[ tr{ var(TLr | data) } ∘ W ],  minimised,
// the expectation over "true" oceans drawn from the prior (objectives/sim truths) and their CTD
// noise, the variance over the posterior given the data of the track flown IN THAT TRUTH (the
// controller adapts to what it measures, so each truth has its own track). Estimated as the mean
// over T truths, with the standard error sd/√T (T >= 2; 0 for T = 1).
//
// Evaluators (per truth t, track flown by sim::fly, data d' = sim::project_track):
//   linear  tr(W A Λc(+) Aᵀ) with A at the principal estimate (Eq. 5.29, 5.44): the linear_tl
//           posterior total of d' (prior − reduction + Λc2 part), dB²·m² (or dB²). The expectation
//           is taken over the truths, never replaced by the principal estimate with zero noise
//           (thesis Ch. 7.2, note 1: the adaptivity would vanish).
//   mc      MonteCarloTl::posterior_given_data: R posterior realizations given the data of truth
//           t through the PE (Eq. 5.23), weighted sample variance of TLr, dB²·m².
//   svp     the SVP-variance posterior total Σ w (σ² − UR_ii + Λc2) of d' (Eq. 5.19), (m/s)²·m²:
//           cheap, for comparing solvers fast; it ignores the acoustics.
// Common random numbers (Fig. 7-7): truth t, its CTD noise (keyed by sample position) and, for mc,
// the realization stream of truth t are the same for every (p, gamma), so differences between
// candidates are not swamped by sampling noise.
// Work reuse: scores are memoised per (p, gamma); per-truth linear / svp reductions are memoised
// per data set, so truths (and candidates) whose tracks project onto the same data set share one
// Cholesky (e.g. gamma = inf: the same UB-LB yoyo in every truth); mc results are memoised per
// (truth, data set, datum values), so candidates that fly the same track in a truth share its PE
// runs (the realization stream depends on the truth only). Both memos are bounded LRU tables
// (lru_cache.hpp): the score table gets memo_mb / 4, the per-truth table memo_mb · 3/4. An evicted
// entry is recomputed bit for bit, so the cap changes the time, never a result.
// Thread-safe; truths run on `threads` threads (0: all cores); results do not depend on it.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "areabench/instance.hpp"
#include "areabench/lru_cache.hpp"
#include "areabench/objective.hpp"
#include "areabench/tl/jacobian.hpp"

namespace areabench::sim {
class TruthSet;
struct Track;
}  // namespace areabench::sim
namespace areabench::oa {
class SvpVarianceObjective;
}
namespace areabench::tl {
class LinearTlObjective;
class MonteCarloTl;
}  // namespace areabench::tl

namespace areabench::yoyo {

enum class Evaluator { Linear, MonteCarlo, Svp };
const char* to_string(Evaluator e);        // "linear" | "mc" | "svp"
Evaluator parse_evaluator(const std::string& s);  // std::invalid_argument otherwise

struct YoyoOptions {
  Evaluator evaluator = Evaluator::Linear;
  int truths = 20;          // T >= 1
  int realizations = 20;    // R >= 2 per truth (mc)
  std::uint64_t seed = 1;   // truths, noise, realization streams
  int threads = 0;          // 0: all hardware threads
  tl::JacobianOptions jacobian;  // linear: A (field tlr by default)
  double memo_mb = 0;       // cap of the two memo tables together, MB (0: AREABENCH_MEMO_MB, default 256)
};

// One truth's part of f.
struct TruthScore {
  double posterior = 0;   // the evaluator's posterior total for the data of this truth's track
  double std_error = 0;   // mc: within-truth standard error (realizations); else 0
  long long samples = 0;  // CTD samples of the track
  int turns = 0;          // interior turns of the track
};

struct YoyoScore {
  double value = 0;       // mean over truths of TruthScore::posterior, unit()
  double std_error = 0;   // sd over truths / √T
  double prior_total = 0; // the a-priori total of the same quantity (no data), Λc2 part included, unit()
  int truths = 0;
  long long pe_runs = 0;  // mc only
  std::vector<TruthScore> per_truth;
};

class YoyoObjective : public Objective {
 public:
  YoyoObjective(const Instance& inst, YoyoOptions opt);
  // The evaluators of `other` (PE set-up, Jacobian, MC engine: shared, not rebuilt) on other
  // truths: `truths` truths of seed `seed` (the test stream of yoyo_params), own memo tables.
  YoyoObjective(const YoyoObjective& other, std::uint64_t seed, int truths);
  ~YoyoObjective() override;
  std::string name() const override;   // "yoyo_linear" | "yoyo_mc" | "yoyo_svp"
  std::string unit() const override { return unit_; }
  Sense sense() const override { return Sense::Minimize; }
  // <name>.posterior (primary, f), .std_error, .truths, .prior_total (without Λc2, as linear_tl's),
  // .unresolved_total (the Λc2 part), .reduction (prior_total + unresolved_total − f), and for mc
  // .pe_runs. Solution.params = {p, gamma}; not checked here (the problem checks).
  std::vector<ObjectiveValue> details(const Solution& s) const override;

  const YoyoOptions& options() const { return opt_; }
  const Instance& instance() const { return *inst_; }
  const sim::TruthSet& truth_set() const { return *truths_; }
  // f(p, gamma) with its standard error and per-truth parts (memoised).
  YoyoScore score(int p, double gamma) const;
  // Every (p, gamma) scored so far and still in the score memo, by increasing (p, gamma).
  std::vector<std::pair<std::pair<int, double>, YoyoScore>> scored() const;
  // The tracks flown for truths 0..count-1 (count <= 0: all T truths), CTD samples measured.
  std::vector<sim::Track> tracks(int p, double gamma, int count = 0) const;
  // Occupancy of the memo tables: per (p, gamma) scores, and per data set (linear, svp) or per
  // (truth, data set, values) (mc).
  LruCacheStats score_memo_stats() const { return scores_.stats(); }
  LruCacheStats truth_memo_stats() const;

 protected:
  double do_evaluate(const Solution& s) override;

 private:
  TruthScore score_truth(int p, double gamma, int t) const;
  using ReductionKey = std::vector<std::pair<int, double>>;  // (OA node, count) per datum
  using McKey = std::pair<int, std::vector<double>>;          // truth, (node, count, value) per datum
  static std::size_t memo_bytes(double memo_mb);

  std::shared_ptr<const Instance> inst_;
  YoyoOptions opt_;
  std::unique_ptr<sim::TruthSet> truths_;
  std::shared_ptr<oa::SvpVarianceObjective> svp_;
  std::shared_ptr<tl::LinearTlObjective> linear_;
  std::shared_ptr<tl::MonteCarloTl> mc_;
  std::string unit_;
  double prior_total_ = 0, unresolved_total_ = 0;
  mutable LruCache<std::pair<int, double>, YoyoScore> scores_;
  mutable LruCache<ReductionKey, double> reductions_;
  mutable LruCache<McKey, TruthScore> mc_memo_;
};

// Seed of the realization stream of truth t (mc): the same for every (p, gamma).
std::uint64_t truth_stream_seed(std::uint64_t seed, int t);

}  // namespace areabench::yoyo
