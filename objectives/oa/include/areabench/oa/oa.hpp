#pragma once
// Measurement model and objective analysis (thesis Ch. 5.3.1, Eq. 5.5-5.19).
//
// Sampling: the CTD samples every v·dt metres of arc length. The sample clock is restarted at
// every waypoint: segment k contributes samples at s = 0, h, 2h, ... < L_k (h = v·dt) and the
// final waypoint adds one, so each segment's data depend on that segment only (this makes the
// objective exactly block-additive for look-back and exhaustive search; versus a continuous
// clock it moves at most one sample per segment). Each sample goes to its nearest OA node; a
// node hit by N_i samples is one datum with noise Rω/N_i (Eq. 5.6, 5.13, 5.15).
#include <Eigen/Core>
#include <vector>

#include "areabench/instance.hpp"

namespace areabench::oa {

// The OA grid (Fig. 5-5): ranges 0, Δr, ..., >= max range; depths 0, Δz, ... down to the deepest
// level a path can reach plus one step.
class OaGrid {
 public:
  explicit OaGrid(const Instance& inst);
  int nr() const { return nr_; }
  int nz() const { return nz_; }
  double dr() const { return dr_; }
  double dz() const { return dz_; }
  int size() const { return nr_ * nz_; }
  int node(int ir, int iz) const { return ir * nz_ + iz; }
  int ir(int node) const { return node / nz_; }
  int iz(int node) const { return node % nz_; }
  double range(int node) const { return ir(node) * dr_; }
  double depth(int node) const { return iz(node) * dz_; }
  int nearest(double r, double z) const;  // clamps to the grid

 private:
  int nr_ = 0, nz_ = 0;
  double dr_ = 0, dz_ = 0;
};

struct Datum {
  int node = 0;       // OA node id
  double count = 0;   // N_i, samples projected onto it
};
using DataSet = std::vector<Datum>;  // distinct nodes, in first-hit order

// Samples of one segment (r0,z0)->(r1,z1), metres; adds the end point too if include_end.
// Counts are merged per node within the call.
void project_segment(const OaGrid& g, double r0, double z0, double r1, double z1, double spacing_m,
                     bool include_end, DataSet& out);
// Whole path z0..zN at ranges k·Δr; counts merged over the path.
DataSet project_path(const Instance& inst, const OaGrid& g, const std::vector<double>& depths_m);
// The same into `out` (cleared first), reusing its capacity.
void project_path(const Instance& inst, const OaGrid& g, const std::vector<double>& depths_m, DataSet& out);
// Raw sample positions (r, z) of a path, in order (for simulated CTD data).
std::vector<Eigen::Vector2d> sample_path(const Instance& inst, const std::vector<double>& depths_m);

struct OaWorkspace;  // per-thread scratch of the full-path evaluations (oa.cpp)

// How a whole data set is assimilated (trace_reduction with a diagonal weight, ur_diagonal).
//  - Banded (default): C1's correlation (Eq. 5.16) is a Gaussian, so with the data sorted by range
//    Cov(d', d') is banded up to entries below rho_cut·σσ; banded_oa.cpp factors the band and
//    solves Cov(c1, d') by column blocks, each stopped when a rigorous bound on the rest of its
//    solve is below tol·(its value so far). rho_cut is chosen per data set from tol (the bound of
//    the truncated covariance, ||E||/λ_min ≤ tol/4). The objective then differs from the dense
//    one by at most `tol` relative (BandedOaStats::error_bound states the bound per call), and
//    time and memory grow with the data nodes × the band, i.e. linearly in the section length.
//  - Dense: the full Cholesky of Cov(d', d') (m³/3) and solve (m²·n): the reference.
// The weighted-dense form (linear_tl, B_dense) is always dense.
// AREABENCH_OA=banded|dense and AREABENCH_OA_TOL (a positive decimal, default 1e-10) set the
// defaults of every model of the process (parsed strictly by check_environment()).
enum class OaMethod { Banded, Dense };
struct OaOptions {
  OaMethod method = OaMethod::Banded;
  double tol = 1e-10;  // relative bound on the objective's difference from the dense path
};
OaOptions oa_options_from_environment();

// What one banded evaluation did (banded_oa.cpp), for tests and the benchmarks.
struct BandedOaStats {
  double rho_cut = 0;       // correlation below which a covariance entry is dropped
  double range_cut_m = 0;   // Lr·sqrt(2 ln(1/rho_cut))
  double error_bound = 0;   // rigorous bound on |f − f_dense| / f (exact arithmetic)
  int band_rows = 0;        // widest band of the factor, rows
  int columns = 0;          // SVP points solved (the others are beyond the cut of every datum)
  long long rows_solved = 0;  // Σ over column blocks of the rows of their forward solves
  double bytes = 0;         // peak working memory of the call (factor panels, window, solve buffers)
};

// The prior on the SVP grid restricted to points in the water (z <= seabed at their range), the
// weights, and covariance assembly. Immutable after construction; thread-safe.
class OaModel {
 public:
  explicit OaModel(const Instance& inst);
  const Instance& instance() const { return *inst_; }
  const OaGrid& grid() const { return grid_; }

  // Active SVP points (in the water).
  int size() const { return static_cast<int>(idx_r_.size()); }
  double svp_range(int i) const;
  double svp_depth(int i) const;
  int svp_grid_index(int i) const { return grid_index_[i]; }  // ir * nz_svp + iz
  const Eigen::VectorXd& sigma() const { return sigma_; }     // σ_i, m/s
  const Eigen::VectorXd& weights() const { return w_; }       // w_i, m² (or 1 when "uniform")
  double prior_total() const;        // Σ w σ², (m/s)²·m²
  double unresolved_total() const;   // Σ w Λc2, (m/s)²·m²

