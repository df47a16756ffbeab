// Banded objective analysis (OaMethod::Banded, oa.hpp): Σ_i b_i² UR_ii (Eq. 5.19) with time and
// memory linear in the data nodes for a fixed correlation footprint.
//
// Mathematics. f = Σ_i b_i² h_iᵀ K⁻¹ h_i, K = Cov(d', d') (Eq. 5.15, 5.18), h_i = Cov(c1_i, d')
// (Eq. 5.17). With the data sorted by range, the entries of K whose correlation (Eq. 5.16) is below
// rho_cut are set to zero (K̃ = K − E) so that K̃ is a variable band; its Cholesky factor keeps
// the band (no fill outside it). Columns h_i are cut the same way (δH). The forward solve
// y_i = L⁻¹ h_i fills below the band: a block of columns is solved until the rest of its solve,
// ||L_{>J}⁻¹ p||² with p the pending right-hand side, is provably below tol/4 of its value
// (||·||² ≤ ||p||²/λ_min(K̃), the Schur complements of K̃ being at least λ_min(K̃)).
// Error bound, relative to f (exact arithmetic), every term stated in BandedOaStats::error_bound:
//  - K̃:  |f − f̃| ≤ ||E||₂/(λ − ||E||₂) · sqrt(f f̃), ||E||₂ ≤ σ_max² times the sum of the
//         dropped correlations of one OA node with all others (Gershgorin), λ = min_j Rω/N_j ≤
//         λ_min(K); rho_cut is the largest decade (≤ 1e-12) that makes it ≤ tol/4;
//  - δH: |√f̃ − √f'| ≤ ||δH||_F/sqrt(λ − ||E||), ||δH||_F² ≤ rho_cut²·Σ_i b_i²σ_i²·Σ_j σ_j²;
//         checked after the solve (rho_cut lowered and the call repeated if above tol/4);
//  - the stopped solves: Σ tails ≤ tol/4 · f'.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "areabench/errors.hpp"
#include "areabench/oa/oa.hpp"
#include "dense_kernels.hpp"

