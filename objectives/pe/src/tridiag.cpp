#include "areabench/pe/tridiag.hpp"

#include <algorithm>
#include <cassert>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

#include "prefault.hpp"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define AREABENCH_PE_AVX2 1
#endif

// Complex arithmetic here is compiled with -fcx-limited-range (see CMakeLists.txt): no NaN
// recovery calls in the recurrences, which are the whole cost of a range step.
//
// SIMD. apply_stage has a hand-packed AVX2 kernel that runs the surface and bottom sweeps in the
// two lanes of a 256-bit register, and the forward factorisation sweep of assemble() one that
// runs two Padé stages per register. Both are bit-identical to the portable code: no FMA is
// enabled (no contraction), and every packed operation is the scalar one lane by lane, in the
// same order (see the helpers below). AREABENCH_KERNEL=portable (as for the OA kernels) or
// StageMatrices::set_portable(true) selects the portable code.

namespace areabench::pe {

namespace {

bool pe_simd_default() {
#ifdef AREABENCH_PE_AVX2
  static const bool ok = [] {
    const char* e = std::getenv("AREABENCH_KERNEL");
    return __builtin_cpu_supports("avx2") && !(e && std::strcmp(e, "portable") == 0);
  }();
  return ok;
#else
  return false;
#endif
}

#ifdef AREABENCH_PE_AVX2
// Packed complex pairs (re0, im0, re1, im1). The scalar code under -fcx-limited-range computes
//   (a+bi)(c+di) = (ac - bd) + (ad + bc)i,   1.0 / (x+yi) = x/(x²+y²) - (y/(x²+y²))i,
//   real + (x+yi) = (x + real) + yi;
// the packed forms below do exactly these roundings (sums commute exactly; adding -0.0 to the
// imaginary lane is the IEEE identity).
__attribute__((target("avx2"))) inline __m256d cmul(__m256d a, __m256d b) {
  const __m256d c = _mm256_movedup_pd(b);                              // (c, c)
  const __m256d d = _mm256_permute_pd(b, 0xF);                         // (d, d)
  const __m256d sw = _mm256_permute_pd(a, 0x5);                        // (b, a)
  return _mm256_addsub_pd(_mm256_mul_pd(a, c), _mm256_mul_pd(sw, d));  // (ac - bd, bc + ad)
}
__attribute__((target("avx2"))) inline __m256d crecip(__m256d z) {
  const __m256d sq = _mm256_mul_pd(z, z);                             // (x², y²)
  const __m256d den = _mm256_add_pd(sq, _mm256_permute_pd(sq, 0x5));  // x² + y² in both lanes
  return _mm256_div_pd(_mm256_xor_pd(z, _mm256_set_pd(-0.0, 0.0, -0.0, 0.0)), den);
}
__attribute__((target("avx2"))) inline __m256d pair(const cplx& lo, const cplx& hi) {
  return _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(reinterpret_cast<const double*>(&lo))),
                              _mm_loadu_pd(reinterpret_cast<const double*>(&hi)), 1);
}
__attribute__((target("avx2"))) inline __m256d both(const cplx& z) {
  return _mm256_broadcast_pd(reinterpret_cast<const __m128d*>(&z));
}
__attribute__((target("avx2"))) inline void store_pair(__m256d v, cplx& lo, cplx& hi) {
  _mm_storeu_pd(reinterpret_cast<double*>(&lo), _mm256_castpd256_pd128(v));
  _mm_storeu_pd(reinterpret_cast<double*>(&hi), _mm256_extractf128_pd(v, 1));
}
// One complex number per 128-bit register, the same roundings as cmul.
__attribute__((target("avx2"))) inline __m128d cmul1(__m128d a, __m128d b) {
  return _mm_addsub_pd(_mm_mul_pd(a, _mm_movedup_pd(b)), _mm_mul_pd(_mm_permute_pd(a, 0x1), _mm_permute_pd(b, 0x3)));
}
__attribute__((target("avx2"))) inline __m128d ld1(const cplx& z) { return _mm_loadu_pd(reinterpret_cast<const double*>(&z)); }
__attribute__((target("avx2"))) inline void st1(__m128d v, cplx& z) { _mm_storeu_pd(reinterpret_cast<double*>(&z), v); }
#endif

}  // namespace

