#include "areabench/pe/tridiag.hpp"

#include <algorithm>
#include <cassert>

// Complex arithmetic here is compiled with -fcx-limited-range (see CMakeLists.txt): no NaN
// recovery calls in the recurrences, which are the whole cost of a range step.

namespace areabench::pe {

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
  rows_.assign(sz, Row{});  // keeps r3 of row 1 and r1 of row n at zero (boundary rows)
  rfact_.assign(sz, cplx(1.0));
  pivot_inv_.assign(np, cplx(0.0));
  num_.assign(np, cplx(0.0));
  den_.assign(np, cplx(0.0));
}

void StageMatrices::assemble(const PointCoefficients& pc, const PadeCoefficients& pade, double k0,
                             double dz, int iz, int i1, int i2) {
  assert(2 <= iz && iz <= n_ - 2 && 2 <= i1 && i1 <= iz + 1 && iz + 1 <= i2 && i2 <= n_ - 1);
  assert(static_cast<int>(pade.num.size()) == np_ && static_cast<int>(pade.den.size()) == np_);
  iz_ = iz;
  for (int j = 0; j < np_; ++j) {
    num_[j] = pade.num[j];
    den_[j] = pade.den[j];
  }
  const double a1 = k0 * k0 / 6.0, a2 = 2.0 * k0 * k0 / 3.0, a3 = a1;
  const std::size_t stride = static_cast<std::size_t>(n_) + 1;

  // Forward sweep rows i1..iz: pivot_I = r2_I - r1_I·r3'_{I-1}; the np stages are independent
  // chains, interleaved for instruction-level parallelism.
  for (int i = i1; i <= iz; ++i) {
    const OperatorRow d = operator_row(pc, i, dz);
    for (int j = 0; j < np_; ++j) {
      Row& row = rows_[j * stride + i];
      const cplx p2 = den_[j], p1 = num_[j];
      const cplx r1 = a1 + p2 * d.d1, r2 = a2 + p2 * d.d2, r3 = a3 + p2 * d.d3;
      const cplx rf = 1.0 / (r2 - r1 * rows_[j * stride + i - 1].r3);
      row.r1 = r1 * rf;
      row.r3 = r3 * rf;
      row.s1 = (a1 + p1 * d.d1) * rf;
      row.s2 = (a2 + p1 * d.d2) * rf;
      row.s3 = (a3 + p1 * d.d3) * rf;
      rfact_[j * stride + i] = rf;
    }
  }
  // Backward sweep rows i2..iz+2: pivot_I = r2_I - r3_I·r1'_{I+1}.
  for (int i = i2; i >= iz + 2; --i) {
    const OperatorRow d = operator_row(pc, i, dz);
    for (int j = 0; j < np_; ++j) {
      Row& row = rows_[j * stride + i];
      const cplx p2 = den_[j], p1 = num_[j];
      const cplx r1 = a1 + p2 * d.d1, r2 = a2 + p2 * d.d2, r3 = a3 + p2 * d.d3;
      const cplx rf = 1.0 / (r2 - r3 * rows_[j * stride + i + 1].r1);
      row.r1 = r1 * rf;
      row.r3 = r3 * rf;
      row.s1 = (a1 + p1 * d.d1) * rf;
      row.s2 = (a2 + p1 * d.d2) * rf;
      row.s3 = (a3 + p1 * d.d3) * rf;
      rfact_[j * stride + i] = rf;
    }
  }
  // Pivot row iz+1, stored raw.
  {
    const int i = iz + 1;
    const OperatorRow d = operator_row(pc, i, dz);
    for (int j = 0; j < np_; ++j) {
      Row& row = rows_[j * stride + i];
      const cplx p2 = den_[j], p1 = num_[j];
      row.r1 = a1 + p2 * d.d1;
      row.r3 = a3 + p2 * d.d3;
      const cplx r2 = a2 + p2 * d.d2;
      row.s1 = a1 + p1 * d.d1;
      row.s2 = a2 + p1 * d.d2;
      row.s3 = a3 + p1 * d.d3;
      rfact_[j * stride + i] = 1.0;
      pivot_inv_[j] =
          1.0 / (r2 - row.r1 * rows_[j * stride + iz].r3 - row.r3 * rows_[j * stride + iz + 2].r1);
    }
  }
}

