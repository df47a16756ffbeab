#pragma once
// Monte-Carlo TL objective (thesis Eq. 5.23, steps 1-7 of Ch. 5.3.2): the expected posterior
// TLr variance of a path, E_truth[ Σ_q w_q var(TLr_q | data) ], in dB²·m² (or dB²).
//
// Procedure for a path (DataSet d' from oa::project_path, raw samples from oa::sample_path):
//  1. T truths c̄ + C1 sampled from the prior (Eq. 5.16) on the union of the SVP and OA axes.
//  2. CTD data: every raw sample reads the truth at its nearest OA node plus noise N(0, Rω);
//     samples of one node are averaged (the measurement model of Eq. 5.6).
//  3. OA posterior mean c(+) (OaModel::posterior_mean, Eq. 5.8).
//  4. Posterior covariance Λc(+) (Eq. 5.9) is never formed: each realization is drawn by
//     "perturbing the data" (Matheron's rule) with the same OA gain K = Cov(c1,d') Cov(d',d')⁻¹:
//       c_k = c(+) + x_s - K (x_d + ε),   (x_s, x_d) ~ prior at (SVP points, data nodes),
//     ε ~ N(0, Rω/N_i), plus N(0, Λc2) per SVP point (the unresolved part, Eq. 5.9) when
//     `unresolved`. This is exactly N(c(+), Λc(+)).
//  5. Prior samples use the separable Gaussian kernel: on the rectangular union grid the
//     correlation is ρ_r ⊗ ρ_z, so X = S_r Z S_zᵀ with S = symmetric square roots of the 1-D
//     correlation matrices (eigen-decomposition, negative round-off eigenvalues clipped) and Z
//     iid N(0,1); the value at a point is σ(p)·X(p). No dense Cholesky of the full grid.
//  6. One PE run per realization (realizations only perturb the SVP points in the water; the
//     PE field is bilinear on the SVP grid as in setup.hpp), sample variance of TLr per
//     TL point, weighted sum; mean over truths.
//  7. Standard error: sd over truths / √T when T >= 2, else the jackknife over realizations.
// Common random numbers: every random number comes from a stream seeded by (seed, truth,
// realization, purpose), and the path-independent draws (fields, Λc2 noise) come first, so the
// same seed gives the same truths, fields and noise for every path. Realizations run on
// `threads` threads (one pe::Solver each); results do not depend on the thread count.
#include <Eigen/Core>
#include <cstdint>
#include <random>

#include "areabench/objective.hpp"
#include "areabench/oa/dataset_cache.hpp"
#include "areabench/oa/oa.hpp"
#include "areabench/params.hpp"
#include "areabench/random.hpp"
#include "areabench/tl/jacobian.hpp"
#include "areabench/tl/setup.hpp"

namespace areabench {
struct ObjectiveInfo;
}

namespace areabench::tl {

// Symmetric square root S (S S = R) of the Gaussian correlation matrix R_ij = exp(-((x_i-x_j)/L)²/2)
// on the coordinates x (eigen-decomposition, negative round-off eigenvalues clipped). The 1-D
// factor of the Kronecker samplers (PriorSampler here, sim::TruthSet).
Eigen::MatrixXd gaussian_corr_sqrt(const std::vector<double>& x, double L);
// Low-rank factor F (n x k, F Fᵀ = R up to the dropped eigenvalues <= rel_tol·λ_max): the
// eigenvectors scaled by √λ. F Z (Z iid k x ...) has the law of S Z; on fine grids (spacing << L)
// k << n, so sampling costs k normals instead of n.
Eigen::MatrixXd gaussian_corr_factor(const std::vector<double>& x, double L, double rel_tol = 1e-12);

// Correlated N(0, ρ) fields on the union grid of the SVP axes and the OA grid axes.
class PriorSampler {
 public:
  explicit PriorSampler(const oa::OaModel& model);
  // X (union ranges x union depths) with Cov(X(a), X(b)) = ρ(a, b); uses nr·nz normals of rng.
  // Thread-safe (no state besides rng).
  void sample(std::mt19937_64& rng, Eigen::MatrixXd& X) const;
  // The same with caller-kept scratch Z (the normals) and SZ (Sr Z): no allocation once sized.
  void sample(std::mt19937_64& rng, Eigen::MatrixXd& X, Eigen::MatrixXd& Z, Eigen::MatrixXd& SZ) const;
  // Prior perturbation C1 = σ·X at SVP point i / at OA node `node`, m/s.
  double svp(const Eigen::MatrixXd& X, int i) const { return model_.sigma()[i] * X(svp_r_[i], svp_z_[i]); }
  double node(const Eigen::MatrixXd& X, int node) const;