OperatorRow operator_row(const PointCoefficients& pc, int i, double dz) {
  const double cfact = 0.5 / (dz * dz);
  constexpr double dfact = 1.0 / 12.0;
  const double* f1 = pc.f1.data();
  const double* f2 = pc.f2.data();
  const double* f3 = pc.f3.data();
  const cplx* ksq = pc.ksq.data();
  const double c1 = cfact * f1[i] * (f2[i - 1] + f2[i]) * f3[i - 1];
  const double c2 = -cfact * f1[i] * (f2[i - 1] + 2.0 * f2[i] + f2[i + 1]) * f3[i];
  const double c3 = cfact * f1[i] * (f2[i] + f2[i + 1]) * f3[i + 1];
  return {c1 + dfact * (ksq[i - 1] + ksq[i]), c2 + dfact * (ksq[i - 1] + 6.0 * ksq[i] + ksq[i + 1]),
          c3 + dfact * (ksq[i] + ksq[i + 1])};
}

void StageMatrices::resize(int np, int n) {
  np_ = np;
  n_ = n;
  iz_ = 0;
  const std::size_t sz = static_cast<std::size_t>(np) * (n + 1);
  detail::assign_prefaulted(rows_, sz, Row{});  // keeps r3 of row 1 and r1 of row n at zero (boundary rows)
  detail::assign_prefaulted(rfact_, sz, cplx(1.0));
  pivot_inv_.assign(np, cplx(0.0));
  num_.assign(np, cplx(0.0));
  den_.assign(np, cplx(0.0));
  c_.assign(np, cplx(0.0));
  e_.assign(np, cplx(1.0));
  simd_ = pe_simd_default();
}

void StageMatrices::set_portable(bool portable) { simd_ = !portable && pe_simd_default(); }

void StageMatrices::assemble(const PointCoefficients& pc, const PadeCoefficients& pade, double k0, double dz, int iz, int i1,
                             int i2) {
  assert(2 <= iz && iz <= n_ - 2 && 2 <= i1 && i1 <= iz + 1 && iz + 1 <= i2 && i2 <= n_ - 1);
  assert(static_cast<int>(pade.num.size()) == np_ && static_cast<int>(pade.den.size()) == np_);
  for (int j = 0; j < np_; ++j)
    if (pade.den[j] == cplx(0.0))
      throw std::invalid_argument("StageMatrices::assemble: Pade denominator coefficient " + std::to_string(j) + " is 0");
  iz_ = iz;
  for (int j = 0; j < np_; ++j) {
    num_[j] = pade.num[j];
    den_[j] = pade.den[j];
    c_[j] = num_[j] / den_[j];
    e_[j] = 1.0 - c_[j];
  }
  const double a1 = k0 * k0 / 6.0, a2 = 2.0 * k0 * k0 / 3.0, a3 = a1;
  m1_ = a1;
  m2_ = a2;
  // Forward sweep rows i1..iz: pivot_I = r2_I - r1_I·r3'_{I-1}; the np stages are independent
  // chains, interleaved for instruction-level parallelism.
  if (simd_) {
    forward_avx2(pc, dz, a1, a2, a3, i1, iz);
  } else {
    forward_portable(pc, dz, a1, a2, a3, i1, iz, 0);
  }
  backward_and_pivot(pc, dz, a1, a2, a3, i2, iz);
}

void StageMatrices::forward_portable(const PointCoefficients& pc, double dz, double a1, double a2, double a3, int i1, int iz,
                                     int j0) {
  const std::size_t stride = static_cast<std::size_t>(n_) + 1;
  for (int i = i1; i <= iz; ++i) {
    const OperatorRow d = operator_row(pc, i, dz);
    for (int j = j0; j < np_; ++j) {
      Row& row = rows_[j * stride + i];
      const cplx p2 = den_[j];
      const cplx r1 = a1 + p2 * d.d1, r2 = a2 + p2 * d.d2, r3 = a3 + p2 * d.d3;
      const cplx rf = 1.0 / (r2 - r1 * rows_[j * stride + i - 1].r3);
      row.r1 = r1 * rf;
      row.r3 = r3 * rf;
      row.g = rf * e_[j];
      rfact_[j * stride + i] = rf;
    }
  }
}

