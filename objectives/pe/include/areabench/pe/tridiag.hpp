// Building blocks of one split-step Padé range step (RAM 1.5's matrc and solve), exposed so that
// a tangent-linear or adjoint march can reuse them.
//
// Indexing: every array here is 1-based like RAM: element I (1..n, n = nz+2) is the grid point
// at depth (I-1)·dz; element 0 is unused padding. u[1] = u[n] = 0 (pressure-release surface and
// grid bottom).
//
// Depth operator. With the envelope u and pressure-like field p = f3·u, RAM 1.5 writes
//   k0²·X u = f1 d/dz( f2 d/dz( f3 u ) ) + ksq·u,
// water (I <= iz):  f1 = 1/alpw, f2 = 1,      f3 = alpw, ksq = (ω/cw)² - k0²,
// seabed (I > iz):  f1 = rhob/alpb, f2 = 1/rhob, f3 = alpb, ksq = ((ω/cb)(1 + iη·attn))² - k0²,
// alpw = sqrt(cw/c0), alpb = sqrt(rhob·cb/c0), η = 1/(40π·log10 e) (attn in dB/λ).
// Galerkin discretisation with hat functions gives, for row I, A u = d1 u[I-1] + d2 u[I] + d3 u[I+1]:
//   d1 = (f1_I (f2_{I-1}+f2_I) f3_{I-1}) / (2dz²)                 + (ksq_{I-1}+ksq_I)/12
//   d2 = -(f1_I (f2_{I-1}+2f2_I+f2_{I+1}) f3_I) / (2dz²)          + (ksq_{I-1}+6ksq_I+ksq_{I+1})/12
//   d3 = (f1_I (f2_I+f2_{I+1}) f3_{I+1}) / (2dz²)                 + (ksq_I+ksq_{I+1})/12
// and the mass matrix k0²·M = k0²·tridiag(1/6, 2/3, 1/6). Padé stage j (Collins 1993, product
// form) solves R_j w = S_j u with R_j = k0²M + den_j·A and S_j = k0²M + num_j·A.
#pragma once

#include <complex>
#include <vector>

#include "areabench/pe/pade.hpp"

namespace areabench::pe {

// Per-point coefficients f1, f2, f3 (real) and ksq (complex, 1/m²), 1-based, size n+1.
struct PointCoefficients {
  std::vector<double> f1, f2, f3;
  std::vector<cplx> ksq;
  void resize(int n) {
    f1.assign(n + 1, 0.0);
    f2.assign(n + 1, 0.0);
    f3.assign(n + 1, 0.0);
    ksq.assign(n + 1, 0.0);
  }
};

// Row I of A (see the header comment); 2 <= i <= n-1.
struct OperatorRow {
  cplx d1, d2, d3;
};
OperatorRow operator_row(const PointCoefficients& pc, int i, double dz);

// Factored stage matrices of one range step for np Padé terms. With c_j = num_j/den_j,
//   S_j = c_j R_j + (1 - c_j) k0²M,   so   R_j^{-1} S_j u = c_j u + R_j^{-1} (1 - c_j) k0²M u:
// a stage needs R_j's factors and the constant, real k0²M only (half the storage of S_j and R_j,
// one complex product less per point). The tridiagonal systems are eliminated from the surface
// down to row iz and from the grid bottom up to row iz+2; the two sweeps meet at the pivot row
// iz+1 (RAM), so a change of the seabed index only re-factors the rows in between. Row I of
// stage j is stored scaled by rfact(j, I) = 1/pivot (except the pivot row, which is stored raw;
// rfact = 1 there).
class StageMatrices {
 public:
  struct Row {
    cplx g;       // (1 - c_j)·rfact: the scale of the right side (k0²M u)_I
    cplx r1, r3;  // R_j off-diagonals, scaled by rfact (the L/U multipliers)
  };

  StageMatrices() = default;
  StageMatrices(int np, int n) { resize(np, n); }
  // Allocates for np stages of n points; clears all rows.
  void resize(int np, int n);

  int terms() const { return np_; }
  int points() const { return n_; }
  int interface_index() const { return iz_; }