  // σ at an OA node, bilinear from the SVP grid (m/s).
  double node_sigma(int node) const { return node_sigma_[node]; }
  // Correlation of C1 between two OA nodes / between SVP point i and an OA node (Eq. 5.16).
  double rho_nodes(int a, int b) const;
  double rho_svp_node(int i, int node) const;

  // Cov(c1, d'), n x m (Eq. 5.14, 5.17).
  Eigen::MatrixXd cross_cov(const DataSet& d) const;
  // Signal covariance between two data sets, m_a x m_b (no noise).
  Eigen::MatrixXd data_cross(const DataSet& a, const DataSet& b) const;
  // Cov(d', d') = signal + diag(Rω / N_i), m x m (Eq. 5.15, 5.18).
  Eigen::MatrixXd data_cov(const DataSet& d) const;
  double noise_variance(const Datum& d) const;  // Rω / N_i

  // diag(UR) (Eq. 5.4, 5.19), (m/s)²; throws NotPositiveDefinite.
  Eigen::VectorXd ur_diagonal(const DataSet& d) const;
  // Full UR (n x n), (m/s)²; for tests and the TL objective.
  Eigen::MatrixXd ur(const DataSet& d) const;
  // Posterior mean c(+) at the active SVP points (Eq. 5.8), m/s: prior mean + Cov(c1,d')K⁻¹(d' - c̄_d').
  // data_m_s are the averaged measured speeds at the data nodes.
  Eigen::VectorXd posterior_mean(const DataSet& d, const Eigen::VectorXd& data_m_s) const;
  // Prior mean at the active SVP points / at an OA node (bilinear), m/s.
  Eigen::VectorXd prior_mean() const;
  double node_mean(int node) const;

  // Reduction tr(BᵀB · UR) = ||L⁻¹ G Bᵀ||²_F for a weight factor B (q x n): the shape shared by
  // the SVP-variance (B = diag √w) and linearised-TL (B = W_TL^½ A) objectives.
  // When B_dense is empty, B = diag(b_diag). Uses per-thread buffers: after the first call of a
  // given size it allocates nothing.
  double trace_reduction(const DataSet& d, const Eigen::VectorXd& b_diag,
                         const Eigen::MatrixXd& B_dense) const;

  // The method of trace_reduction (diagonal B) and ur_diagonal; set before sharing the model.
  const OaOptions& options() const { return opts_; }
  void set_options(const OaOptions& o) { opts_ = o; }
  // Σ_i b_i² UR_ii by the banded method whatever options() says (b_diag empty: b = 1); fills
  // diag(UR) when ur is given and the call's statistics when st is. Throws NotPositiveDefinite.
  double banded_reduction(const DataSet& d, const Eigen::VectorXd& b_diag, Eigen::VectorXd* ur,
                          BandedOaStats* st = nullptr) const;

 private:
  void factor_data_cov(const DataSet& d, OaWorkspace& ws) const;
  void fill_cross_rows(const OaWorkspace& ws, int m, const double* scale, double* X) const;
  const double* whitened(const DataSet& d, OaWorkspace& ws) const;
  const Instance* inst_;
  OaGrid grid_;
  std::vector<int> idx_r_, idx_z_, grid_index_;
  Eigen::VectorXd sigma_, w_;
  std::vector<double> node_sigma_;
  // Separable correlation tables: OA-OA by index difference, SVP-OA by (svp axis index, oa index).
  std::vector<double> rr_oa_, rz_oa_;
  Eigen::MatrixXd rr_svp_oa_, rz_svp_oa_;
  OaOptions opts_ = oa_options_from_environment();
};

// Cholesky of a covariance that must be positive definite; throws NotPositiveDefinite with `what`.
void checked_cholesky(Eigen::MatrixXd& a, const char* what);

// Incremental form of trace_reduction for a path built segment by segment (block Cholesky).
// push() of a segment costs O(m_b m_a (m_a + q)); pop() is O(1).
class IncrementalOa {
 public:
  IncrementalOa(const OaModel& model, Eigen::VectorXd b_diag, Eigen::MatrixXd B_dense);
  // Segment (r0,z0)->(r1,z1); include_end adds the final waypoint's sample. Returns the increment.
  double push(double r0, double z0, double r1, double z1, bool include_end);
  double push_data(const DataSet& block);
  void pop();
  void clear();
  int depth() const { return static_cast<int>(blocks_.size()); }
  double value() const { return values_.empty() ? 0.0 : values_.back(); }

 private:
  void reserve(int m);
  const OaModel& model_;
  Eigen::VectorXd b_diag_;
  Eigen::MatrixXd B_;
  int q_ = 0, m_ = 0;
  std::vector<int> nodes_;
  Eigen::MatrixXd L_;            // capacity x capacity; lower factor of Cov(d',d') in the top-left m x m
  std::vector<double> Y_;        // L⁻¹ (G Bᵀ)ᵀ, row-major capacity x q (rows 0..m-1 in use)
  std::vector<int> blocks_;      // data size before each block
  std::vector<double> values_;   // objective after each block
  std::vector<double> W_, S_, H_;  // push scratch (L21ᵀ, Schur complement, G_b), grown on demand
  DataSet scratch_;
};

}  // namespace areabench::oa