void StageMatrices::forward_avx2(const PointCoefficients& pc, double dz, double a1, double a2, double a3, int i1, int iz) {
#ifdef AREABENCH_PE_AVX2
  forward_avx2_kernel(pc, dz, a1, a2, a3, i1, iz);
#else
  forward_portable(pc, dz, a1, a2, a3, i1, iz, 0);
#endif
}

#ifdef AREABENCH_PE_AVX2
__attribute__((target("avx2"))) void StageMatrices::forward_avx2_kernel(const PointCoefficients& pc, double dz, double a1,
                                                                        double a2, double a3, int i1, int iz) {
  const std::size_t stride = static_cast<std::size_t>(n_) + 1;
  const int pairs = np_ / 2;
  const __m256d A1 = _mm256_set_pd(-0.0, a1, -0.0, a1), A2 = _mm256_set_pd(-0.0, a2, -0.0, a2),
                A3 = _mm256_set_pd(-0.0, a3, -0.0, a3);
  for (int i = i1; i <= iz; ++i) {
    const OperatorRow d = operator_row(pc, i, dz);
    const __m256d D1 = both(d.d1), D2 = both(d.d2), D3 = both(d.d3);
    for (int q = 0; q < pairs; ++q) {
      const int j = 2 * q;
      Row& ra = rows_[j * stride + i];
      Row& rb = rows_[(j + 1) * stride + i];
      const __m256d E = pair(e_[j], e_[j + 1]), P2 = pair(den_[j], den_[j + 1]);
      const __m256d R1 = _mm256_add_pd(cmul(P2, D1), A1), R2 = _mm256_add_pd(cmul(P2, D2), A2),
                    R3 = _mm256_add_pd(cmul(P2, D3), A3);
      const __m256d prev = pair(rows_[j * stride + i - 1].r3, rows_[(j + 1) * stride + i - 1].r3);
      const __m256d RF = crecip(_mm256_sub_pd(R2, cmul(R1, prev)));
      store_pair(cmul(R1, RF), ra.r1, rb.r1);
      store_pair(cmul(R3, RF), ra.r3, rb.r3);
      store_pair(cmul(RF, E), ra.g, rb.g);
      store_pair(RF, rfact_[j * stride + i], rfact_[(j + 1) * stride + i]);
    }
  }
  if (np_ % 2) forward_portable(pc, dz, a1, a2, a3, i1, iz, np_ - 1);
}
#endif

void StageMatrices::backward_and_pivot(const PointCoefficients& pc, double dz, double a1, double a2, double a3, int i2, int iz) {
  const std::size_t stride = static_cast<std::size_t>(n_) + 1;
  // Backward sweep rows i2..iz+2: pivot_I = r2_I - r3_I·r1'_{I+1}.
  for (int i = i2; i >= iz + 2; --i) {
    const OperatorRow d = operator_row(pc, i, dz);
    for (int j = 0; j < np_; ++j) {
      Row& row = rows_[j * stride + i];
      const cplx p2 = den_[j];
      const cplx r1 = a1 + p2 * d.d1, r2 = a2 + p2 * d.d2, r3 = a3 + p2 * d.d3;
      const cplx rf = 1.0 / (r2 - r3 * rows_[j * stride + i + 1].r1);
      row.r1 = r1 * rf;
      row.r3 = r3 * rf;
      row.g = rf * e_[j];
      rfact_[j * stride + i] = rf;
    }
  }
  // Pivot row iz+1, stored raw.
  {
    const int i = iz + 1;
    const OperatorRow d = operator_row(pc, i, dz);
    for (int j = 0; j < np_; ++j) {
      Row& row = rows_[j * stride + i];
      const cplx p2 = den_[j];
      row.r1 = a1 + p2 * d.d1;
      row.r3 = a3 + p2 * d.d3;
      const cplx r2 = a2 + p2 * d.d2;
      row.g = e_[j];
      rfact_[j * stride + i] = 1.0;
      pivot_inv_[j] = 1.0 / (r2 - row.r1 * rows_[j * stride + iz].r3 - row.r3 * rows_[j * stride + iz + 2].r1);
    }
  }
}

