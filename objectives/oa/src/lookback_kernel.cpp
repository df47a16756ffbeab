#include "areabench/oa/lookback_kernel.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "areabench/errors.hpp"

namespace areabench::oa {

namespace {
double gauss(double d, double L) { return std::exp(-0.5 * (d / L) * (d / L)); }
}  // namespace

SegmentBlockSet::SegmentBlockSet(const OaModel& model, Eigen::VectorXd b_diag, double rho_cut)
    : model_(model), b_(std::move(b_diag)) {
  const auto& P = model_.instance().svp;
  // exp(-d²/2L²) < rho_cut  <=>  d > L·sqrt(2 ln(1/rho_cut)).
  const double k = std::sqrt(2.0 * std::log(1.0 / rho_cut));
  cut_r_m_ = P.Lr_m * k;
  cut_z_m_ = P.Lz_m * k;
  const OaGrid& g = model_.grid();
  const double deepest = (g.nz() - 1) * g.dz();
  for (int i = 0; i < model_.size(); ++i)
    if (model_.svp_depth(i) <= deepest + cut_z_m_) {
      cols_.push_back(i);
      col_r_.push_back(model_.svp_range(i));
    }
  rr_.resize(g.nr());
  for (int d = 0; d < g.nr(); ++d) rr_[d] = gauss(d * g.dr(), P.Lr_m);
  rz_.resize(g.nz());
  for (int d = 0; d < g.nz(); ++d) rz_[d] = gauss(d * g.dz(), P.Lz_m);
}

int SegmentBlockSet::add(double r0, double z0, double r1, double z1, bool include_end) {
  const OaGrid& g = model_.grid();
  scratch_.clear();
  project_segment(g, r0, z0, r1, z1, model_.instance().auv.sample_spacing_m(), include_end, scratch_);
  Block b;
  const int m = static_cast<int>(scratch_.size());
  double rmin = 1e300, rmax = -1e300;
  for (const Datum& d : scratch_) {
    b.ir.push_back(g.ir(d.node));
    b.iz.push_back(g.iz(d.node));
    b.sig.push_back(model_.node_sigma(d.node));
    rmin = std::min(rmin, g.range(d.node));
    rmax = std::max(rmax, g.range(d.node));
  }
  b.K.resize(m, m);
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < m; ++i)
      b.K(i, j) = b.sig[i] * b.sig[j] * rr_[std::abs(b.ir[i] - b.ir[j])] * rz_[std::abs(b.iz[i] - b.iz[j])];
  for (int i = 0; i < m; ++i) b.K(i, i) += model_.noise_variance(scratch_[i]);
  if (m > 0) {
    b.c0 = static_cast<int>(std::lower_bound(col_r_.begin(), col_r_.end(), rmin - cut_r_m_) - col_r_.begin());
    b.c1 = static_cast<int>(std::upper_bound(col_r_.begin(), col_r_.end(), rmax + cut_r_m_) - col_r_.begin());
  }
  b.H.resize(m, b.c1 - b.c0);
  for (int c = b.c0; c < b.c1; ++c) {
    const int i = cols_[c];
    const double s = model_.sigma()[i] * b_[i];
    for (int j = 0; j < m; ++j) b.H(j, c - b.c0) = s * b.sig[j] * model_.rho_svp_node(i, scratch_[j].node);
  }
  blocks_.push_back(std::move(b));
  return static_cast<int>(blocks_.size()) - 1;
}

BlockWindow::BlockWindow(const SegmentBlockSet& set) : set_(set) { reserve(128); }

void BlockWindow::reserve(int m) {
  if (L_.rows() >= m) return;
  const int cap = std::max<int>(m, 2 * static_cast<int>(L_.rows()));
  Eigen::MatrixXd L(cap, cap), Y(cap, set_.columns());
  L.topLeftCorner(m_, m_) = L_.topLeftCorner(m_, m_);
  Y.topRows(m_) = Y_.topRows(m_);
  L_.swap(L);
  Y_.swap(Y);
}

void BlockWindow::clear() {
  m_ = c0_ = c1_ = 0;
  ir_.clear();
  iz_.clear();
  sig_.clear();
  stack_.clear();
}

void BlockWindow::pop() {
  if (stack_.empty()) return;
  const Level& l = stack_.back();
  m_ = l.m;
  c0_ = l.c0;
  c1_ = l.c1;
  ir_.resize(m_);
  iz_.resize(m_);
  sig_.resize(m_);
  stack_.pop_back();
}

double BlockWindow::push(int id) {
  const SegmentBlockSet::Block& b = set_.blocks_[id];
  const int ma = m_, mb = static_cast<int>(b.ir.size());
  const double before = value();
  if (mb == 0) {
    stack_.push_back({m_, c0_, c1_, before});
    return 0.0;
  }
  reserve(ma + mb);
  // Column interval of the window after this push; columns newly brought in are exactly zero in
  // the rows already factored (they were below the cut for those blocks).
  const int n0 = ma > 0 ? std::min(c0_, b.c0) : b.c0, n1 = ma > 0 ? std::max(c1_, b.c1) : b.c1;
  if (ma > 0) {
    if (n0 < c0_) Y_.block(0, n0, ma, c0_ - n0).setZero();
    if (n1 > c1_) Y_.block(0, c1_, ma, n1 - c1_).setZero();
  }
  const int w = n1 - n0;
  // L21ᵀ = L11⁻¹ K_ab, stored in the upper-right corner as scratch.
  auto L21t = L_.block(0, ma, ma, mb);
  for (int j = 0; j < mb; ++j)
    for (int i = 0; i < ma; ++i)
      L21t(i, j) = sig_[i] * b.sig[j] * set_.rr_[std::abs(ir_[i] - b.ir[j])] * set_.rz_[std::abs(iz_[i] - b.iz[j])];
  if (ma > 0) L_.topLeftCorner(ma, ma).triangularView<Eigen::Lower>().solveInPlace(L21t);
  auto S = L_.block(ma, ma, mb, mb);
  S.triangularView<Eigen::Lower>() = b.K.triangularView<Eigen::Lower>();
  if (ma > 0) S.triangularView<Eigen::Lower>() -= L21t.transpose() * L21t;
  {
    Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(S);
    if (llt.info() != Eigen::Success)
      throw NotPositiveDefinite("Schur complement of Cov(d', d') (Eq. 5.15) is not positive definite");
  }
  L_.block(ma, 0, mb, ma) = L21t.transpose();
  auto Yb = Y_.block(ma, n0, mb, w);
  Yb.setZero();
  Yb.middleCols(b.c0 - n0, b.c1 - b.c0) = b.H;
  if (ma > 0) Yb.noalias() -= L_.block(ma, 0, mb, ma) * Y_.block(0, n0, ma, w);
  L_.block(ma, ma, mb, mb).triangularView<Eigen::Lower>().solveInPlace(Yb);
  const double inc = Yb.squaredNorm();
  stack_.push_back({m_, c0_, c1_, before + inc});
  for (int j = 0; j < mb; ++j) {
    ir_.push_back(b.ir[j]);
    iz_.push_back(b.iz[j]);
    sig_.push_back(b.sig[j]);
  }
  m_ = ma + mb;
  c0_ = n0;
  c1_ = n1;
  return inc;
}

}  // namespace areabench::oa
