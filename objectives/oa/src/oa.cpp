#include "areabench/oa/oa.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "areabench/errors.hpp"
#include "areabench/limits.hpp"
#include "areabench/oa/correlation.hpp"
#include "dense_kernels.hpp"

namespace areabench::oa {

namespace {
double gauss(double d, double L) { return prior_correlation_1d(d, L); }  // Eq. 5.16, one axis
}  // namespace

OaOptions oa_options_from_environment() {
  OaOptions o;
  if (const char* e = std::getenv("AREABENCH_OA"); e && *e) o.method = std::string(e) == "dense" ? OaMethod::Dense : OaMethod::Banded;
  if (const auto t = env_limit("AREABENCH_OA_TOL", false)) o.tol = std::min(*t, 1e-3);
  return o;
}

OaGrid::OaGrid(const Instance& inst) : dr_(inst.oa.range_step_m), dz_(inst.oa.depth_step_m) {
  nr_ = static_cast<int>(std::ceil(inst.section.max_range_m / dr_ - 1e-9)) + 1;
  nz_ = static_cast<int>(std::ceil(inst.auv.depth_max_m / dz_ - 1e-9)) + 2;
}

int OaGrid::nearest(double r, double z) const {
  int i = static_cast<int>(std::lround(r / dr_));
  int j = static_cast<int>(std::lround(z / dz_));
  i = std::clamp(i, 0, nr_ - 1);
  j = std::clamp(j, 0, nz_ - 1);
  return node(i, j);
}

namespace {
// Appends a sample, merging counts per node: a per-thread node -> position table (reset after each
// call, so a call costs O(samples + |out|) and allocates nothing once warm).
struct Accumulator {
  DataSet& out;
  std::vector<int>& where;  // position in out + 1, 0 when absent
  Accumulator(DataSet& o, int grid_size) : out(o), where(table(grid_size)) {
    for (int i = 0; i < static_cast<int>(out.size()); ++i) where[out[i].node] = i + 1;
  }
  ~Accumulator() {
    for (const Datum& d : out) where[d.node] = 0;
  }
  Accumulator(const Accumulator&) = delete;
  Accumulator& operator=(const Accumulator&) = delete;
  static std::vector<int>& table(int grid_size) {
    thread_local std::vector<int> t;
    if (static_cast<int>(t.size()) < grid_size) t.assign(grid_size, 0);
    return t;
  }
  void add(int node) {
    if (!out.empty() && out.back().node == node) {
      out.back().count += 1;
      return;
    }
    if (const int at = where[node]; at > 0) {
      out[at - 1].count += 1;
      return;
    }
    out.push_back({node, 1.0});
    where[node] = static_cast<int>(out.size());
  }
};
}  // namespace

void project_segment(const OaGrid& g, double r0, double z0, double r1, double z1, double spacing_m,
                     bool include_end, DataSet& out) {
  Accumulator acc(out, g.size());
  const double L = std::hypot(r1 - r0, z1 - z0);
  const int n = L > 0 ? static_cast<int>(std::ceil(L / spacing_m - 1e-12)) : 0;  // s = i·h < L
  for (int i = 0; i < n; ++i) {
    const double t = i * spacing_m / L;
    acc.add(g.nearest(r0 + t * (r1 - r0), z0 + t * (z1 - z0)));
  }
  if (include_end) acc.add(g.nearest(r1, z1));
}

DataSet project_path(const Instance& inst, const OaGrid& g, const std::vector<double>& depths_m) {
  DataSet out;
  project_path(inst, g, depths_m, out);
  return out;
}

void project_path(const Instance& inst, const OaGrid& g, const std::vector<double>& depths_m, DataSet& out) {
  out.clear();
  const double dr = inst.graph.stage_spacing_m, h = inst.auv.sample_spacing_m();
  const int N = static_cast<int>(depths_m.size()) - 1;
  for (int k = 0; k < N; ++k)
    project_segment(g, k * dr, depths_m[k], (k + 1) * dr, depths_m[k + 1], h, k == N - 1, out);
}

std::vector<Eigen::Vector2d> sample_path(const Instance& inst, const std::vector<double>& depths_m) {
  std::vector<Eigen::Vector2d> s;
  const double dr = inst.graph.stage_spacing_m, h = inst.auv.sample_spacing_m();
  const int N = static_cast<int>(depths_m.size()) - 1;
  for (int k = 0; k < N; ++k) {
    const double r0 = k * dr, z0 = depths_m[k], r1 = r0 + dr, z1 = depths_m[k + 1];
    const double L = std::hypot(r1 - r0, z1 - z0);
    const int n = static_cast<int>(std::ceil(L / h - 1e-12));
    for (int i = 0; i < n; ++i) {
      const double t = i * h / L;
      s.emplace_back(r0 + t * (r1 - r0), z0 + t * (z1 - z0));
    }
  }
  if (N >= 0) s.emplace_back(N * dr, depths_m[N]);
  return s;
}

OaModel::OaModel(const Instance& inst) : inst_(&inst), grid_(inst) {
  const auto& P = inst.svp;
  const Axis &ar = P.sigma_m_s.r, &az = P.sigma_m_s.z;
  const double rmax = inst.section.max_range_m;
  // Cell extents: midpoints between grid points, clipped to [0, rmax] x [0, seabed].
  auto lo = [](const Axis& a, int i, double lim) { return i == 0 ? std::max(lim, a.x[0]) : 0.5 * (a.x[i - 1] + a.x[i]); };
  auto hi = [](const Axis& a, int i, double lim) {
    return i + 1 == a.size() ? std::min(lim, a.x[i]) : 0.5 * (a.x[i] + a.x[i + 1]);
  };
  std::vector<double> w;
  std::vector<double> s;
  for (int i = 0; i < ar.size(); ++i) {
    const double r = ar.x[i];
    const double zb = inst.section.seabed_depth(r);
    const double r_lo = std::max(0.0, lo(ar, i, 0.0)), r_hi = std::min(rmax, hi(ar, i, rmax));
    for (int j = 0; j < az.size(); ++j) {
      const double z = az.x[j];
      if (z > zb + 1e-9 || r > rmax + 1e-9) continue;  // not water of this section
      double area;
      if (inst.svp_weights == "uniform") {
        area = 1.0;
      } else {
        // First depth cell starts at the surface, last one ends at the seabed (or the last point).
        const double z_lo = j == 0 ? 0.0 : 0.5 * (az.x[j - 1] + az.x[j]);
        const double z_hi = std::min(zb, j + 1 == az.size() ? std::max(z, zb) : 0.5 * (az.x[j] + az.x[j + 1]));
        area = std::max(0.0, r_hi - r_lo) * std::max(0.0, z_hi - z_lo);
      }
      idx_r_.push_back(i);
      idx_z_.push_back(j);
      grid_index_.push_back(i * az.size() + j);
      w.push_back(area);
      s.push_back(P.sigma_m_s.v(i, j));
    }
  }
  const int n = size();
  sigma_ = Eigen::Map<Eigen::VectorXd>(s.data(), n);
  w_ = Eigen::Map<Eigen::VectorXd>(w.data(), n);

  const int N = grid_.size();
  node_sigma_.resize(N);
  for (int a = 0; a < N; ++a) node_sigma_[a] = P.sigma_m_s.at(grid_.range(a), grid_.depth(a));

  rr_oa_.resize(grid_.nr());
  for (int d = 0; d < grid_.nr(); ++d) rr_oa_[d] = gauss(d * grid_.dr(), P.Lr_m);
  rz_oa_.resize(grid_.nz());
  for (int d = 0; d < grid_.nz(); ++d) rz_oa_[d] = gauss(d * grid_.dz(), P.Lz_m);
  rr_svp_oa_.resize(ar.size(), grid_.nr());
  for (int i = 0; i < ar.size(); ++i)
    for (int k = 0; k < grid_.nr(); ++k) rr_svp_oa_(i, k) = gauss(ar.x[i] - k * grid_.dr(), P.Lr_m);
  rz_svp_oa_.resize(az.size(), grid_.nz());
  for (int j = 0; j < az.size(); ++j)
    for (int k = 0; k < grid_.nz(); ++k) rz_svp_oa_(j, k) = gauss(az.x[j] - k * grid_.dz(), P.Lz_m);
}

double OaModel::svp_range(int i) const { return inst_->svp.sigma_m_s.r.x[idx_r_[i]]; }
double OaModel::svp_depth(int i) const { return inst_->svp.sigma_m_s.z.x[idx_z_[i]]; }
double OaModel::prior_total() const { return w_.dot(sigma_.cwiseProduct(sigma_)); }
double OaModel::unresolved_total() const { return w_.sum() * inst_->svp.unresolved_variance; }

double OaModel::rho_nodes(int a, int b) const {
  return rr_oa_[std::abs(grid_.ir(a) - grid_.ir(b))] * rz_oa_[std::abs(grid_.iz(a) - grid_.iz(b))];
}
double OaModel::rho_svp_node(int i, int node) const {
  return rr_svp_oa_(idx_r_[i], grid_.ir(node)) * rz_svp_oa_(idx_z_[i], grid_.iz(node));
}
double OaModel::noise_variance(const Datum& d) const { return inst_->svp.noise_variance / d.count; }

Eigen::MatrixXd OaModel::cross_cov(const DataSet& d) const {
  const int n = size(), m = static_cast<int>(d.size());
  Eigen::MatrixXd G(n, m);
  for (int c = 0; c < m; ++c) {
    const int a = d[c].node;
    const double sa = node_sigma_[a];
    const int ir = grid_.ir(a), iz = grid_.iz(a);
    for (int i = 0; i < n; ++i) G(i, c) = sigma_[i] * sa * rr_svp_oa_(idx_r_[i], ir) * rz_svp_oa_(idx_z_[i], iz);
  }
  return G;
}

Eigen::MatrixXd OaModel::data_cross(const DataSet& a, const DataSet& b) const {
  Eigen::MatrixXd K(a.size(), b.size());
  for (size_t j = 0; j < b.size(); ++j)
    for (size_t i = 0; i < a.size(); ++i)
      K(i, j) = node_sigma_[a[i].node] * node_sigma_[b[j].node] * rho_nodes(a[i].node, b[j].node);
  return K;
}

Eigen::MatrixXd OaModel::data_cov(const DataSet& d) const {
  Eigen::MatrixXd K = data_cross(d, d);
  for (size_t i = 0; i < d.size(); ++i) K(i, i) += noise_variance(d[i]);
  return K;
}

void checked_cholesky(Eigen::MatrixXd& a, const char* what) {
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(a);
  if (llt.info() != Eigen::Success)
    throw NotPositiveDefinite(std::string(what) +
                              " is not positive definite (check that Rω > 0, σ >= 0 and the grids are finite)");
}

// Per-thread buffers of the full-path evaluations; they only grow, so after the first call of a
// given size an evaluation allocates nothing (a fresh 1-3 MB matrix per call costs more in page
// faults than the arithmetic).
struct OaWorkspace {
  std::vector<double> K, X, G;
  std::vector<int> ir, iz;
  std::vector<double> sig;
  static double* grow(std::vector<double>& v, size_t n) {
    if (v.size() < n) v.resize(n);
    return v.data();
  }
};
namespace {
OaWorkspace& workspace() {
  thread_local OaWorkspace ws;
  return ws;
}
}  // namespace

// Cov(d',d') = R'R in ws.K (row-major upper R = column-major lower L, leading dimension m).
void OaModel::factor_data_cov(const DataSet& d, OaWorkspace& ws) const {
  const int m = static_cast<int>(d.size());
  ws.ir.resize(m);
  ws.iz.resize(m);
  ws.sig.resize(m);
  for (int j = 0; j < m; ++j) {
    ws.ir[j] = grid_.ir(d[j].node);
    ws.iz[j] = grid_.iz(d[j].node);
    ws.sig[j] = node_sigma_[d[j].node];
  }
  double* K = OaWorkspace::grow(ws.K, static_cast<size_t>(m) * m);
  for (int i = 0; i < m; ++i) {
    double* row = K + static_cast<long>(i) * m;
    const double si = ws.sig[i];
    const int ri = ws.ir[i], zi = ws.iz[i];
    for (int j = i; j < m; ++j) row[j] = si * ws.sig[j] * rr_oa_[std::abs(ri - ws.ir[j])] * rz_oa_[std::abs(zi - ws.iz[j])];
    row[i] += noise_variance(d[i]);
  }
  if (!kern::cholesky_upper_rows(m, K, m))
    throw NotPositiveDefinite("Cov(d', d') (Eq. 5.15) is not positive definite (check that Rω > 0, σ >= 0 and the grids are finite)");
}

// X = Gᵀ scaled by `scale` per SVP point (m x n, row-major): X(j,i) = scale_i σ_i σ_j ρ(i, d_j).
void OaModel::fill_cross_rows(const OaWorkspace& ws, int m, const double* scale, double* X) const {
  const int n = size();
  for (int j = 0; j < m; ++j) {
    double* row = X + static_cast<long>(j) * n;
    const double* cr = rr_svp_oa_.data() + static_cast<long>(ws.ir[j]) * rr_svp_oa_.rows();
    const double* cz = rz_svp_oa_.data() + static_cast<long>(ws.iz[j]) * rz_svp_oa_.rows();
    const double sj = ws.sig[j];
    for (int i = 0; i < n; ++i) row[i] = (scale ? scale[i] : 1.0) * sigma_[i] * sj * cr[idx_r_[i]] * cz[idx_z_[i]];
  }
}

// Y = L⁻¹ Gᵀ (m x n, row-major) in ws.X.
const double* OaModel::whitened(const DataSet& d, OaWorkspace& ws) const {
  const int m = static_cast<int>(d.size()), n = size();
  factor_data_cov(d, ws);
  double* X = OaWorkspace::grow(ws.X, static_cast<size_t>(m) * n);
  fill_cross_rows(ws, m, nullptr, X);
  kern::trsm_lower_rows(m, n, ws.K.data(), 1, m, X, n, false);
  return X;
}

Eigen::VectorXd OaModel::ur_diagonal(const DataSet& d) const {
  const int m = static_cast<int>(d.size()), n = size();
  Eigen::VectorXd u = Eigen::VectorXd::Zero(n);
  if (d.empty()) return u;
  if (opts_.method == OaMethod::Banded) {
    banded_reduction(d, Eigen::VectorXd(), &u);
    return u;
  }
  const double* Y = whitened(d, workspace());
  for (int j = 0; j < m; ++j) u += Eigen::Map<const Eigen::VectorXd>(Y + static_cast<long>(j) * n, n).cwiseAbs2();
  return u;
}

Eigen::MatrixXd OaModel::ur(const DataSet& d) const {
  if (d.empty()) return Eigen::MatrixXd::Zero(size(), size());
  using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  Eigen::Map<const RowMat> Y(whitened(d, workspace()), static_cast<long>(d.size()), size());
  return Y.transpose() * Y;
}

Eigen::VectorXd OaModel::prior_mean() const {
  Eigen::VectorXd c(size());
  for (int i = 0; i < size(); ++i) c[i] = inst_->svp.mean_m_s.v(idx_r_[i], idx_z_[i]);
  return c;
}

double OaModel::node_mean(int node) const {
  return inst_->svp.mean_m_s.at(grid_.range(node), grid_.depth(node));
}

Eigen::VectorXd OaModel::posterior_mean(const DataSet& d, const Eigen::VectorXd& data_m_s) const {
  Eigen::VectorXd c = prior_mean();
  if (d.empty()) return c;
  Eigen::MatrixXd K = data_cov(d);
  checked_cholesky(K, "Cov(d', d') (Eq. 5.15)");
  Eigen::VectorXd innov(d.size());
  for (size_t i = 0; i < d.size(); ++i) innov[i] = data_m_s[i] - node_mean(d[i].node);
  auto L = K.triangularView<Eigen::Lower>();
  L.solveInPlace(innov);
  L.transpose().solveInPlace(innov);
  return c + cross_cov(d) * innov;
}

double OaModel::trace_reduction(const DataSet& d, const Eigen::VectorXd& b_diag,
                                const Eigen::MatrixXd& B_dense) const {
  if (d.empty()) return 0.0;
  if (B_dense.size() == 0 && opts_.method == OaMethod::Banded) return banded_reduction(d, b_diag, nullptr);
  OaWorkspace& ws = workspace();
  const int m = static_cast<int>(d.size()), n = size();
  factor_data_cov(d, ws);
  if (B_dense.size() == 0) {
    // H = (G diag b)ᵀ, m x n; the reduction is ||L⁻¹ H||²_F (Eq. 5.19).
    double* H = OaWorkspace::grow(ws.X, static_cast<size_t>(m) * n);
    fill_cross_rows(ws, m, b_diag.data(), H);
    return kern::trsm_lower_rows(m, n, ws.K.data(), 1, m, H, n, true);
  }
  // H = Gᵀ Bᵀ, m x q: B is column-major q x n, i.e. Bᵀ row-major n x q.
  const int q = static_cast<int>(B_dense.rows());
  double* Gt = OaWorkspace::grow(ws.G, static_cast<size_t>(m) * n);
  fill_cross_rows(ws, m, nullptr, Gt);
  double* H = OaWorkspace::grow(ws.X, static_cast<size_t>(m) * q);
  std::fill(H, H + static_cast<size_t>(m) * q, 0.0);
  kern::gemm_sub(m, q, n, Gt, n, 1, B_dense.data(), q, H, q, /*add=*/true);
  return kern::trsm_lower_rows(m, q, ws.K.data(), 1, m, H, q, true);
}

IncrementalOa::IncrementalOa(const OaModel& model, Eigen::VectorXd b_diag, Eigen::MatrixXd B_dense)
    : model_(model), b_diag_(std::move(b_diag)), B_(std::move(B_dense)) {
  q_ = B_.size() == 0 ? model_.size() : static_cast<int>(B_.rows());
  reserve(256);
}

void IncrementalOa::reserve(int m) {
  if (L_.rows() >= m) return;
  const int cap = std::max<int>(m, 2 * L_.rows());
  Eigen::MatrixXd L(cap, cap);
  L.topLeftCorner(m_, m_) = L_.topLeftCorner(m_, m_);
  L_.swap(L);
  Y_.resize(static_cast<size_t>(cap) * q_);  // row-major, rows 0..m_-1 kept by resize
}

void IncrementalOa::clear() {
  m_ = 0;
  nodes_.clear();
  blocks_.clear();
  values_.clear();
}

void IncrementalOa::pop() {
  if (blocks_.empty()) return;
  m_ = blocks_.back();
  nodes_.resize(m_);
  blocks_.pop_back();
  values_.pop_back();
}

double IncrementalOa::push(double r0, double z0, double r1, double z1, bool include_end) {
  scratch_.clear();
  project_segment(model_.grid(), r0, z0, r1, z1, model_.instance().auv.sample_spacing_m(), include_end,
                  scratch_);
  return push_data(scratch_);
}

double IncrementalOa::push_data(const DataSet& b) {
  const int ma = m_, mb = static_cast<int>(b.size());
  const double before = value();
  blocks_.push_back(ma);
  if (mb == 0) {
    values_.push_back(before);
    return 0.0;
  }
  reserve(ma + mb);
  const long cap = L_.rows();
  auto grow = [](std::vector<double>& v, size_t n) {
    if (v.size() < n) v.resize(n);
    return v.data();
  };
  // W = L11⁻¹ K_ab (ma x mb, row-major) = L21ᵀ.
  double* W = grow(W_, static_cast<size_t>(ma) * mb);
  for (int i = 0; i < ma; ++i) {
    const int na = nodes_[i];
    const double sa = model_.node_sigma(na);
    for (int j = 0; j < mb; ++j) W[static_cast<long>(i) * mb + j] = sa * model_.node_sigma(b[j].node) * model_.rho_nodes(na, b[j].node);
  }
  if (ma > 0) kern::trsm_lower_rows(ma, mb, L_.data(), 1, cap, W, mb, false);
  // Schur complement S = K_bb − WᵀW (both triangles), factored S = RᵀR in place.
  double* S = grow(S_, static_cast<size_t>(mb) * mb);
  for (int i = 0; i < mb; ++i)
    for (int j = 0; j < mb; ++j)
      S[static_cast<long>(i) * mb + j] =
          model_.node_sigma(b[i].node) * model_.node_sigma(b[j].node) * model_.rho_nodes(b[i].node, b[j].node) +
          (i == j ? model_.noise_variance(b[i]) : 0.0);
  if (ma > 0) kern::gemm_sub(mb, mb, ma, W, 1, mb, W, mb, S, mb);
  if (!kern::cholesky_upper_rows(mb, S, mb)) {
    blocks_.pop_back();
    throw NotPositiveDefinite("Schur complement of Cov(d', d') (Eq. 5.15) is not positive definite");
  }
  for (int j = 0; j < ma; ++j)
    for (int i = 0; i < mb; ++i) L_(ma + i, j) = W[static_cast<long>(j) * mb + i];
  for (int j = 0; j < mb; ++j)
    for (int i = j; i < mb; ++i) L_(ma + i, ma + j) = S[static_cast<long>(j) * mb + i];
  // H_b = (G_b Bᵀ) rows for the new data, then Y_b = L22⁻¹ (H_b − L21 Y_a); the increment is ||Y_b||²_F.
  double* Yb = Y_.data() + static_cast<long>(ma) * q_;
  const int n = model_.size();
  if (B_.size() == 0) {
    for (int j = 0; j < mb; ++j) {
      const double sj = model_.node_sigma(b[j].node);
      double* row = Yb + static_cast<long>(j) * q_;
      for (int i = 0; i < n; ++i) row[i] = model_.sigma()[i] * b_diag_[i] * sj * model_.rho_svp_node(i, b[j].node);
    }
  } else {
    double* G = grow(H_, static_cast<size_t>(mb) * n);
    for (int j = 0; j < mb; ++j) {
      const double sj = model_.node_sigma(b[j].node);
      for (int i = 0; i < n; ++i) G[static_cast<long>(j) * n + i] = model_.sigma()[i] * sj * model_.rho_svp_node(i, b[j].node);
    }
    std::fill(Yb, Yb + static_cast<long>(mb) * q_, 0.0);
    kern::gemm_sub(mb, q_, n, G, n, 1, B_.data(), q_, Yb, q_, /*add=*/true);  // B col-major q x n = Bᵀ row-major
  }
  if (ma > 0) kern::gemm_sub(mb, q_, ma, W, 1, mb, Y_.data(), q_, Yb, q_);
  const double inc = kern::trsm_lower_rows(mb, q_, S, 1, mb, Yb, q_, true);
  for (int j = 0; j < mb; ++j) nodes_.push_back(b[j].node);
  m_ = ma + mb;
  values_.push_back(before + inc);
  return inc;
}

}  // namespace areabench::oa