void StageMatrices::apply_stage(int j, cplx* u, cplx* v) const {
#ifdef AREABENCH_PE_AVX2
  if (simd_) {
    apply_stage_avx2(j, u, v);
    return;
  }
#endif
  apply_stage_portable(j, u, v);
}

void StageMatrices::apply_stage_portable(int j, cplx* u, cplx* v) const {
  const Row* rw = rows_.data() + static_cast<std::size_t>(j) * (n_ + 1);
  const int iz = iz_, n = n_;
  const double m1 = m1_, m2 = m2_;
  const cplx c = c_[j];
  v[1] = 0.0;
  v[n] = 0.0;
  // Right side (k0²M u)·g fused with the two elimination sweeps; the sweeps are independent
  // recurrences and run interleaved.
  int it = 2, ib = n - 1;
  const int common = std::min(iz - 1, n - iz - 2);
  for (int k = 0; k < common; ++k, ++it, --ib) {
    const Row& a = rw[it];
    const Row& b = rw[ib];
    v[it] = a.g * (m1 * (u[it - 1] + u[it + 1]) + m2 * u[it]) - a.r1 * v[it - 1];
    v[ib] = b.g * (m1 * (u[ib - 1] + u[ib + 1]) + m2 * u[ib]) - b.r3 * v[ib + 1];
  }
  for (; it <= iz; ++it) {
    const Row& a = rw[it];
    v[it] = a.g * (m1 * (u[it - 1] + u[it + 1]) + m2 * u[it]) - a.r1 * v[it - 1];
  }
  for (; ib >= iz + 2; --ib) {
    const Row& b = rw[ib];
    v[ib] = b.g * (m1 * (u[ib - 1] + u[ib + 1]) + m2 * u[ib]) - b.r3 * v[ib + 1];
  }
  const int ip = iz + 1;
  const Row& p = rw[ip];
  const cplx vp = p.g * (m1 * (u[ip - 1] + u[ip + 1]) + m2 * u[ip]);
  v[ip] = (vp - p.r1 * v[iz] - p.r3 * v[iz + 2]) * pivot_inv_[j];
  u[ip] = c * u[ip] + v[ip];
  // Back substitution (in v), both halves interleaved, then u <- c·u + R^{-1}(...).
  it = iz;
  ib = iz + 2;
  for (int k = 0; k < common; ++k, --it, ++ib) {
    v[it] -= rw[it].r3 * v[it + 1];
    v[ib] -= rw[ib].r1 * v[ib - 1];
    u[it] = c * u[it] + v[it];
    u[ib] = c * u[ib] + v[ib];
  }
  for (; it >= 2; --it) {
    v[it] -= rw[it].r3 * v[it + 1];
    u[it] = c * u[it] + v[it];
  }
  for (; ib <= n - 1; ++ib) {
    v[ib] -= rw[ib].r1 * v[ib - 1];
    u[ib] = c * u[ib] + v[ib];
  }
}