namespace areabench::oa {

namespace {

constexpr int kBlock = 64;     // rows per block of the band factor
constexpr int kChunk = 64;     // SVP points per column block of the solve

struct BandedWorkspace {
  std::vector<int> order, count, ir, iz, first, row0;
  std::vector<double> sig, noise;
  std::vector<long> panel_off;
  std::vector<int> panel_ld;
  std::vector<double> panels, window, Wt, S, X, acc, tail, zsuffix, rsuffix;
  std::vector<int> cols;
  template <class T>
  static T* grow(std::vector<T>& v, size_t n) {
    if (v.size() < n) v.resize(n);
    return v.data();
  }
};

BandedWorkspace& banded_workspace() {
  thread_local BandedWorkspace ws;
  return ws;
}

}  // namespace

double OaModel::banded_reduction(const DataSet& d, const Eigen::VectorXd& b_diag, Eigen::VectorXd* ur,
                                 BandedOaStats* st) const {
  const int n = size(), m = static_cast<int>(d.size());
  if (ur) ur->setZero(n);
  if (st) *st = BandedOaStats{};
  if (m == 0) return 0.0;
  BandedWorkspace& ws = banded_workspace();
  const double tol = opts_.tol;
  const auto bw = [&](int i) { return b_diag.size() ? b_diag[i] : 1.0; };

  // Data sorted by range index (stable): f is invariant under a permutation of the data.
  // (a counting sort: stable, and no allocation once the buffers are warm)
  ws.order.resize(m);
  ws.count.assign(grid_.nr() + 1, 0);
  for (const Datum& x : d) ++ws.count[grid_.ir(x.node) + 1];
  for (int k = 0; k < grid_.nr(); ++k) ws.count[k + 1] += ws.count[k];
  for (int j = 0; j < m; ++j) ws.order[ws.count[grid_.ir(d[j].node)]++] = j;
  ws.ir.resize(m), ws.iz.resize(m), ws.sig.resize(m), ws.noise.resize(m);
  double lambda = HUGE_VAL, sig_max = 0, sum_sig2_data = 0;
  int iz_min = grid_.nz(), iz_max = 0;
  for (int j = 0; j < m; ++j) {
    const Datum& x = d[ws.order[j]];
    ws.ir[j] = grid_.ir(x.node), ws.iz[j] = grid_.iz(x.node), ws.sig[j] = node_sigma_[x.node];
    ws.noise[j] = noise_variance(x);
    lambda = std::min(lambda, ws.noise[j]);
    sig_max = std::max(sig_max, ws.sig[j]);
    sum_sig2_data += ws.sig[j] * ws.sig[j];
    iz_min = std::min(iz_min, ws.iz[j]), iz_max = std::max(iz_max, ws.iz[j]);
  }
  if (!(lambda > 0) || !std::isfinite(sig_max))
    throw NotPositiveDefinite("Cov(d', d') (Eq. 5.15) is not positive definite (check that Rω > 0, σ >= 0 and the grids are finite)");
  double sum_b2s2 = 0;
  for (int i = 0; i < n; ++i) sum_b2s2 += bw(i) * bw(i) * sigma_[i] * sigma_[i];

  // ||E||₂ ≤ σ_max² · e(rho_cut) (Gershgorin over one row; the data are distinct OA nodes):
  //   e = Σ_{Δr} rr(Δr) · Σ_{Δz : rr(Δr) rz(Δz) < rho_cut} rz(Δz), over every grid offset,
  // independent of m; rho_cut is lowered by decades until σ_max² e ≤ tol/4 · λ.
  const int nr = grid_.nr(), nzg = grid_.nz();
  std::vector<double>& zs = ws.zsuffix;  // zs[k] = Σ_{k' ≥ k} rz(k')
  zs.assign(nzg + 1, 0.0);
  for (int k = nzg - 1; k >= 0; --k) zs[k] = zs[k + 1] + rz_oa_[k];
  std::vector<double>& rs_ = ws.rsuffix;  // rs_[k] = Σ_{k' ≥ k} rr(k')
  rs_.assign(nr + 1, 0.0);
  for (int k = nr - 1; k >= 0; --k) rs_[k] = rs_[k + 1] + rr_oa_[k];
  auto row_bound = [&](double cut) {
    double e = 0;
    for (int dr = 0; dr < nr; ++dr) {
      if (rr_oa_[dr] < cut) {  // this and every farther range offset: all depths dropped
        e += (dr == 0 ? 2 * rs_[0] - rr_oa_[0] : 2 * rs_[dr]) * (2 * zs[0] - rz_oa_[0]);
        break;
      }
      const double t = cut / rr_oa_[dr];  // depth offsets with rz < t are dropped
      // rz is decreasing in k: the dropped offsets are k ≥ k0 (both signs; k = 0 only if 1 < t).
      const int k0 = static_cast<int>(std::partition_point(rz_oa_.begin(), rz_oa_.end(), [t](double v) { return v >= t; }) - rz_oa_.begin());
      const double z = k0 == 0 ? 2 * zs[0] - rz_oa_[0] : 2 * zs[k0];
      e += (dr == 0 ? 1.0 : 2.0) * rr_oa_[dr] * z;
    }
    return e;
  };
  double rho_cut = 1e-12;
  if (sig_max > 0)
    while (rho_cut > 1e-300 && sig_max * sig_max * row_bound(rho_cut) > tol * lambda / 4) rho_cut *= 0.1;
  const double Lr = inst_->svp.Lr_m;
  for (int attempt = 0;; ++attempt) {
    const double E = sig_max * sig_max * row_bound(rho_cut);
    const double lam = lambda - E;  // ≤ λ_min(K̃) and of its Schur complements
    const double r_cut = Lr * std::sqrt(2.0 * std::log(1.0 / rho_cut));
    int kr = 0;
    while (kr + 1 < grid_.nr() && rr_oa_[kr + 1] >= rho_cut) ++kr;

    // Row envelope: first(j) = the first datum k ≤ j with ρ(k, j) ≥ rho_cut, then made
    // non-decreasing (suffix minimum) so that the band is a set of row blocks.
    ws.first.resize(m);
    for (int j = 0, lo = 0; j < m; ++j) {
      while (ws.ir[lo] < ws.ir[j] - kr) ++lo;
      int k = lo;
      while (k < j && rr_oa_[ws.ir[j] - ws.ir[k]] * rz_oa_[std::abs(ws.iz[j] - ws.iz[k])] < rho_cut) ++k;
      ws.first[j] = k;
    }
    for (int j = m - 2; j >= 0; --j) ws.first[j] = std::min(ws.first[j], ws.first[j + 1]);
    const int nb = (m + kBlock - 1) / kBlock;
    ws.row0.resize(nb), ws.panel_off.resize(nb + 1), ws.panel_ld.resize(nb);
    int maxband = 0;
    ws.panel_off[0] = 0;
    for (int J = 0; J < nb; ++J) {
      const int s = J * kBlock, e = std::min(m, s + kBlock);
      ws.row0[J] = ws.first[s];
      ws.panel_ld[J] = e - ws.row0[J];
      maxband = std::max(maxband, e - ws.row0[J]);
      ws.panel_off[J + 1] = ws.panel_off[J] + static_cast<long>(e - s) * ws.panel_ld[J];
    }
    auto kt = [&](int a, int b) {  // K̃(a, b), a ≤ b in the sorted order, no noise
      return a >= ws.first[b] ? ws.sig[a] * ws.sig[b] * rr_oa_[std::abs(ws.ir[a] - ws.ir[b])] * rz_oa_[std::abs(ws.iz[a] - ws.iz[b])]
                              : 0.0;
    };

    // Band Cholesky, block by block, in a sliding window of the factor (column-major, cap x cap,
    // rows/columns [base, top)); each finished block row is copied to its panel (row-major).
    const long cap = maxband + 4L * kBlock;  // a shift (maxband² copies) every 4 blocks at most
    double* Lw = BandedWorkspace::grow(ws.window, static_cast<size_t>(cap * cap));
    double* panels = BandedWorkspace::grow(ws.panels, static_cast<size_t>(ws.panel_off[nb]));
    int base = 0, top = 0;
    for (int J = 0; J < nb; ++J) {
      const int s = J * kBlock, e = std::min(m, s + kBlock), r0 = ws.row0[J];
      const int ma = s - r0, mb = e - s;
      if (e - base > cap) {  // shift the window so that it starts at r0
        const int off = r0 - base, cnt = top - r0;
        for (int c = 0; c < cnt; ++c) std::memmove(Lw + c * cap, Lw + (c + off) * cap + off, sizeof(double) * cnt);
        base = r0;
      }
      double* W = BandedWorkspace::grow(ws.Wt, static_cast<size_t>(ma) * mb);
      for (int i = 0; i < ma; ++i)
        for (int j = 0; j < mb; ++j) W[static_cast<long>(i) * mb + j] = kt(r0 + i, s + j);
      const long off = r0 - base;
      if (ma > 0) kern::trsm_lower_rows(ma, mb, Lw + off + off * cap, 1, cap, W, mb, false);
      double* S = BandedWorkspace::grow(ws.S, static_cast<size_t>(mb) * mb);
      for (int i = 0; i < mb; ++i)
        for (int j = 0; j < mb; ++j)
          S[static_cast<long>(i) * mb + j] = (i <= j ? kt(s + i, s + j) : kt(s + j, s + i)) + (i == j ? ws.noise[s + i] : 0.0);
      if (ma > 0) kern::gemm_sub(mb, mb, ma, W, 1, mb, W, mb, S, mb);
      if (!kern::cholesky_upper_rows(mb, S, mb))
        throw NotPositiveDefinite("Schur complement of Cov(d', d') (Eq. 5.15) is not positive definite");
      const long rs = s - base, c0 = r0 - base;
      for (int j = 0; j < ma; ++j)
        for (int i = 0; i < mb; ++i) Lw[(rs + i) + (c0 + j) * cap] = W[static_cast<long>(j) * mb + i];
      for (int j = 0; j < mb; ++j)
        for (int i = j; i < mb; ++i) Lw[(rs + i) + (rs + j) * cap] = S[static_cast<long>(j) * mb + i];
      top = e;
      double* P = panels + ws.panel_off[J];
      const int ld = ws.panel_ld[J];
      for (int i = 0; i < mb; ++i) {
        double* row = P + static_cast<long>(i) * ld;
        const int diag = ma + i;
        for (int c = 0; c <= diag; ++c) row[c] = Lw[(rs + i) + (c0 + c) * cap];
        for (int c = diag + 1; c < ld; ++c) row[c] = 0.0;
      }
    }

    // SVP points within the depth cut of the data's depth range (the others have every entry
    // of h_i below rho_cut and count in the δH bound).
    ws.cols.clear();
    const double zlo = iz_min * grid_.dz(), zhi = iz_max * grid_.dz();
    const double z_cut = inst_->svp.Lz_m * std::sqrt(2.0 * std::log(1.0 / rho_cut));
    for (int i = 0; i < n; ++i) {
      const double z = svp_depth(i);
      if (z < zlo - z_cut || z > zhi + z_cut || sigma_[i] == 0 || bw(i) == 0) continue;
      ws.cols.push_back(i);
    }
    const int nc = static_cast<int>(ws.cols.size());
    double* acc = BandedWorkspace::grow(ws.acc, static_cast<size_t>(nc));
    std::fill(acc, acc + nc, 0.0);
    long long rows_solved = 0;
    size_t x_peak = 0;
    const double dr = grid_.dr();
    const double tail_tol = tol / 4;
    for (int ca = 0; ca < nc; ca += kChunk) {
      const int w = std::min(kChunk, nc - ca);
      const int* cols = ws.cols.data() + ca;
      double rmin = HUGE_VAL, rmax = -HUGE_VAL;
      for (int c = 0; c < w; ++c) rmin = std::min(rmin, svp_range(cols[c])), rmax = std::max(rmax, svp_range(cols[c]));
      // Support rows [rs, re): data within r_cut in range of some point of the block.
      const int rs = static_cast<int>(std::lower_bound(ws.ir.begin(), ws.ir.end(), static_cast<int>(std::ceil((rmin - r_cut) / dr - 1e-9))) - ws.ir.begin());
      const int re = static_cast<int>(std::upper_bound(ws.ir.begin(), ws.ir.end(), static_cast<int>(std::floor((rmax + r_cut) / dr + 1e-9))) - ws.ir.begin());
      if (rs >= re) continue;
      const int Jf = rs / kBlock, Jl = (re - 1) / kBlock;
      const int x0 = Jf * kBlock;  // first row of the buffer
      int init_blocks = Jf;        // blocks [Jf, init_blocks) hold their right-hand side
      auto init = [&](int J) {
        while (init_blocks <= J) {
          const int s = init_blocks * kBlock, e = std::min(m, s + kBlock);
          const size_t need = static_cast<size_t>(e - x0) * w;
          if (need > x_peak) x_peak = need;
          double* X = BandedWorkspace::grow(ws.X, need);
          for (int j = s; j < e; ++j) {
            double* row = X + static_cast<long>(j - x0) * w;
            if (j < rs || j >= re) {
              std::fill(row, row + w, 0.0);
              continue;
            }
            const double* cr = rr_svp_oa_.data() + static_cast<long>(ws.ir[j]) * rr_svp_oa_.rows();
            const double* cz = rz_svp_oa_.data() + static_cast<long>(ws.iz[j]) * rz_svp_oa_.rows();
            for (int c = 0; c < w; ++c) {
              const int i = cols[c];
              row[c] = sigma_[i] * ws.sig[j] * cr[idx_r_[i]] * cz[idx_z_[i]];
            }
          }
          ++init_blocks;
        }
      };
      double* ac = acc + ca;
      for (int J = Jf; J < nb; ++J) {
        init(J);
        const int s = J * kBlock, e = std::min(m, s + kBlock), mb = e - s;
        double* XJ = ws.X.data() + static_cast<long>(s - x0) * w;
        const double* P = panels + ws.panel_off[J];
        kern::trsm_lower_rows(mb, w, P + (s - ws.row0[J]), ws.panel_ld[J], 1, XJ, w, false);
        for (int r = 0; r < mb; ++r)
          for (int c = 0; c < w; ++c) ac[c] += XJ[static_cast<long>(r) * w + c] * XJ[static_cast<long>(r) * w + c];
        rows_solved += mb;
        int Jend = J + 1;  // blocks (J, Jend) couple to block J
        for (; Jend < nb && ws.row0[Jend] < e; ++Jend) {
          init(Jend);
          XJ = ws.X.data() + static_cast<long>(s - x0) * w;  // init may have moved the buffer
          const int q0 = std::max(s, ws.row0[Jend]);
          const int s2 = Jend * kBlock, mb2 = std::min(m, s2 + kBlock) - s2;
          kern::gemm_sub(mb2, w, e - q0, panels + ws.panel_off[Jend] + (q0 - ws.row0[Jend]), ws.panel_ld[Jend], 1,
                         XJ + static_cast<long>(q0 - s) * w, w, ws.X.data() + static_cast<long>(s2 - x0) * w, w);
        }
        if (J < Jl) continue;
        // Past the support: the rest of each solve is ||L_{>J}⁻¹ p||² ≤ ||p||²/lam, p = the
        // pending rows of the coupled blocks (the later rows have a zero right-hand side).
        const int pe = std::min(m, Jend * kBlock);
        double* tl = BandedWorkspace::grow(ws.tail, static_cast<size_t>(w));
        std::fill(tl, tl + w, 0.0);
        for (int r = e; r < pe; ++r) {
          const double* row = ws.X.data() + static_cast<long>(r - x0) * w;
          for (int c = 0; c < w; ++c) tl[c] += row[c] * row[c];
        }
        bool done = true;
        for (int c = 0; c < w && done; ++c) done = tl[c] <= tail_tol * lam * ac[c];
        if (done) break;
      }
    }
    double f = 0;
    for (int c = 0; c < nc; ++c) f += bw(ws.cols[c]) * bw(ws.cols[c]) * acc[c];
    // δH: the dropped entries of the h_i, each below rho_cut·σ_i σ_j.
    const double dH = rho_cut * std::sqrt(sum_b2s2 * sum_sig2_data / lam);
    const double relH = f > 0 ? dH * (2 * std::sqrt(f) + dH) / f : (dH > 0 ? HUGE_VAL : 0.0);
    if (relH > tol / 4 && attempt < 3 && rho_cut > 1e-290) {
      rho_cut = std::max(rho_cut * 1e-20, 1e-300);
      continue;
    }
    if (ur)
      for (int c = 0; c < nc; ++c) (*ur)[ws.cols[c]] = acc[c];
    if (st) {
      st->rho_cut = rho_cut;
      st->range_cut_m = r_cut;
      st->error_bound = E / lam + relH + tail_tol;
      st->band_rows = maxband;
      st->columns = nc;
      st->rows_solved = rows_solved;
      st->bytes = 8.0 * (static_cast<double>(ws.panel_off[nb]) + static_cast<double>(cap) * cap +
                         static_cast<double>(maxband) * kBlock + kBlock * kBlock + static_cast<double>(x_peak) + nc) +
                  4.0 * 6 * m;
    }
    return f;
  }
}

}  // namespace areabench::oa