 private:
  const oa::OaModel& model_;
  Eigen::MatrixXd Sr_, Sz_;
  std::vector<int> svp_r_, svp_z_, oa_r_, oa_z_;
};

struct McOptions {
  int truths = 4;             // T >= 1
  int realizations = 50;      // R >= 2 per truth
  std::uint64_t seed = 1;
  int threads = 0;            // 0: hardware concurrency
  bool unresolved = true;     // add N(0, Λc2) at SVP points to posterior realizations
  // Read by McTlObjective only (the engine uses `seed` as given). streams: the objective's
  // evaluate() (what an optimiser compares) draws from the validation stream
  // stream_seed("validation", seed), details() (the reported figure) from the test stream
  // stream_seed("test", test_key) with test_truths truths (0: truths). legacy: `seed` for both.
  Seeding seeding = Seeding::Streams;
  std::uint64_t test_key = 1;
  int test_truths = 0;
};

struct McResult {
  double value = 0;        // mean over truths of Σ w var(field)
  double std_error = 0;
  std::vector<double> per_truth;
  // samples[t](k, q): field value (dB) of realization k of truth t at TL point q; kept on request.
  std::vector<Eigen::MatrixXd> samples;
  Eigen::VectorXd variance_map;  // per TL point, mean over truths of var (dB²)
  long long pe_runs = 0;
  double seconds = 0;
};

// Estimate ± standard error from the first `count` realizations of every truth (Fig. 5-8c).
struct McEstimate {
  int realizations = 0;
  double value = 0, std_error = 0;
};
McEstimate mc_estimate(const McResult& r, const Eigen::VectorXd& weights, int count);

// Path-dependent pieces of one Monte-Carlo evaluation (steps 1-4).
struct McPrepared {
  oa::DataSet data;                  // d' of the path (empty: a-priori)
  Eigen::MatrixXd gain;              // Cov(c1,d') Cov(d',d')⁻¹, n x m
  Eigen::VectorXd noise_sd;          // sqrt(Rω / N_i), m/s
  std::vector<Eigen::VectorXd> cplus;  // c(+) per truth at the SVP points, m/s
  double unresolved_sd = 0;          // sqrt(Λc2) added per SVP point, m/s
  std::vector<Eigen::VectorXd> data_values;  // simulated datum values per truth, m/s (empty a-priori)
  // When set, realization k draws from the stream of (stream_seed, truth 0, k) whatever t is
  // (posterior_given_data); else from (options().seed, t, k).
  bool own_stream = false;
  std::uint64_t stream_seed = 0;
  // When set, used instead of gain (posterior_given_data: the cached gain, not copied per call);
  // must outlive the use of this McPrepared.
  const Eigen::MatrixXd* gain_view = nullptr;
  const Eigen::MatrixXd& gain_matrix() const { return gain_view != nullptr ? *gain_view : gain; }
};

// Scratch of one realization (the prior field, its normals, Sr·Z, the perturbation at the data),
// reused so that a realization allocates nothing once the sizes are reached.
struct McScratch {
  Eigen::MatrixXd X, Z, SZ;
  Eigen::VectorXd xd;
};

// One truth's Monte-Carlo posterior (posterior_given_data).
struct McTruthResult {
  double value = 0;      // Σ_q w_q var(field_q | data), sample variance over the realizations, dB²·m²
  double std_error = 0;  // jackknife over realizations
  long long pe_runs = 0;
};

class MonteCarloTl {
 public:
  MonteCarloTl(const Instance& inst, McOptions opt);
  const PeSetup& setup() const { return setup_; }
  const oa::OaModel& model() const { return *model_; }
  const McOptions& options() const { return opt_; }
  const Instance& instance() const { return *inst_; }
  // Posterior (Eq. 5.23) for a path of depths z0..zN; field Tlr (default) or Tl.
  McResult posterior(const std::vector<double>& depths_m, Field field = Field::Tlr, bool keep_samples = false) const;
  // A-priori variance: realizations c̄ + C1 (no data, no Λc2), `realizations` of them (truths
  // are irrelevant). Fills both maps when tl_map / tlr_map are given.
  McResult prior(int realizations, Field field = Field::Tlr, bool keep_samples = false,
                 Eigen::VectorXd* tl_map = nullptr, Eigen::VectorXd* tlr_map = nullptr) const;
  // Steps 1-4: truths, data, posterior means and the gain (depths == nullptr: a-priori, 1 truth).
  McPrepared prepare(const std::vector<double>* depths_m, int truths, bool unresolved) const;
  // Realization k of truth t at the SVP points (m/s); deterministic in (seed, t, k).
  void realization(const McPrepared& p, int t, int k, Eigen::VectorXd& c_svp, Eigen::MatrixXd& scratch) const;
  // The same on a reused McScratch (bit-identical).
  void realization(const McPrepared& p, int t, int k, Eigen::VectorXd& c_svp, McScratch& scratch) const;