#ifdef AREABENCH_PE_AVX2
// apply_stage_portable with the surface and bottom sweeps packed in one register (low lane: the
// row from the surface, high lane: the row from the bottom) while both run; same roundings.
__attribute__((target("avx2"))) void StageMatrices::apply_stage_avx2(int j, cplx* u, cplx* v) const {
  const Row* rw = rows_.data() + static_cast<std::size_t>(j) * (n_ + 1);
  const int iz = iz_, n = n_;
  const double m1 = m1_, m2 = m2_;
  const cplx c = c_[j];
  const __m256d M1 = _mm256_set1_pd(m1), M2 = _mm256_set1_pd(m2), C = both(c);
  v[1] = 0.0;
  v[n] = 0.0;
  int it = 2, ib = n - 1;
  const int common = std::min(iz - 1, n - iz - 2);
  __m256d V = _mm256_setzero_pd();  // (v[it-1], v[ib+1])
  for (int k = 0; k < common; ++k, ++it, --ib) {
    const __m256d T = _mm256_add_pd(_mm256_mul_pd(M1, _mm256_add_pd(pair(u[it - 1], u[ib + 1]), pair(u[it + 1], u[ib - 1]))),
                                    _mm256_mul_pd(M2, pair(u[it], u[ib])));
    V = _mm256_sub_pd(cmul(pair(rw[it].g, rw[ib].g), T), cmul(pair(rw[it].r1, rw[ib].r3), V));
    store_pair(V, v[it], v[ib]);
  }
  // The longer sweep goes on alone, one complex number per 128-bit register.
  const __m128d M1s = _mm_set1_pd(m1), M2s = _mm_set1_pd(m2), Cs = ld1(c);
  __m128d Vt = _mm256_castpd256_pd128(V), Vb = _mm256_extractf128_pd(V, 1);
  for (; it <= iz; ++it) {
    const __m128d T = _mm_add_pd(_mm_mul_pd(M1s, _mm_add_pd(ld1(u[it - 1]), ld1(u[it + 1]))), _mm_mul_pd(M2s, ld1(u[it])));
    Vt = _mm_sub_pd(cmul1(ld1(rw[it].g), T), cmul1(ld1(rw[it].r1), Vt));
    st1(Vt, v[it]);
  }
  for (; ib >= iz + 2; --ib) {
    const __m128d T = _mm_add_pd(_mm_mul_pd(M1s, _mm_add_pd(ld1(u[ib - 1]), ld1(u[ib + 1]))), _mm_mul_pd(M2s, ld1(u[ib])));
    Vb = _mm_sub_pd(cmul1(ld1(rw[ib].g), T), cmul1(ld1(rw[ib].r3), Vb));
    st1(Vb, v[ib]);
  }
  const int ip = iz + 1;
  const Row& p = rw[ip];
  const cplx vp = p.g * (m1 * (u[ip - 1] + u[ip + 1]) + m2 * u[ip]);
  v[ip] = (vp - p.r1 * v[iz] - p.r3 * v[iz + 2]) * pivot_inv_[j];
  u[ip] = c * u[ip] + v[ip];
  it = iz;
  ib = iz + 2;
  __m256d X = both(v[ip]);  // (v[it+1], v[ib-1])
  for (int k = 0; k < common; ++k, --it, ++ib) {
    X = _mm256_sub_pd(pair(v[it], v[ib]), cmul(pair(rw[it].r3, rw[ib].r1), X));
    store_pair(X, v[it], v[ib]);
    store_pair(_mm256_add_pd(cmul(C, pair(u[it], u[ib])), X), u[it], u[ib]);
  }
  __m128d Xt = _mm256_castpd256_pd128(X), Xb = _mm256_extractf128_pd(X, 1);
  for (; it >= 2; --it) {
    Xt = _mm_sub_pd(ld1(v[it]), cmul1(ld1(rw[it].r3), Xt));
    st1(Xt, v[it]);
    st1(_mm_add_pd(cmul1(Cs, ld1(u[it])), Xt), u[it]);
  }
  for (; ib <= n - 1; ++ib) {
    Xb = _mm_sub_pd(ld1(v[ib]), cmul1(ld1(rw[ib].r1), Xb));
    st1(Xb, v[ib]);
    st1(_mm_add_pd(cmul1(Cs, ld1(u[ib])), Xb), u[ib]);
  }
}
#endif

void StageMatrices::eliminate(int j, cplx* u, cplx* v) const {
  const Row* rw = rows_.data() + static_cast<std::size_t>(j) * (n_ + 1);
  const int iz = iz_, n = n_;
  const cplx c = c_[j];
  v[1] = 0.0;
  v[n] = 0.0;
  for (int i = 2; i <= iz; ++i) v[i] -= rw[i].r1 * v[i - 1];
  for (int i = n - 1; i >= iz + 2; --i) v[i] -= rw[i].r3 * v[i + 1];
  const int ip = iz + 1;
  v[ip] = (v[ip] - rw[ip].r1 * v[iz] - rw[ip].r3 * v[iz + 2]) * pivot_inv_[j];
  u[ip] = c * u[ip] + v[ip];
  for (int i = iz; i >= 2; --i) {
    v[i] -= rw[i].r3 * v[i + 1];
    u[i] = c * u[i] + v[i];
  }
  for (int i = iz + 2; i <= n - 1; ++i) {
    v[i] -= rw[i].r1 * v[i - 1];
    u[i] = c * u[i] + v[i];
  }
}

