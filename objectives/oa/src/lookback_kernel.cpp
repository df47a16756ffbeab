#include "areabench/oa/lookback_kernel.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>

#include "areabench/errors.hpp"
#include "areabench/oa/correlation.hpp"
#include "areabench/parallel.hpp"

#include "dense_kernels.hpp"

namespace areabench::oa {

namespace {
double gauss(double d, double L) { return prior_correlation_1d(d, L); }  // Eq. 5.16, one axis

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
  blocks_.push_back(make_block(r0, z0, r1, z1, include_end, scratch_));
  return static_cast<int>(blocks_.size()) - 1;
}

bool SegmentBlockSet::add_all(const std::vector<SegmentSpec>& segs, int threads, const std::function<bool()>& stop) {
  const size_t base = blocks_.size();
  std::vector<Block> made(segs.size());
  std::atomic<bool> stopped{false};
  parallel_jobs(
      static_cast<int>(segs.size()), threads, [] { return DataSet{}; },
      [&](DataSet& scratch, int job) {
        if (stopped) return;
        if (stop && stop()) {
          stopped = true;
          return;
        }
        const SegmentSpec& s = segs[job];
        made[job] = make_block(s.r0, s.z0, s.r1, s.z1, s.include_end, scratch);
      });
  if (stopped) return false;
  blocks_.reserve(base + made.size());
  for (Block& b : made) blocks_.push_back(std::move(b));
  return true;
}

SegmentBlockSet::Block SegmentBlockSet::make_block(double r0, double z0, double r1, double z1, bool include_end,
                                                   DataSet& scratch) const {
  const OaGrid& g = model_.grid();
  scratch.clear();
  project_segment(g, r0, z0, r1, z1, model_.instance().auv.sample_spacing_m(), include_end, scratch);
  Block b;
  const int m = static_cast<int>(scratch.size());
  double rmin = 1e300, rmax = -1e300;
  for (const Datum& d : scratch) {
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
  for (int i = 0; i < m; ++i) b.K(i, i) += model_.noise_variance(scratch[i]);
  if (m > 0) {
    b.c0 = static_cast<int>(std::lower_bound(col_r_.begin(), col_r_.end(), rmin - cut_r_m_) - col_r_.begin());
    b.c1 = static_cast<int>(std::upper_bound(col_r_.begin(), col_r_.end(), rmax + cut_r_m_) - col_r_.begin());
  }
  b.H.resize(m, b.c1 - b.c0);
  for (int c = b.c0; c < b.c1; ++c) {
    const int i = cols_[c];
    const double s = model_.sigma()[i] * b_[i];
    for (int j = 0; j < m; ++j) b.H(j, c - b.c0) = s * b.sig[j] * model_.rho_svp_node(i, scratch[j].node);
  }
  return b;
}

BlockWindow::BlockWindow(const SegmentBlockSet& set) : set_(set) { reserve(128); }

void BlockWindow::reserve(int m) {
  if (L_.rows() >= m) return;
  const int cap = std::max<int>(m, 2 * static_cast<int>(L_.rows()));
  Eigen::MatrixXd L(cap, cap);
  RowMatrix Y(cap, set_.columns());
  L.topLeftCorner(m_, m_) = L_.topLeftCorner(m_, m_);
  Y.topRows(m_) = Y_.topRows(m_);
  L_.swap(L);
  Y_.swap(Y);
}

void BlockWindow::clear() {
  kids_.active = false;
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
  if (kids_.active) {
    if (depth() < kids_.depth0) throw std::logic_error("BlockWindow: pop below begin_children");
    --kids_.level;
  }
}

double BlockWindow::push(int id) {
  const SegmentBlockSet::Block& b = set_.blocks_[id];
  stack_block_ = id;
  const int ma = m_, mb = static_cast<int>(b.ir.size());
  const double before = value();
  if (mb == 0) {
    stack_.push_back({m_, c0_, c1_, before});
    if (kids_.active) kids_push(ma, 0, c0_, c1_);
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
  // Yb -= L21 Y_a, then Yb <- L22⁻¹ Yb; the increment is ||Yb||²_F.
  const long cap = L_.rows();
  const long ldy = Y_.cols();
  if (ma > 0) kern::gemm_sub(mb, w, ma, L_.data() + ma * cap, cap, 1, Y_.data() + n0, ldy, Yb.data(), ldy);
  const double inc = kern::trsm_lower_rows(mb, w, L_.data() + ma * cap + ma, 1, cap, Yb.data(), ldy, true);
  stack_.push_back({m_, c0_, c1_, before + inc});
  for (int j = 0; j < mb; ++j) {
    ir_.push_back(b.ir[j]);
    iz_.push_back(b.iz[j]);
    sig_.push_back(b.sig[j]);
  }
  m_ = ma + mb;
  c0_ = n0;
  c1_ = n1;
  if (kids_.active) kids_push(ma, mb, n0, n1);
  return inc;
}

void BlockWindow::child_gains(const int* ids, int count, double* gains) {
  const int ma = m_;
  int rows = 0, n0 = ma > 0 ? c0_ : set_.columns(), n1 = ma > 0 ? c1_ : 0, mb_max = 0;
  for (int c = 0; c < count; ++c) {
    const auto& b = set_.blocks_[ids[c]];
    const int mb = static_cast<int>(b.ir.size());
    rows += mb;
    mb_max = std::max(mb_max, mb);
    if (mb > 0) n0 = std::min(n0, b.c0), n1 = std::max(n1, b.c1);
  }
  if (rows == 0 || n1 <= n0) {
    for (int c = 0; c < count; ++c) gains[c] = 0.0;
    return;
  }
  if (ma > 0) {
    if (n0 < c0_) Y_.block(0, n0, ma, c0_ - n0).setZero();
    if (n1 > c1_) Y_.block(0, c1_, ma, n1 - c1_).setZero();
  }
  const int w = n1 - n0;
  // Scratch that only grows (no allocation once warm). A = L11⁻¹ K_aB for all children at once
  // (ma x rows, row-major); M = H_B - Aᵀ Y_a (rows x w, row-major); S = K_b - A_bᵀ A_b.
  auto grow = [](std::vector<double>& v, size_t n) {
    if (v.size() < n) v.resize(n);
    return v.data();
  };
  double* A = grow(A_, static_cast<size_t>(ma) * rows);
  double* M = grow(M_, static_cast<size_t>(rows) * w);
  double* S = grow(S_, static_cast<size_t>(mb_max) * mb_max);
  std::fill(M, M + static_cast<size_t>(rows) * w, 0.0);
  int r0 = 0;
  for (int c = 0; c < count; ++c) {
    const auto& b = set_.blocks_[ids[c]];
    const int mb = static_cast<int>(b.ir.size());
    for (int i = 0; i < ma; ++i) {
      double* ai = A + static_cast<long>(i) * rows + r0;
      const double si = sig_[i];
      const int ri = ir_[i], zi = iz_[i];
      for (int j = 0; j < mb; ++j)
        ai[j] = si * b.sig[j] * set_.rr_[std::abs(ri - b.ir[j])] * set_.rz_[std::abs(zi - b.iz[j])];
    }
    for (int j = 0; j < mb; ++j)
      for (int k = b.c0; k < b.c1; ++k) M[static_cast<long>(r0 + j) * w + (k - n0)] = b.H(j, k - b.c0);
    r0 += mb;
  }
  if (ma > 0) {
    const long cap = L_.rows();
    kern::trsm_lower_rows(ma, rows, L_.data(), 1, cap, A, rows, false);
    kern::gemm_sub(rows, w, ma, A, 1, rows, Y_.data() + n0, Y_.cols(), M, w);
  }
  r0 = 0;
  for (int c = 0; c < count; ++c) {
    const auto& b = set_.blocks_[ids[c]];
    const int mb = static_cast<int>(b.ir.size());
    if (mb == 0) {
      gains[c] = 0.0;
      continue;
    }
    // S = K_b - A_bᵀ A_b (symmetric, both triangles formed), factored as RᵀR in place.
    for (int j = 0; j < mb; ++j)
      for (int i = 0; i < mb; ++i) S[static_cast<long>(j) * mb + i] = b.K(i, j);
    if (ma > 0) kern::gemm_sub(mb, mb, ma, A + r0, 1, rows, A + r0, rows, S, mb);
    if (!kern::cholesky_upper_rows(mb, S, mb))
      throw NotPositiveDefinite("Schur complement of Cov(d', d') (Eq. 5.15) is not positive definite");
    gains[c] = kern::trsm_lower_rows(mb, w, S, 1, mb, M + static_cast<long>(r0) * w, w, true);
    r0 += mb;
  }
}

void BlockWindow::begin_children(const int* ids, int count, int col_lo, int col_hi) {
  Kids& k = kids_;
  k.active = false;
  k.ids.assign(ids, ids + count);
  k.row0.resize(count + 1);
  k.s_off.resize(count + 1);
  int rows = 0, soff = 0;
  int n0 = col_lo, n1 = col_hi;
  if (m_ > 0) n0 = std::min(n0, c0_), n1 = std::max(n1, c1_);
  for (int c = 0; c < count; ++c) {
    const auto& b = set_.blocks_[ids[c]];
    const int mb = static_cast<int>(b.ir.size());
    k.row0[c] = rows;
    k.s_off[c] = soff;
    rows += mb;
    soff += mb * mb;
    if (mb > 0) n0 = std::min(n0, b.c0), n1 = std::max(n1, b.c1);
  }
  k.row0[count] = rows;
  k.s_off[count] = soff;
  n0 = std::max(0, n0);
  n1 = std::min(set_.columns(), std::max(n1, n0));
  k.rows = rows;
  k.n0 = n0;
  k.n1 = n1;
  k.depth0 = depth();
  const int w = n1 - n0, ma = m_;
  if (ma > 0) {
    if (n0 < c0_) Y_.block(0, n0, ma, c0_ - n0).setZero();
    if (n1 > c1_) Y_.block(0, c1_, ma, n1 - c1_).setZero();
  }
  // Level 0: A = L⁻¹ K_{stack,B}, M = H_B − Aᵀ Y, S_c = K_c − A_cᵀ A_c.
  if (k.A.size() < static_cast<size_t>(std::max(ma, 1)) * rows) k.A.resize(static_cast<size_t>(std::max(ma, 64)) * rows);
  k.level = 0;
  if (k.M.empty()) k.M.resize(1), k.S.resize(1), k.pend.resize(1);
  k.pend[0] = {};
  k.M[0].assign(static_cast<size_t>(rows) * w, 0.0);  // assign keeps the capacity
  k.S[0].assign(soff, 0.0);
  double* M = k.M[0].data();
  double* S = k.S[0].data();
  for (int c = 0; c < count; ++c) {
    const auto& b = set_.blocks_[ids[c]];
    const int mb = static_cast<int>(b.ir.size()), r0 = k.row0[c];
    for (int i = 0; i < ma; ++i) {
      double* ai = k.A.data() + static_cast<long>(i) * rows + r0;
      for (int j = 0; j < mb; ++j)
        ai[j] = sig_[i] * b.sig[j] * set_.rr_[std::abs(ir_[i] - b.ir[j])] * set_.rz_[std::abs(iz_[i] - b.iz[j])];
    }
    for (int j = 0; j < mb; ++j)
      for (int q = b.c0; q < b.c1; ++q) M[static_cast<long>(r0 + j) * w + (q - n0)] = b.H(j, q - b.c0);
    double* Sc = S + k.s_off[c];
    for (int j = 0; j < mb; ++j)
      for (int i = 0; i < mb; ++i) Sc[static_cast<long>(j) * mb + i] = b.K(i, j);
  }
  if (ma > 0) {
    const long cap = L_.rows();
    kern::trsm_lower_rows(ma, rows, L_.data(), 1, cap, k.A.data(), rows, false);
    kern::gemm_sub(rows, w, ma, k.A.data(), 1, rows, Y_.data() + n0, Y_.cols(), M, w);
    for (int c = 0; c < count; ++c) {
      const int mb = k.row0[c + 1] - k.row0[c], r0 = k.row0[c];
      if (mb > 0) kern::gemm_sub(mb, mb, ma, k.A.data() + r0, 1, rows, k.A.data() + r0, rows, S + k.s_off[c], mb);
    }
  }
  k.active = true;
}

void BlockWindow::kids_push(int ma, int mb, int pn0, int pn1) {
  Kids& k = kids_;
  const int rows = k.rows;
  const int l = ++k.level;
  if (static_cast<int>(k.M.size()) <= l) k.M.resize(l + 1), k.S.resize(l + 1), k.pend.resize(l + 1);
  if (k.pend[l - 1].mb > 0) kids_materialize(l - 1);
  k.S[l].assign(k.S[l - 1].begin(), k.S[l - 1].end());
  k.pend[l] = {};
  if (mb == 0) {
    k.M[l].assign(k.M[l - 1].begin(), k.M[l - 1].end());
    return;
  }
  if (k.A.size() < static_cast<size_t>(ma + mb) * rows) k.A.resize(static_cast<size_t>(2 * (ma + mb)) * rows);
  const SegmentBlockSet::Block& b = set_.blocks_[stack_block_];
  // A rows of the new block: L22⁻¹ (K_bB − L21 A_a).
  double* Ab = k.A.data() + static_cast<long>(ma) * rows;
  for (int c = 0; c < static_cast<int>(k.ids.size()); ++c) {
    const auto& cb = set_.blocks_[k.ids[c]];
    const int r0 = k.row0[c], mc = k.row0[c + 1] - r0;
    for (int i = 0; i < mb; ++i) {
      double* ai = Ab + static_cast<long>(i) * rows + r0;
      for (int j = 0; j < mc; ++j)
        ai[j] = b.sig[i] * cb.sig[j] * set_.rr_[std::abs(b.ir[i] - cb.ir[j])] * set_.rz_[std::abs(b.iz[i] - cb.iz[j])];
    }
  }
  const long cap = L_.rows();
  if (ma > 0) kern::gemm_sub(mb, rows, ma, L_.data() + ma, 1, cap, k.A.data(), rows, Ab, rows);
  kern::trsm_lower_rows(mb, rows, L_.data() + ma + ma * cap, 1, cap, Ab, rows, false);
  // M_l = M_{l-1} − A_bᵀ Y_b on the columns where Y_b can be non-zero (the stack's interval after
  // the push) is left pending: a leaf step applies it per child, a further push materialises it
  // (this saves copying M at the deepest level, where most pushes are).
  k.pend[l] = {ma, mb, std::max(k.n0, pn0), std::min(k.n1, pn1)};
  double* S = k.S[l].data();
  for (int c = 0; c < static_cast<int>(k.ids.size()); ++c) {
    const int r0 = k.row0[c], mc = k.row0[c + 1] - r0;
    if (mc > 0) kern::gemm_sub(mc, mc, mb, Ab + r0, 1, rows, Ab + r0, rows, S + k.s_off[c], mc);
  }
}

void BlockWindow::kids_materialize(int l) {
  Kids& k = kids_;
  const Kids::Pending p = k.pend[l];
  const int rows = k.rows, w = k.n1 - k.n0;
  k.M[l].assign(k.M[l - 1].begin(), k.M[l - 1].end());
  if (p.q1 > p.q0)
    kern::gemm_sub(rows, p.q1 - p.q0, p.mb, k.A.data() + static_cast<long>(p.ma) * rows, 1, rows,
                   Y_.data() + static_cast<long>(p.ma) * Y_.cols() + p.q0, Y_.cols(), k.M[l].data() + (p.q0 - k.n0), w);
  k.pend[l] = {};
}

void BlockWindow::leaf_gains(double* gains) {
  Kids& k = kids_;
  if (!k.active) throw std::logic_error("BlockWindow::leaf_gains without begin_children");
  const int w = k.n1 - k.n0;
  const int l = k.level;
  const Kids::Pending p = l > 0 ? k.pend[l] : Kids::Pending{};
  const double* M = p.mb > 0 ? k.M[l - 1].data() : k.M[l].data();
  const double* S = k.S[l].data();
  for (int c = 0; c < static_cast<int>(k.ids.size()); ++c) {
    const int r0 = k.row0[c], mc = k.row0[c + 1] - r0;
    if (mc == 0 || w == 0) {
      gains[c] = 0.0;
      continue;
    }
    leaf_S_.assign(S + k.s_off[c], S + k.s_off[c] + static_cast<long>(mc) * mc);
    if (!kern::cholesky_upper_rows(mc, leaf_S_.data(), mc))
      throw NotPositiveDefinite("Schur complement of Cov(d', d') (Eq. 5.15) is not positive definite");
    leaf_M_.assign(M + static_cast<long>(r0) * w, M + static_cast<long>(r0 + mc) * w);
    if (p.mb > 0 && p.q1 > p.q0)  // the pending top level, for this child's rows only
      kern::gemm_sub(mc, p.q1 - p.q0, p.mb, k.A.data() + static_cast<long>(p.ma) * k.rows + r0, 1, k.rows,
                     Y_.data() + static_cast<long>(p.ma) * Y_.cols() + p.q0, Y_.cols(), leaf_M_.data() + (p.q0 - k.n0), w);
    gains[c] = kern::trsm_lower_rows(mc, w, leaf_S_.data(), 1, mc, leaf_M_.data(), w, true);
  }
}

}  // namespace areabench::oa