  // Per-truth entry point (issue 9: when the vehicle adapts, the data depend on the truth).
  // d: the data set of a track (sim::project_track), datum_values: the mean measured c per datum
  // (sim::datum_values), m/s. c(+) = c̄ + K (d_values - c̄_d) with the OA gain K = Cov(c1,d')
  // Cov(d',d')⁻¹ (Eq. 5.8); `realizations` draws by Matheron's rule exactly as posterior() does
  // (plus Λc2 when options().unresolved), one PE run each, weighted sample variance of `field`.
  // Deterministic in stream_seed (the stream of truth 0 of an MC with seed = stream_seed, so with
  // the data of posterior()'s truth 0 and stream_seed = options().seed it reproduces per_truth[0]).
  // K and its noise sd are cached by d (dataset_cache.hpp): a non-adaptive track has the same d
  // in every truth and pays the Cholesky of Cov(d', d') once. Runs on options().threads threads.
  McTruthResult posterior_given_data(const oa::DataSet& d, const Eigen::VectorXd& datum_values, int realizations,
                                     std::uint64_t stream_seed, Field field = Field::Tlr) const;
  // c(+) at the SVP points (m/s) exactly as posterior_given_data forms it (same cached gain, same
  // arithmetic): the background of the re-linearised terminal cost (RelinearisedTl).
  Eigen::VectorXd posterior_mean_given_data(const oa::DataSet& d, const Eigen::VectorXd& datum_values) const;
  long long gain_cache_hits() const { return gain_cache_->hits(); }

 private:
  McResult run(const McPrepared& p, int realizations, Field field, bool keep, Eigen::VectorXd* tl_map,
               Eigen::VectorXd* tlr_map) const;
  struct Gain;
  // c(+) = c̄ + K (values - c̄_d); the gain of d (cached) in *gain when d is not empty.
  Eigen::VectorXd cplus_given_data(const oa::DataSet& d, const Eigen::VectorXd& values,
                                   std::shared_ptr<const Gain>* gain) const;
  std::shared_ptr<const Instance> inst_;
  std::shared_ptr<const oa::OaModel> model_;
  PeSetup setup_;
  PriorSampler sampler_;
  McOptions opt_;
  struct Gain {
    Eigen::MatrixXd K;         // n x m
    Eigen::VectorXd noise_sd;  // m
  };
  std::shared_ptr<oa::DataSetCache<Gain>> gain_cache_ = std::make_shared<oa::DataSetCache<Gain>>(32);
  // Per-thread PE workspaces (solver, result, field copy, realization scratch) kept between
  // calls: a thread of run() leases one and gives it back, so the yoyo / routing hot loops
  // (thousands of posterior_given_data calls, fresh threads each) construct no solver after
  // warm-up. Shared by copies (same set-up). mc_tl.cpp.
  struct WorkerPool;
  std::shared_ptr<WorkerPool> workers_;
};

// Seed streams (McOptions::seeding): evaluate() scores a path on the validation stream, details()
// on the test stream (legacy: both on `seed`), so a path chosen by comparing evaluate() values is
// reported on truths the choice never read.
class McTlObjective : public Objective {
 public:
  McTlObjective(const Instance& inst, McOptions opt, Field field);
  std::string name() const override { return "mc_tl"; }
  std::string unit() const override { return unit_; }
  Sense sense() const override { return Sense::Minimize; }
  // posterior (primary, expected posterior variance), std_error, pe_runs.
  std::vector<ObjectiveValue> details(const Solution& s) const override;
  // The engine of the reported figure (details(): the test stream under seeding=streams).
  const MonteCarloTl& engine() const { return mc_; }
  // The engine of evaluate() (the validation stream under seeding=streams; legacy: engine()).
  const MonteCarloTl& choice_engine();

 protected:
  double do_evaluate(const Solution& s) override { return choice_engine().posterior(s.depths_m, field_).value; }

 private:
  MonteCarloTl mc_;
  McOptions choice_opt_;
  std::unique_ptr<MonteCarloTl> choice_;  // built on first evaluate() (streams only)
  Field field_;
  std::string unit_;
};

// McOptions as parameters (truths, realizations, seed, threads, unresolved), declared once.
const ParamSet<McOptions>& mc_params();
ObjectiveInfo mc_tl_info();

}  // namespace areabench::tl
