#include "areabench/oa/oa.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_map>

#include "areabench/errors.hpp"
#include "areabench/oa/correlation.hpp"

namespace areabench::oa {

namespace {
double gauss(double d, double L) { return prior_correlation_1d(d, L); }  // Eq. 5.16, one axis
}  // namespace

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
// Appends a sample, merging counts with the last few nodes first (consecutive samples mostly hit
// the same node), else a hash lookup.
struct Accumulator {
  DataSet& out;
  std::unordered_map<int, int> where;
  explicit Accumulator(DataSet& o) : out(o) {
    for (int i = 0; i < static_cast<int>(out.size()); ++i) where[out[i].node] = i;
  }
  void add(int node) {
    if (!out.empty() && out.back().node == node) {
      out.back().count += 1;
      return;
    }
    auto it = where.find(node);
    if (it != where.end()) {
      out[it->second].count += 1;
      return;
    }
    where[node] = static_cast<int>(out.size());
    out.push_back({node, 1.0});
  }
};
}  // namespace

void project_segment(const OaGrid& g, double r0, double z0, double r1, double z1, double spacing_m,
                     bool include_end, DataSet& out) {
  Accumulator acc(out);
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
  const double dr = inst.graph.stage_spacing_m, h = inst.auv.sample_spacing_m();
  const int N = static_cast<int>(depths_m.size()) - 1;
  for (int k = 0; k < N; ++k)
    project_segment(g, k * dr, depths_m[k], (k + 1) * dr, depths_m[k + 1], h, k == N - 1, out);
  return out;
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

namespace {
// Y = L⁻¹ Gᵀ where K = L Lᵀ; returns Y (m x n).
Eigen::MatrixXd whitened(const OaModel& M, const DataSet& d, Eigen::MatrixXd* Lout = nullptr) {
  Eigen::MatrixXd K = M.data_cov(d);
  checked_cholesky(K, "Cov(d', d') (Eq. 5.15)");
  Eigen::MatrixXd Y = M.cross_cov(d).transpose();
  K.triangularView<Eigen::Lower>().solveInPlace(Y);
  if (Lout) *Lout = std::move(K);
  return Y;
}
}  // namespace

Eigen::VectorXd OaModel::ur_diagonal(const DataSet& d) const {
  if (d.empty()) return Eigen::VectorXd::Zero(size());
  return whitened(*this, d).colwise().squaredNorm().transpose();
}

Eigen::MatrixXd OaModel::ur(const DataSet& d) const {
  if (d.empty()) return Eigen::MatrixXd::Zero(size(), size());
  Eigen::MatrixXd Y = whitened(*this, d);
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
  Eigen::MatrixXd K = data_cov(d);
  checked_cholesky(K, "Cov(d', d') (Eq. 5.15)");
  Eigen::MatrixXd H;  // (G Bᵀ)ᵀ, m x q
  if (B_dense.size() == 0) {
    H = (cross_cov(d).array().colwise() * b_diag.array()).matrix().transpose();
  } else {
    H = cross_cov(d).transpose() * B_dense.transpose();
  }
  K.triangularView<Eigen::Lower>().solveInPlace(H);
  return H.squaredNorm();
}

IncrementalOa::IncrementalOa(const OaModel& model, Eigen::VectorXd b_diag, Eigen::MatrixXd B_dense)
    : model_(model), b_diag_(std::move(b_diag)), B_(std::move(B_dense)) {
  q_ = B_.size() == 0 ? model_.size() : static_cast<int>(B_.rows());
  reserve(256);
}

void IncrementalOa::reserve(int m) {
  if (L_.rows() >= m) return;
  const int cap = std::max<int>(m, 2 * L_.rows());
  Eigen::MatrixXd L(cap, cap), Y(cap, q_);
  L.topLeftCorner(m_, m_) = L_.topLeftCorner(m_, m_);
  Y.topRows(m_) = Y_.topRows(m_);
  L_.swap(L);
  Y_.swap(Y);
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
  // Cross block K_ab (ma x mb) -> L21ᵀ = L11⁻¹ K_ab.
  auto L21t = L_.block(0, ma, ma, mb);  // upper-right storage used as scratch for L21ᵀ
  for (int j = 0; j < mb; ++j) {
    const int nb = b[j].node;
    const double sb = model_.node_sigma(nb);
    for (int i = 0; i < ma; ++i) L21t(i, j) = model_.node_sigma(nodes_[i]) * sb * model_.rho_nodes(nodes_[i], nb);
  }
  if (ma > 0) L_.topLeftCorner(ma, ma).triangularView<Eigen::Lower>().solveInPlace(L21t);
  auto S = L_.block(ma, ma, mb, mb);
  for (int j = 0; j < mb; ++j)
    for (int i = j; i < mb; ++i)
      S(i, j) = model_.node_sigma(b[i].node) * model_.node_sigma(b[j].node) * model_.rho_nodes(b[i].node, b[j].node);
  for (int i = 0; i < mb; ++i) S(i, i) += model_.noise_variance(b[i]);
  if (ma > 0) S.triangularView<Eigen::Lower>() -= L21t.transpose() * L21t;
  {
    Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(S);
    if (llt.info() != Eigen::Success) {
      blocks_.pop_back();
      throw NotPositiveDefinite("Schur complement of Cov(d', d') (Eq. 5.15) is not positive definite");
    }
  }
  L_.block(ma, 0, mb, ma) = L21t.transpose();
  // H_b = (G_b Bᵀ) rows for the new data, then Y_b = L22⁻¹ (H_b - L21 Y_a).
  auto Yb = Y_.block(ma, 0, mb, q_);
  if (B_.size() == 0) {
    const int n = model_.size();
    for (int i = 0; i < n; ++i) {
      const double s = model_.sigma()[i] * b_diag_[i];
      for (int j = 0; j < mb; ++j) Yb(j, i) = s * model_.node_sigma(b[j].node) * model_.rho_svp_node(i, b[j].node);
    }
  } else {
    H_.resize(model_.size(), mb);
    for (int j = 0; j < mb; ++j)
      for (int i = 0; i < model_.size(); ++i)
        H_(i, j) = model_.sigma()[i] * model_.node_sigma(b[j].node) * model_.rho_svp_node(i, b[j].node);
    Yb.noalias() = H_.transpose() * B_.transpose();
  }
  if (ma > 0) Yb.noalias() -= L_.block(ma, 0, mb, ma) * Y_.topRows(ma);
  L_.block(ma, ma, mb, mb).triangularView<Eigen::Lower>().solveInPlace(Yb);
  for (int j = 0; j < mb; ++j) nodes_.push_back(b[j].node);
  m_ = ma + mb;
  const double inc = Yb.squaredNorm();
  values_.push_back(before + inc);
  return inc;
}

}  // namespace areabench::oa