void StageMatrices::tangent_rhs(int j, const cplx* u_in, const cplx* u_out, const cplx* du, cplx* v, const OperatorRow* dA,
                                int row_lo, int row_hi) const {
  const Row* rw = rows_.data() + static_cast<std::size_t>(j) * (n_ + 1);
  const cplx* rf = rfact_.data() + static_cast<std::size_t>(j) * (n_ + 1);
  const int n = n_;
  const double m1 = m1_, m2 = m2_;
  for (int i = 2; i <= n - 1; ++i) v[i] = rw[i].g * (m1 * (du[i - 1] + du[i + 1]) + m2 * du[i]);
  if (dA == nullptr) return;
  const cplx p1 = num_[j], p2 = den_[j];
  const int lo = std::max(row_lo, 2), hi = std::min(row_hi, n - 1);
  for (int i = lo; i <= hi; ++i) {
    const OperatorRow& d = dA[i - row_lo];
    const cplx x = d.d1 * (p1 * u_in[i - 1] - p2 * u_out[i - 1]) + d.d2 * (p1 * u_in[i] - p2 * u_out[i]) +
                   d.d3 * (p1 * u_in[i + 1] - p2 * u_out[i + 1]);
    v[i] += rf[i] * x;
  }
}

void StageMatrices::apply_stage_tangent(int j, const cplx* u_in, const cplx* u_out, cplx* du, cplx* v, const OperatorRow* dA,
                                        int row_lo, int row_hi) const {
  tangent_rhs(j, u_in, u_out, du, v, dA, row_lo, row_hi);
  eliminate(j, du, v);
}

template <int K>
void StageMatrices::eliminate_block(int j, cplx* const* u, cplx* const* v) const {
  const Row* rw = rows_.data() + static_cast<std::size_t>(j) * (n_ + 1);
  const int iz = iz_, n = n_;
  const cplx c = c_[j];
  for (int b = 0; b < K; ++b) v[b][1] = v[b][n] = 0.0;
  for (int i = 2; i <= iz; ++i) {
    const cplx r1 = rw[i].r1;
    for (int b = 0; b < K; ++b) v[b][i] -= r1 * v[b][i - 1];
  }
  for (int i = n - 1; i >= iz + 2; --i) {
    const cplx r3 = rw[i].r3;
    for (int b = 0; b < K; ++b) v[b][i] -= r3 * v[b][i + 1];
  }
  const int ip = iz + 1;
  for (int b = 0; b < K; ++b) {
    v[b][ip] = (v[b][ip] - rw[ip].r1 * v[b][iz] - rw[ip].r3 * v[b][iz + 2]) * pivot_inv_[j];
    u[b][ip] = c * u[b][ip] + v[b][ip];
  }
  for (int i = iz; i >= 2; --i) {
    const cplx r3 = rw[i].r3;
    for (int b = 0; b < K; ++b) {
      v[b][i] -= r3 * v[b][i + 1];
      u[b][i] = c * u[b][i] + v[b][i];
    }
  }
  for (int i = iz + 2; i <= n - 1; ++i) {
    const cplx r1 = rw[i].r1;
    for (int b = 0; b < K; ++b) {
      v[b][i] -= r1 * v[b][i - 1];
      u[b][i] = c * u[b][i] + v[b][i];
    }
  }
}

void StageMatrices::apply_stage_tangent_block(int j, const cplx* u_in, const cplx* u_out, int k, cplx* const* du,
                                              cplx* const* work, const OperatorRow* const* dA, const int* row_lo,
                                              const int* row_hi) const {
  assert(k >= 1 && k <= kMaxTangentBlock);
  for (int b = 0; b < k; ++b) tangent_rhs(j, u_in, u_out, du[b], work[b], dA[b], row_lo[b], row_hi[b]);
  switch (k) {
    case 1:
      eliminate_block<1>(j, du, work);
      break;
    case 2:
      eliminate_block<2>(j, du, work);
      break;
    case 3:
      eliminate_block<3>(j, du, work);
      break;
    case 4:
      eliminate_block<4>(j, du, work);
      break;
    case 5:
      eliminate_block<5>(j, du, work);
      break;
    case 6:
      eliminate_block<6>(j, du, work);
      break;
    case 7:
      eliminate_block<7>(j, du, work);
      break;
    default:
      eliminate_block<8>(j, du, work);
      break;
  }
}

}  // namespace areabench::pe