  // Re-assembles and re-factors rows i1..i2 for interface iz (water I <= iz). Rows outside keep
  // their previous (factored) values, which stay valid iff the point coefficients they depend
  // on did not change. Requires 2 <= iz <= n-2, 2 <= i1 <= iz+1 <= i2 <= n-1, pade.num/den of
  // size terms(), every den_j != 0 (std::invalid_argument otherwise). Allocation-free.
  void assemble(const PointCoefficients& pc, const PadeCoefficients& pade, double k0, double dz, int iz, int i1, int i2);

  // u <- R_j^{-1} S_j u for stage j (0-based). u, work: 1-based arrays of size n+1 with
  // u[1] = u[n] = 0. Allocation-free.
  void apply_stage(int j, cplx* u, cplx* work) const;
  // All stages in order: u <- Π_j R_j^{-1} S_j u.
  void apply(cplx* u, cplx* work) const {
    for (int j = 0; j < np_; ++j) apply_stage(j, u, work);
  }

  // Tangent of apply_stage: with w = R_j^{-1} S_j u and a perturbation dA of A on rows
  // row_lo..row_hi (dA[k] is row row_lo+k; other rows unperturbed),
  //   dw = R_j^{-1} ( S_j du + dA·(num_j·u - den_j·w) ),
  // computed in place in du. u_in, u_out: primal input and output of the stage. dA may be
  // null (no perturbation of this step). Allocation-free.
  void apply_stage_tangent(int j, const cplx* u_in, const cplx* u_out, cplx* du, cplx* work, const OperatorRow* dA, int row_lo,
                           int row_hi) const;

  // The same for k <= kMaxTangentBlock perturbations at once (du[b], work[b], dA[b],
  // row_lo[b], row_hi[b] for b < k); the k elimination sweeps run interleaved, which hides the
  // latency of the recurrences. Results are identical to k calls of apply_stage_tangent.
  static constexpr int kMaxTangentBlock = 8;
  void apply_stage_tangent_block(int j, const cplx* u_in, const cplx* u_out, int k, cplx* const* du, cplx* const* work,
                                 const OperatorRow* const* dA, const int* row_lo, const int* row_hi) const;

  // Portable (scalar) code instead of the AVX2 kernels; both give bit-identical results (the
  // SIMD path packs the same roundings), so this is for tests and A/B timings. Default: AVX2 when
  // the CPU has it and AREABENCH_KERNEL is not "portable".
  void set_portable(bool portable);
  bool portable() const { return !simd_; }

  const Row& row(int j, int i) const { return rows_[static_cast<std::size_t>(j) * (n_ + 1) + i]; }
  cplx rfact(int j, int i) const { return rfact_[static_cast<std::size_t>(j) * (n_ + 1) + i]; }
  const cplx& num(int j) const { return num_[j]; }
  const cplx& den(int j) const { return den_[j]; }
  const cplx& ratio(int j) const { return c_[j]; }  // c_j = num_j / den_j

 private:
  void apply_stage_portable(int j, cplx* u, cplx* work) const;
  void apply_stage_avx2(int j, cplx* u, cplx* work) const;
  void eliminate(int j, cplx* u, cplx* v) const;  // forward + pivot + back, rhs already in v
  void tangent_rhs(int j, const cplx* u_in, const cplx* u_out, const cplx* du, cplx* v, const OperatorRow* dA, int row_lo,
                   int row_hi) const;
  template <int K>
  void eliminate_block(int j, cplx* const* u, cplx* const* v) const;

  void forward_portable(const PointCoefficients& pc, double dz, double a1, double a2, double a3, int i1, int iz, int j0);
  void forward_avx2(const PointCoefficients& pc, double dz, double a1, double a2, double a3, int i1, int iz);
  void forward_avx2_kernel(const PointCoefficients& pc, double dz, double a1, double a2, double a3, int i1, int iz);
  void backward_and_pivot(const PointCoefficients& pc, double dz, double a1, double a2, double a3, int i2, int iz);

  int np_ = 0, n_ = 0, iz_ = 0;
  bool simd_ = false;
  std::vector<Row> rows_;
  std::vector<cplx> rfact_;
  std::vector<cplx> pivot_inv_;
  std::vector<cplx> num_, den_, c_, e_;  // e_j = 1 - c_j
  double m1_ = 0.0, m2_ = 0.0;           // k0²M = tridiag(m1, m2, m1)
};

}  // namespace areabench::pe
