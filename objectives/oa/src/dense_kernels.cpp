#include "dense_kernels.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define AREABENCH_HAVE_AVX2_KERNEL 1
#endif

namespace areabench::oa::kern {

namespace {

// AREABENCH_KERNEL=portable|avx2 caps the instruction set (read once), for same-run comparisons.
bool kernel_capped(const char* at) {
  const char* e = std::getenv("AREABENCH_KERNEL");
  if (!e) return false;
  if (std::strcmp(at, "avx2") == 0) return std::strcmp(e, "avx2") == 0 || std::strcmp(e, "portable") == 0;
  return std::strcmp(e, "portable") == 0;
}

constexpr int kTrsmBlock = 32;  // rows per diagonal block of the triangular solve
constexpr int kCholBlock = 64;  // rows per panel of the Cholesky factorization
constexpr int kDepth = 256;     // inner-dimension chunk of gemm_sub (keeps the B strip in L1/L2)

template <bool Add>
void gemm_portable(int rows, int w, int k, const double* A, long ars, long ais, const double* B, long ldb, double* C,
                   long ldc) {
  for (int r = 0; r < rows; ++r) {
    double* c = C + r * ldc;
    for (int i = 0; i < k; ++i) {
      const double a = A[r * ars + i * ais];
      const double* b = B + i * ldb;
      if (Add) {
        for (int j = 0; j < w; ++j) c[j] += a * b[j];
      } else {
        for (int j = 0; j < w; ++j) c[j] -= a * b[j];
      }
    }
  }
}

// Unblocked forward substitution on rows j0..j1-1 of X (rows before j0 already final and already
// subtracted); returns the squared norm of the finished rows when norm.
double trsm_diag_portable(int j0, int j1, int w, const double* T, long tjs, long tks, double* X, long ldx, bool norm) {
  double acc = 0;
  for (int j = j0; j < j1; ++j) {
    double* xj = X + j * ldx;
    for (int k = j0; k < j; ++k) {
      const double t = T[j * tjs + k * tks];
      const double* xk = X + k * ldx;
      for (int c = 0; c < w; ++c) xj[c] -= t * xk[c];
    }
    const double inv = 1.0 / T[j * tjs + j * tks];
    for (int c = 0; c < w; ++c) xj[c] *= inv;
    if (norm)
      for (int c = 0; c < w; ++c) acc += xj[c] * xj[c];
  }
  return acc;
}

#ifdef AREABENCH_HAVE_AVX2_KERNEL

template <bool Add>
__attribute__((target("avx2,fma"))) inline __m256d fma_op(__m256d a, __m256d b, __m256d c) {
  return Add ? _mm256_fmadd_pd(a, b, c) : _mm256_fnmadd_pd(a, b, c);
}

// 4 x 8 register tiles; the B strip of a tile (k x 8) is reused by the four rows.
template <bool Add>
__attribute__((target("avx2,fma"))) void gemm_avx2(int rows, int w, int k, const double* A, long ars, long ais,
                                                   const double* B, long ldb, double* C, long ldc) {
  int r = 0;
  for (; r + 4 <= rows; r += 4) {
    const double *a0 = A + (r + 0) * ars, *a1 = A + (r + 1) * ars, *a2 = A + (r + 2) * ars, *a3 = A + (r + 3) * ars;
    double *c0 = C + (r + 0) * ldc, *c1 = C + (r + 1) * ldc, *c2 = C + (r + 2) * ldc, *c3 = C + (r + 3) * ldc;
    int c = 0;
    for (; c + 8 <= w; c += 8) {
      __m256d x00 = _mm256_loadu_pd(c0 + c), x01 = _mm256_loadu_pd(c0 + c + 4);
      __m256d x10 = _mm256_loadu_pd(c1 + c), x11 = _mm256_loadu_pd(c1 + c + 4);
      __m256d x20 = _mm256_loadu_pd(c2 + c), x21 = _mm256_loadu_pd(c2 + c + 4);
      __m256d x30 = _mm256_loadu_pd(c3 + c), x31 = _mm256_loadu_pd(c3 + c + 4);
      for (int i = 0; i < k; ++i) {
        const double* b = B + i * ldb + c;
        const __m256d b0 = _mm256_loadu_pd(b), b1 = _mm256_loadu_pd(b + 4);
        __m256d a = _mm256_broadcast_sd(a0 + i * ais);
        x00 = fma_op<Add>(a, b0, x00);
        x01 = fma_op<Add>(a, b1, x01);
        a = _mm256_broadcast_sd(a1 + i * ais);
        x10 = fma_op<Add>(a, b0, x10);
        x11 = fma_op<Add>(a, b1, x11);
        a = _mm256_broadcast_sd(a2 + i * ais);
        x20 = fma_op<Add>(a, b0, x20);
        x21 = fma_op<Add>(a, b1, x21);
        a = _mm256_broadcast_sd(a3 + i * ais);
        x30 = fma_op<Add>(a, b0, x30);
        x31 = fma_op<Add>(a, b1, x31);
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
    for (; c + 4 <= w; c += 4) {
      __m256d x0 = _mm256_loadu_pd(c0 + c), x1 = _mm256_loadu_pd(c1 + c);
      __m256d x2 = _mm256_loadu_pd(c2 + c), x3 = _mm256_loadu_pd(c3 + c);
      for (int i = 0; i < k; ++i) {
        const __m256d b = _mm256_loadu_pd(B + i * ldb + c);
        x0 = fma_op<Add>(_mm256_broadcast_sd(a0 + i * ais), b, x0);
        x1 = fma_op<Add>(_mm256_broadcast_sd(a1 + i * ais), b, x1);
        x2 = fma_op<Add>(_mm256_broadcast_sd(a2 + i * ais), b, x2);
        x3 = fma_op<Add>(_mm256_broadcast_sd(a3 + i * ais), b, x3);
      }
      _mm256_storeu_pd(c0 + c, x0);
      _mm256_storeu_pd(c1 + c, x1);
      _mm256_storeu_pd(c2 + c, x2);
      _mm256_storeu_pd(c3 + c, x3);
    }
    for (; c < w; ++c) {
      double s0 = c0[c], s1 = c1[c], s2 = c2[c], s3 = c3[c];
      for (int i = 0; i < k; ++i) {
        const double b = B[i * ldb + c];
        if (Add) {
          s0 += a0[i * ais] * b, s1 += a1[i * ais] * b, s2 += a2[i * ais] * b, s3 += a3[i * ais] * b;
        } else {
          s0 -= a0[i * ais] * b, s1 -= a1[i * ais] * b, s2 -= a2[i * ais] * b, s3 -= a3[i * ais] * b;
        }
      }
      c0[c] = s0, c1[c] = s1, c2[c] = s2, c3[c] = s3;
    }
  }
  for (; r < rows; ++r) {
    const double* a0 = A + r * ars;
    double* c0 = C + r * ldc;
    int c = 0;
    for (; c + 4 <= w; c += 4) {
      __m256d x = _mm256_loadu_pd(c0 + c);
      for (int i = 0; i < k; ++i) x = fma_op<Add>(_mm256_broadcast_sd(a0 + i * ais), _mm256_loadu_pd(B + i * ldb + c), x);
      _mm256_storeu_pd(c0 + c, x);
    }
    for (; c < w; ++c) {
      double s0 = c0[c];
      for (int i = 0; i < k; ++i) {
        if (Add) {
          s0 += a0[i * ais] * B[i * ldb + c];
        } else {
          s0 -= a0[i * ais] * B[i * ldb + c];
        }
      }
      c0[c] = s0;
    }
  }
}

// 4 x 16 tiles with 512-bit vectors (full-width FMA units on recent cores); the caller passes
// rows and w multiples of 4 and 16.
template <bool Add>
__attribute__((target("avx512f"))) inline __m512d fma_op512(__m512d a, __m512d b, __m512d c) {
  return Add ? _mm512_fmadd_pd(a, b, c) : _mm512_fnmadd_pd(a, b, c);
}

template <bool Add>
__attribute__((target("avx512f"))) void gemm_avx512(int rows, int w, int k, const double* A, long ars, long ais,
                                                     const double* B, long ldb, double* C, long ldc) {
  for (int r = 0; r + 4 <= rows; r += 4) {
    const double *a0 = A + (r + 0) * ars, *a1 = A + (r + 1) * ars, *a2 = A + (r + 2) * ars, *a3 = A + (r + 3) * ars;
    double *c0 = C + (r + 0) * ldc, *c1 = C + (r + 1) * ldc, *c2 = C + (r + 2) * ldc, *c3 = C + (r + 3) * ldc;
    for (int c = 0; c + 16 <= w; c += 16) {
      __m512d x00 = _mm512_loadu_pd(c0 + c), x01 = _mm512_loadu_pd(c0 + c + 8);
      __m512d x10 = _mm512_loadu_pd(c1 + c), x11 = _mm512_loadu_pd(c1 + c + 8);
      __m512d x20 = _mm512_loadu_pd(c2 + c), x21 = _mm512_loadu_pd(c2 + c + 8);
      __m512d x30 = _mm512_loadu_pd(c3 + c), x31 = _mm512_loadu_pd(c3 + c + 8);
      for (int i = 0; i < k; ++i) {
        const double* b = B + i * ldb + c;
        const __m512d b0 = _mm512_loadu_pd(b), b1 = _mm512_loadu_pd(b + 8);
        __m512d a = _mm512_set1_pd(a0[i * ais]);
        x00 = fma_op512<Add>(a, b0, x00);
        x01 = fma_op512<Add>(a, b1, x01);
        a = _mm512_set1_pd(a1[i * ais]);
        x10 = fma_op512<Add>(a, b0, x10);
        x11 = fma_op512<Add>(a, b1, x11);
        a = _mm512_set1_pd(a2[i * ais]);
        x20 = fma_op512<Add>(a, b0, x20);
        x21 = fma_op512<Add>(a, b1, x21);
        a = _mm512_set1_pd(a3[i * ais]);
        x30 = fma_op512<Add>(a, b0, x30);
        x31 = fma_op512<Add>(a, b1, x31);
      }
      _mm512_storeu_pd(c0 + c, x00);
      _mm512_storeu_pd(c0 + c + 8, x01);
      _mm512_storeu_pd(c1 + c, x10);
      _mm512_storeu_pd(c1 + c + 8, x11);
      _mm512_storeu_pd(c2 + c, x20);
      _mm512_storeu_pd(c2 + c + 8, x21);
      _mm512_storeu_pd(c3 + c, x30);
      _mm512_storeu_pd(c3 + c + 8, x31);
    }
  }
}

bool have_avx512() {
  static const bool ok = have_avx2() && __builtin_cpu_supports("avx512f") && !kernel_capped("avx2");
  return ok;
}

__attribute__((target("avx2,fma"))) double trsm_diag_avx2(int j0, int j1, int w, const double* T, long tjs, long tks,
                                                          double* X, long ldx, bool norm) {
  __m256d acc = _mm256_setzero_pd();
  double tail = 0;
  for (int j = j0; j < j1; ++j) {
    double* xj = X + j * ldx;
    const __m256d vinv = _mm256_set1_pd(1.0 / T[j * tjs + j * tks]);
    int c = 0;
    for (; c + 4 <= w; c += 4) {
      __m256d x = _mm256_loadu_pd(xj + c);
      for (int k = j0; k < j; ++k)
        x = _mm256_fnmadd_pd(_mm256_set1_pd(T[j * tjs + k * tks]), _mm256_loadu_pd(X + k * ldx + c), x);
      x = _mm256_mul_pd(x, vinv);
      _mm256_storeu_pd(xj + c, x);
      if (norm) acc = _mm256_fmadd_pd(x, x, acc);
    }
    const double inv = 1.0 / T[j * tjs + j * tks];
    for (; c < w; ++c) {
      double x = xj[c];
      for (int k = j0; k < j; ++k) x -= T[j * tjs + k * tks] * X[k * ldx + c];
      x *= inv;
      xj[c] = x;
      if (norm) tail += x * x;
    }
  }
  alignas(32) double v[4];
  _mm256_store_pd(v, acc);
  return (v[0] + v[1]) + (v[2] + v[3]) + tail;
}
#endif

double trsm_diag(int j0, int j1, int w, const double* T, long tjs, long tks, double* X, long ldx, bool norm) {
#ifdef AREABENCH_HAVE_AVX2_KERNEL
  if (have_avx2()) return trsm_diag_avx2(j0, j1, w, T, tjs, tks, X, ldx, norm);
#endif
  return trsm_diag_portable(j0, j1, w, T, tjs, tks, X, ldx, norm);
}

}  // namespace

bool have_avx2() {
#ifdef AREABENCH_HAVE_AVX2_KERNEL
  static const bool ok = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && !kernel_capped("portable");
  return ok;
#else
  return false;
#endif
}

void gemm_sub(int rows, int w, int k, const double* A, long ars, long ais, const double* B, long ldb, double* C,
              long ldc, bool add) {
  if (rows <= 0 || w <= 0 || k <= 0) return;
  for (int i0 = 0; i0 < k; i0 += kDepth) {
    const int kk = std::min(kDepth, k - i0);
    const double* Ai = A + i0 * ais;
    const double* Bi = B + i0 * ldb;
#ifdef AREABENCH_HAVE_AVX2_KERNEL
    if (have_avx512()) {
      // 512-bit tiles on the 4 x 16 multiple part, AVX2 on the column and row remainders.
      const int r4 = rows & ~3, w16 = w & ~15;
      if (r4 > 0 && w16 > 0) {
        if (add) gemm_avx512<true>(r4, w16, kk, Ai, ars, ais, Bi, ldb, C, ldc);
        else gemm_avx512<false>(r4, w16, kk, Ai, ars, ais, Bi, ldb, C, ldc);
      }
      if (add) {
        if (w16 < w) gemm_avx2<true>(r4, w - w16, kk, Ai, ars, ais, Bi + w16, ldb, C + w16, ldc);
        gemm_avx2<true>(rows - r4, w, kk, Ai + r4 * ars, ars, ais, Bi, ldb, C + r4 * ldc, ldc);
      } else {
        if (w16 < w) gemm_avx2<false>(r4, w - w16, kk, Ai, ars, ais, Bi + w16, ldb, C + w16, ldc);
        gemm_avx2<false>(rows - r4, w, kk, Ai + r4 * ars, ars, ais, Bi, ldb, C + r4 * ldc, ldc);
      }
      continue;
    }
    if (have_avx2()) {
      if (add) gemm_avx2<true>(rows, w, kk, Ai, ars, ais, Bi, ldb, C, ldc);
      else gemm_avx2<false>(rows, w, kk, Ai, ars, ais, Bi, ldb, C, ldc);
      continue;
    }
#endif
    if (add) gemm_portable<true>(rows, w, kk, Ai, ars, ais, Bi, ldb, C, ldc);
    else gemm_portable<false>(rows, w, kk, Ai, ars, ais, Bi, ldb, C, ldc);
  }
}

double trsm_lower_rows(int m, int w, const double* T, long tjs, long tks, double* X, long ldx, bool norm) {
  double acc = 0;
  for (int j0 = 0; j0 < m; j0 += kTrsmBlock) {
    const int b = std::min(kTrsmBlock, m - j0);
    // X_J -= T(J, 0..j0) X(0..j0): rows of T addressed through its strides.
    if (j0 > 0) gemm_sub(b, w, j0, T + j0 * tjs, tjs, tks, X, ldx, X + j0 * ldx, ldx);
    acc += trsm_diag(j0, j0 + b, w, T, tjs, tks, X, ldx, norm);
  }
  return acc;
}

bool cholesky_upper_rows(int m, double* A, long lda) {
  for (int k0 = 0; k0 < m; k0 += kCholBlock) {
    const int b = std::min(kCholBlock, m - k0);
    // Diagonal block, unblocked: R(j,j)² = A(j,j) - Σ_{k0<=i<j} R(i,j)² (earlier panels were
    // subtracted by the trailing updates below).
    for (int j = k0; j < k0 + b; ++j) {
      double d = A[j * lda + j];
      for (int i = k0; i < j; ++i) d -= A[i * lda + j] * A[i * lda + j];
      if (!(d > 0) || !std::isfinite(d)) return false;
      const double r = std::sqrt(d);
      A[j * lda + j] = r;
      const double inv = 1.0 / r;
      for (int c = j + 1; c < k0 + b; ++c) {
        double s = A[j * lda + c];
        for (int i = k0; i < j; ++i) s -= A[i * lda + j] * A[i * lda + c];
        A[j * lda + c] = s * inv;
      }
    }
    const int rest = m - k0 - b;
    if (rest == 0) break;
    // Panel: R(K, rest) = R_KKᵀ⁻¹ A(K, rest); R_KKᵀ(j,i) = R(i,j) = A[(k0+i)*lda + k0+j].
    double* P = A + k0 * lda + k0 + b;
    trsm_lower_rows(b, rest, A + k0 * lda + k0, 1, lda, P, lda, false);
    // Trailing update of the upper triangle: A(r,c) -= Σ_i R(i,r) R(i,c), by blocks of rows.
    for (int rb = k0 + b; rb < m; rb += kCholBlock) {
      const int rows = std::min(kCholBlock, m - rb);
      const double* Pr = A + k0 * lda + rb;
      gemm_sub(rows, m - rb, b, Pr, 1, lda, Pr, lda, A + rb * lda + rb, lda);
    }
  }
  return true;
}

}  // namespace areabench::oa::kern
