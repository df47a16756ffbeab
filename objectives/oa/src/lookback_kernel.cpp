#include "areabench/oa/lookback_kernel.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "areabench/errors.hpp"
#include "areabench/oa/correlation.hpp"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define AREABENCH_HAVE_AVX2_KERNEL 1
#endif

namespace areabench::oa {

namespace {
double gauss(double d, double L) { return prior_correlation_1d(d, L); }  // Eq. 5.16, one axis

// Hand-written AVX2/FMA kernels for the two hot loops of child_gains, selected at run time (the
// build targets baseline x86-64, where Eigen uses SSE2 only). Raw pointers, no Eigen inside, so
// no Eigen template is compiled twice with different instruction sets.
#ifdef AREABENCH_HAVE_AVX2_KERNEL

// C (rows x w, row-major, ldc) -= Aᵀ·B with A k x rows column-major (lda), B k x w row-major (ldb).
__attribute__((target("avx2,fma"))) void gemm_atb_sub_avx2(int rows, int w, int k, const double* A, long lda,
                                                          const double* B, int ldb, double* C, int ldc) {
  int r = 0;
  for (; r + 4 <= rows; r += 4) {
    const double *a0 = A + (r + 0) * lda, *a1 = A + (r + 1) * lda, *a2 = A + (r + 2) * lda, *a3 = A + (r + 3) * lda;
    double *c0 = C + (r + 0) * ldc, *c1 = C + (r + 1) * ldc, *c2 = C + (r + 2) * ldc, *c3 = C + (r + 3) * ldc;
    int c = 0;
    for (; c + 8 <= w; c += 8) {
      __m256d x00 = _mm256_loadu_pd(c0 + c), x01 = _mm256_loadu_pd(c0 + c + 4);
      __m256d x10 = _mm256_loadu_pd(c1 + c), x11 = _mm256_loadu_pd(c1 + c + 4);
      __m256d x20 = _mm256_loadu_pd(c2 + c), x21 = _mm256_loadu_pd(c2 + c + 4);
      __m256d x30 = _mm256_loadu_pd(c3 + c), x31 = _mm256_loadu_pd(c3 + c + 4);
      for (int i = 0; i < k; ++i) {
        const double* b = B + static_cast<long>(i) * ldb + c;
        const __m256d b0 = _mm256_loadu_pd(b), b1 = _mm256_loadu_pd(b + 4);
        __m256d a = _mm256_broadcast_sd(a0 + i);
        x00 = _mm256_fnmadd_pd(a, b0, x00);
        x01 = _mm256_fnmadd_pd(a, b1, x01);
        a = _mm256_broadcast_sd(a1 + i);
        x10 = _mm256_fnmadd_pd(a, b0, x10);
        x11 = _mm256_fnmadd_pd(a, b1, x11);
        a = _mm256_broadcast_sd(a2 + i);
        x20 = _mm256_fnmadd_pd(a, b0, x20);
        x21 = _mm256_fnmadd_pd(a, b1, x21);
        a = _mm256_broadcast_sd(a3 + i);
        x30 = _mm256_fnmadd_pd(a, b0, x30);
        x31 = _mm256_fnmadd_pd(a, b1, x31);
      }
      _mm256_storeu_pd(c0 + c, x00);
      _mm256_storeu_pd(c0 + c + 4, x01);
      _mm256_storeu_pd(c1 + c, x10);
      _mm256_storeu_pd(c1 + c + 4, x11);
      _mm256_storeu_pd(c2 + c, x20);
      _mm256_storeu_pd(c2 + c + 4, x21);
      _mm256_storeu_pd(c3 + c, x30);
      _mm256_storeu_pd(c3 + c + 4, x31);
    }
    for (; c < w; ++c) {
      double s0 = c0[c], s1 = c1[c], s2 = c2[c], s3 = c3[c];
      for (int i = 0; i < k; ++i) {
        const double b = B[static_cast<long>(i) * ldb + c];
        s0 -= a0[i] * b;
        s1 -= a1[i] * b;
        s2 -= a2[i] * b;
        s3 -= a3[i] * b;
      }
      c0[c] = s0, c1[c] = s1, c2[c] = s2, c3[c] = s3;
    }
  }
  for (; r < rows; ++r) {
    const double* a0 = A + r * lda;
    double* c0 = C + r * ldc;
    int c = 0;
    for (; c + 4 <= w; c += 4) {
      __m256d x = _mm256_loadu_pd(c0 + c);
      for (int i = 0; i < k; ++i)
        x = _mm256_fnmadd_pd(_mm256_broadcast_sd(a0 + i), _mm256_loadu_pd(B + static_cast<long>(i) * ldb + c), x);
      _mm256_storeu_pd(c0 + c, x);
    }
    for (; c < w; ++c) {
      double s0 = c0[c];
      for (int i = 0; i < k; ++i) s0 -= a0[i] * B[static_cast<long>(i) * ldb + c];
      c0[c] = s0;
    }
  }
}

// X (m x w, row-major, ldx) <- L⁻¹ X for L lower triangular (column-major, ldl); returns ||X||²_F.
__attribute__((target("avx2,fma"))) double trsm_rows_norm_avx2(int m, int w, const double* L, int ldl, double* X,
                                                              int ldx) {
  __m256d acc = _mm256_setzero_pd();
  double tail = 0;
  for (int j = 0; j < m; ++j) {
    double* xj = X + static_cast<long>(j) * ldx;
    const double inv = 1.0 / L[j + static_cast<long>(j) * ldl];
    const __m256d vinv = _mm256_set1_pd(inv);
    int c = 0;
    for (; c + 4 <= w; c += 4) {
      __m256d x = _mm256_loadu_pd(xj + c);
      for (int k = 0; k < j; ++k)
        x = _mm256_fnmadd_pd(_mm256_set1_pd(L[j + static_cast<long>(k) * ldl]),
                             _mm256_loadu_pd(X + static_cast<long>(k) * ldx + c), x);
      x = _mm256_mul_pd(x, vinv);
      _mm256_storeu_pd(xj + c, x);
      acc = _mm256_fmadd_pd(x, x, acc);
    }
    for (; c < w; ++c) {
      double x = xj[c];
      for (int k = 0; k < j; ++k) x -= L[j + static_cast<long>(k) * ldl] * X[static_cast<long>(k) * ldx + c];
      x *= inv;
      xj[c] = x;
      tail += x * x;
    }
  }
  alignas(32) double v[4];
  _mm256_store_pd(v, acc);
  return (v[0] + v[1]) + (v[2] + v[3]) + tail;
}

bool have_avx2() {
  static const bool ok = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return ok;
}
#endif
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
  Eigen::MatrixXd L(cap, cap);
  RowMatrix Y(cap, set_.columns());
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
  double inc;
#ifdef AREABENCH_HAVE_AVX2_KERNEL
  if (have_avx2()) {
    const long cap = L_.rows();
    const int ldy = static_cast<int>(Y_.cols());
    if (ma > 0) gemm_atb_sub_avx2(mb, w, ma, L_.data() + ma * cap, cap, Y_.data() + n0, ldy, Yb.data(), ldy);
    inc = trsm_rows_norm_avx2(mb, w, L_.data() + ma * cap + ma, static_cast<int>(cap), Yb.data(), ldy);
  } else
#endif
  {
    if (ma > 0) Yb.noalias() -= L_.block(ma, 0, mb, ma) * Y_.block(0, n0, ma, w);
    L_.block(ma, ma, mb, mb).triangularView<Eigen::Lower>().solveInPlace(Yb);
    inc = Yb.squaredNorm();
  }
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

void BlockWindow::child_gains(const int* ids, int count, double* gains) {
  const int ma = m_;
  int rows = 0, n0 = ma > 0 ? c0_ : set_.columns(), n1 = ma > 0 ? c1_ : 0;
  for (int c = 0; c < count; ++c) {
    const auto& b = set_.blocks_[ids[c]];
    rows += static_cast<int>(b.ir.size());
    if (!b.ir.empty()) n0 = std::min(n0, b.c0), n1 = std::max(n1, b.c1);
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
  // A = L11⁻¹ K_aB for all children at once (ma x rows); M = H_B - Aᵀ Y_a (rows x w).
  A_.resize(ma, rows);
  M_.setZero(rows, w);
  int r0 = 0;
  for (int c = 0; c < count; ++c) {
    const auto& b = set_.blocks_[ids[c]];
    const int mb = static_cast<int>(b.ir.size());
    for (int j = 0; j < mb; ++j)
      for (int i = 0; i < ma; ++i)
        A_(i, r0 + j) = sig_[i] * b.sig[j] * set_.rr_[std::abs(ir_[i] - b.ir[j])] * set_.rz_[std::abs(iz_[i] - b.iz[j])];
    if (mb > 0) M_.block(r0, b.c0 - n0, mb, b.c1 - b.c0) = b.H;
    r0 += mb;
  }
  if (ma > 0) {
    L_.topLeftCorner(ma, ma).triangularView<Eigen::Lower>().solveInPlace(A_);
#ifdef AREABENCH_HAVE_AVX2_KERNEL
    if (have_avx2()) {
      gemm_atb_sub_avx2(rows, w, ma, A_.data(), ma, Y_.data() + n0, static_cast<int>(Y_.cols()), M_.data(),
                        static_cast<int>(M_.cols()));
    } else
#endif
    {
      M_.noalias() -= A_.transpose() * Y_.block(0, n0, ma, w);
    }
  }
  r0 = 0;
  for (int c = 0; c < count; ++c) {
    const auto& b = set_.blocks_[ids[c]];
    const int mb = static_cast<int>(b.ir.size());
    if (mb == 0) {
      gains[c] = 0.0;
      continue;
    }
    S_ = b.K;
    if (ma > 0) S_.triangularView<Eigen::Lower>() -= A_.middleCols(r0, mb).transpose() * A_.middleCols(r0, mb);
    Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(S_);
    if (llt.info() != Eigen::Success)
      throw NotPositiveDefinite("Schur complement of Cov(d', d') (Eq. 5.15) is not positive definite");
#ifdef AREABENCH_HAVE_AVX2_KERNEL
    if (have_avx2()) {
      gains[c] = trsm_rows_norm_avx2(mb, w, S_.data(), mb, M_.data() + static_cast<long>(r0) * M_.cols(),
                                     static_cast<int>(M_.cols()));
      r0 += mb;
      continue;
    }
#endif
    auto Mb = M_.middleRows(r0, mb);
    S_.triangularView<Eigen::Lower>().solveInPlace(Mb);
    gains[c] = Mb.squaredNorm();
    r0 += mb;
  }
}

}  // namespace areabench::oa