void StageMatrices::apply_stage(int j, cplx* u, cplx* v) const {
  const Row* rw = rows_.data() + static_cast<std::size_t>(j) * (n_ + 1);
  const int iz = iz_, n = n_;
  v[1] = 0.0;
  v[n] = 0.0;
  // Right side S_j u fused with the two elimination sweeps; the sweeps are independent
  // recurrences and run interleaved.
  int it = 2, ib = n - 1;
  const int common = std::min(iz - 1, n - iz - 2);
  for (int k = 0; k < common; ++k, ++it, --ib) {
    const Row& a = rw[it];
    const Row& b = rw[ib];
    v[it] = a.s1 * u[it - 1] + a.s2 * u[it] + a.s3 * u[it + 1] - a.r1 * v[it - 1];
    v[ib] = b.s1 * u[ib - 1] + b.s2 * u[ib] + b.s3 * u[ib + 1] - b.r3 * v[ib + 1];
  }
  for (; it <= iz; ++it) {
    const Row& a = rw[it];
    v[it] = a.s1 * u[it - 1] + a.s2 * u[it] + a.s3 * u[it + 1] - a.r1 * v[it - 1];
  }
  for (; ib >= iz + 2; --ib) {
    const Row& b = rw[ib];
    v[ib] = b.s1 * u[ib - 1] + b.s2 * u[ib] + b.s3 * u[ib + 1] - b.r3 * v[ib + 1];
  }
  const int ip = iz + 1;
  const Row& p = rw[ip];
  const cplx vp = p.s1 * u[ip - 1] + p.s2 * u[ip] + p.s3 * u[ip + 1];
  u[ip] = (vp - p.r1 * v[iz] - p.r3 * v[iz + 2]) * pivot_inv_[j];
  // Back substitution, both halves interleaved.
  it = iz;
  ib = iz + 2;
  for (int k = 0; k < common; ++k, --it, ++ib) {
    u[it] = v[it] - rw[it].r3 * u[it + 1];
    u[ib] = v[ib] - rw[ib].r1 * u[ib - 1];
  }
  for (; it >= 2; --it) u[it] = v[it] - rw[it].r3 * u[it + 1];
  for (; ib <= n - 1; ++ib) u[ib] = v[ib] - rw[ib].r1 * u[ib - 1];
}

void StageMatrices::eliminate(int j, cplx* u, cplx* v) const {
  const Row* rw = rows_.data() + static_cast<std::size_t>(j) * (n_ + 1);
  const int iz = iz_, n = n_;
  v[1] = 0.0;
  v[n] = 0.0;
  for (int i = 2; i <= iz; ++i) v[i] -= rw[i].r1 * v[i - 1];
  for (int i = n - 1; i >= iz + 2; --i) v[i] -= rw[i].r3 * v[i + 1];
  const int ip = iz + 1;
  u[ip] = (v[ip] - rw[ip].r1 * v[iz] - rw[ip].r3 * v[iz + 2]) * pivot_inv_[j];
  for (int i = iz; i >= 2; --i) u[i] = v[i] - rw[i].r3 * u[i + 1];
  for (int i = iz + 2; i <= n - 1; ++i) u[i] = v[i] - rw[i].r1 * u[i - 1];
}

void StageMatrices::tangent_rhs(int j, const cplx* u_in, const cplx* u_out, const cplx* du, cplx* v,
                                const OperatorRow* dA, int row_lo, int row_hi) const {
  const Row* rw = rows_.data() + static_cast<std::size_t>(j) * (n_ + 1);
  const cplx* rf = rfact_.data() + static_cast<std::size_t>(j) * (n_ + 1);
  const int n = n_;
  for (int i = 2; i <= n - 1; ++i) {
    const Row& a = rw[i];
    v[i] = a.s1 * du[i - 1] + a.s2 * du[i] + a.s3 * du[i + 1];
  }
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

void StageMatrices::apply_stage_tangent(int j, const cplx* u_in, const cplx* u_out, cplx* du,
                                        cplx* v, const OperatorRow* dA, int row_lo,
                                        int row_hi) const {
  tangent_rhs(j, u_in, u_out, du, v, dA, row_lo, row_hi);
  eliminate(j, du, v);
}

template <int K>
void StageMatrices::eliminate_block(int j, cplx* const* u, cplx* const* v) const {
  const Row* rw = rows_.data() + static_cast<std::size_t>(j) * (n_ + 1);
  const int iz = iz_, n = n_;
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
  for (int b = 0; b < K; ++b)
    u[b][ip] = (v[b][ip] - rw[ip].r1 * v[b][iz] - rw[ip].r3 * v[b][iz + 2]) * pivot_inv_[j];
  for (int i = iz; i >= 2; --i) {
    const cplx r3 = rw[i].r3;
    for (int b = 0; b < K; ++b) u[b][i] = v[b][i] - r3 * u[b][i + 1];
  }
  for (int i = iz + 2; i <= n - 1; ++i) {
    const cplx r1 = rw[i].r1;
    for (int b = 0; b < K; ++b) u[b][i] = v[b][i] - r1 * u[b][i - 1];
  }
}

void StageMatrices::apply_stage_tangent_block(int j, const cplx* u_in, const cplx* u_out, int k,
                                              cplx* const* du, cplx* const* work,
                                              const OperatorRow* const* dA, const int* row_lo,
                                              const int* row_hi) const {
  assert(k >= 1 && k <= kMaxTangentBlock);
  for (int b = 0; b < k; ++b) tangent_rhs(j, u_in, u_out, du[b], work[b], dA[b], row_lo[b], row_hi[b]);
  switch (k) {
    case 1: eliminate_block<1>(j, du, work); break;
    case 2: eliminate_block<2>(j, du, work); break;
    case 3: eliminate_block<3>(j, du, work); break;
    case 4: eliminate_block<4>(j, du, work); break;
    case 5: eliminate_block<5>(j, du, work); break;
    case 6: eliminate_block<6>(j, du, work); break;
    case 7: eliminate_block<7>(j, du, work); break;
    default: eliminate_block<8>(j, du, work); break;
  }
}

}  // namespace areabench::pe
