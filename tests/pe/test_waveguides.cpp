// Range-independent waveguides against normal-mode sums (Jensen et al., Computational Ocean
// Acoustics, ch. 5; thesis Eq. 5.31-5.35), plus convergence and reciprocity.
//
// Reference: p(r,z) = i/(4ρ(zs)) Σ_m φm(zs) φm(z) H0(krm r) with ∫φm²/ρ dz = 1 and the far-field
// Hankel function, normalised to RAM's convention |p| = 1 at 1 m, TL = -20·log10(4π|p|).
// Mask ("away from interference nulls"): a point is compared only where the coherent reference
// TL is no more than kNullMarginDb above the incoherent mode-sum TL (Σ over |terms|²); deep
// nulls, where TL changes by many dB per metre, are excluded. kNullMarginDb = 3.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <functional>
#include <numbers>
#include <vector>

#include "areabench/pe/solver.hpp"

namespace pe = areabench::pe;
using cplx = std::complex<double>;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kNullMarginDb = 3.0;

struct Mode {
  double kr;                          // horizontal wavenumber, 1/m
  std::function<double(double)> phi;  // normalised depth function
};

struct ModeTl {
  double coherent, incoherent;
};

ModeTl mode_tl(const std::vector<Mode>& modes, double rho_s, double zs, double z, double r) {
  cplx sum = 0.0;
  double inc = 0.0;
  for (const Mode& m : modes) {
    const cplx t = m.phi(zs) * m.phi(z) * std::sqrt(2.0 / (kPi * m.kr * r)) * std::exp(cplx(0.0, m.kr * r));
    sum += t;
    inc += std::norm(t);
  }
  const double scale = kPi / rho_s;  // 4π · 1/(4ρ)
  return {-20.0 * std::log10(scale * std::abs(sum)), -10.0 * std::log10(scale * scale * inc)};
}

// Pressure-release surface; bottom: "pressure_release" or "rigid" at depth D, constant c.
std::vector<Mode> ideal_modes(double f, double c, double D, bool rigid) {
  std::vector<Mode> modes;
  const double k = 2.0 * kPi * f / c;
  for (int m = 1;; ++m) {
    const double kz = (rigid ? (m - 0.5) : m) * kPi / D;
    if (kz >= k) break;
    modes.push_back({std::sqrt(k * k - kz * kz),
                     [kz, D](double z) { return std::sqrt(2.0 / D) * std::sin(kz * z); }});
  }
  return modes;
}

// Pekeris: water (c1, ρ1 = 1) over a fluid half-space (c2 > c1, ρ2); trapped modes only, found
// by bracketing and bisection of G(kz) = ρ1·γ·sin(kz D) + ρ2·kz·cos(kz D), γ = sqrt(k1²-kz²-k2²).
std::vector<Mode> pekeris_modes(double f, double c1, double c2, double rho2, double D) {
  const double w = 2.0 * kPi * f, k1 = w / c1, k2 = w / c2;
  const double kz_max = std::sqrt(k1 * k1 - k2 * k2);
  auto gamma = [&](double kz) { return std::sqrt(std::max(0.0, k1 * k1 - kz * kz - k2 * k2)); };
  auto G = [&](double kz) { return gamma(kz) * std::sin(kz * D) + rho2 * kz * std::cos(kz * D); };
  std::vector<Mode> modes;
  const int n_scan = 20000;
  double a = kz_max * 1e-6, ga = G(a);
  for (int s = 1; s <= n_scan; ++s) {
    double b = kz_max * s / n_scan * (1.0 - 1e-12), gb = G(b);
    if (ga * gb < 0.0) {
      double lo = a, hi = b, glo = ga;
      for (int it = 0; it < 200; ++it) {
        const double mid = 0.5 * (lo + hi), gm = G(mid);
        if (gm * glo <= 0.0) {
          hi = mid;
        } else {
          lo = mid;
          glo = gm;
        }
      }
      const double kz = 0.5 * (lo + hi), g = gamma(kz);
      if (g > 1e-9) {
        const double s2 = std::sin(kz * D);
        const double norm = D / 2.0 - std::sin(2.0 * kz * D) / (4.0 * kz) + s2 * s2 / (2.0 * g * rho2);
        const double amp = 1.0 / std::sqrt(norm);
        modes.push_back({std::sqrt(k1 * k1 - kz * kz), [=](double z) {
                           return z <= D ? amp * std::sin(kz * z) : amp * s2 * std::exp(-g * (z - D));
                         }});
      }
    }
    a = b;
    ga = gb;
  }
  return modes;
}

pe::Problem base_problem(double f, double zs, double rmax, double dr, double zmax, double dz, int np) {
  pe::Problem p;
  auto& c = p.config;
  c.frequency_hz = f;
  c.source_depth_m = zs;
  c.receiver_depth_m = zs;
  c.max_range_m = rmax;
  c.dr_m = dr;
  c.max_depth_m = zmax;
  c.dz_m = dz;
  c.plot_max_depth_m = zmax;
  c.c0_mps = 1500.0;
  c.pade_terms = np;
  c.stability_constraints = 1;
  c.stability_range_m = 0.0;
  return p;
}

struct Comparison {
  double mean_abs = 0.0, max_abs = 0.0;
  int n_used = 0, n_total = 0;
};

Comparison compare(const pe::Problem& p, const std::vector<Mode>& modes, double rho_s,
                   const std::vector<double>& depths, double r_min) {
  pe::Solver solver(p);
  pe::OutputRequest req;
  req.ram_line = false;
  for (double r = r_min; r <= p.config.max_range_m + 1e-9; r += 50.0) req.receiver_ranges_m.push_back(r);
  req.receiver_depths_m = depths;
  const pe::Result res = solver.run(req);
  Comparison c;
  for (std::size_t d = 0; d < depths.size(); ++d)
    for (std::size_t k = 0; k < req.receiver_ranges_m.size(); ++k) {
      ++c.n_total;
      const ModeTl ref = mode_tl(modes, rho_s, p.config.source_depth_m, depths[d], req.receiver_ranges_m[k]);
      if (ref.coherent > ref.incoherent + kNullMarginDb) continue;
      const double e = std::abs(res.tl_db(d, k) - ref.coherent);
      c.mean_abs += e;
      c.max_abs = std::max(c.max_abs, e);
      ++c.n_used;
    }
  c.mean_abs /= std::max(1, c.n_used);
  return c;
}

void report(const char* name, const Comparison& c) {
  std::printf("%s: mean |dTL| %.4f dB, max %.4f dB over %d of %d points (mask %.0f dB)\n", name, c.mean_abs,
              c.max_abs, c.n_used, c.n_total, kNullMarginDb);
}

void uniform_medium(pe::Problem& p, double c_water, double D_bathy, double cb, double rhob,
                    pe::DepthProfile attn) {
  p.environment.bathymetry = {{0.0, D_bathy}};
  pe::RangeProfiles s;
  s.water_c = {{0.0, c_water}};
  s.seabed_c = {{0.0, cb}};
  s.seabed_rho = {{0.0, rhob}};
  s.seabed_attn = std::move(attn);
  p.environment.profiles = {s};
}

// The Galerkin scheme puts the water/seabed interface halfway between the last water point
// (I = iz, depth (iz-1)·dz = floor(zb/dz)·dz) and the first seabed point (RAM 1.5), so the
// mode references for a seabed at zb use D = floor(zb/dz)·dz + dz/2.
double effective_depth(double zb, double dz) { return std::floor(zb / dz + 1e-9) * dz + 0.5 * dz; }

// Ideal waveguide, pressure-release bottom: the grid bottom (nz+1)·dz = D is the bottom boundary
// (the bathymetry lies below the grid; the single seabed point nz+1 gets the water's
// properties). 36 Hz, D = 100 m: 4 modes, the steepest at 56°.
pe::Problem ideal_pr_problem(double dz, double dr) {
  pe::Problem p = base_problem(36.0, 36.0, 10000.0, dr, 100.0, dz, 8);
  uniform_medium(p, 1500.0, 1e4, 1500.0, 1.0, {{0.0, 0.0}});
  return p;
}

TEST(IdealWaveguide, PressureReleaseBottomMatchesModeSum) {
  const pe::Problem p = ideal_pr_problem(0.1, 10.0);
  pe::Solver probe(p);
  ASSERT_NEAR((probe.grid().n - 1) * p.config.dz_m, 100.0, 1e-9);
  const auto modes = ideal_modes(36.0, 1500.0, 100.0, false);
  ASSERT_EQ(modes.size(), 4u);
  const Comparison cmp = compare(p, modes, 1.0, {20.0, 50.0, 73.0}, 1000.0);
  report("ideal pressure-release (dz 0.1, dr 10)", cmp);
  EXPECT_GT(cmp.n_used, cmp.n_total / 2);
  EXPECT_LE(cmp.max_abs, 0.5);
  EXPECT_LE(cmp.mean_abs, 0.05);
}

TEST(IdealWaveguide, ErrorShrinksWithDz) {
  const auto modes = ideal_modes(36.0, 1500.0, 100.0, false);
  double prev = 1e9;
  for (double dz : {0.5, 0.25, 0.1}) {
    const Comparison cmp = compare(ideal_pr_problem(dz, 10.0), modes, 1.0, {20.0, 50.0, 73.0}, 1000.0);
    std::printf("ideal pressure-release dz %.2f: mean |dTL| %.4f dB, max %.4f dB\n", dz, cmp.mean_abs, cmp.max_abs);
    EXPECT_LT(cmp.mean_abs, 0.5 * prev);
    prev = cmp.mean_abs;
  }
}

// Ideal waveguide with a rigid bottom (thesis Eq. 5.31-5.35, kzm = (m-1/2)π/D), realised as a
// seabed 10^4 times denser than water with the water's sound speed. The density jump is
// resolved to first order in dz only, hence the fine grid. 32.25 Hz: 4 modes, steepest 54°.
TEST(IdealWaveguide, RigidBottomMatchesThesisModeSum) {
  const double f = 32.25, dz = 0.025, zb = 100.0;
  pe::Problem p = base_problem(f, 36.0, 10000.0, 5.0, 110.0, dz, 8);
  uniform_medium(p, 1500.0, zb, 1500.0, 1e4, {{0.0, 0.0}});
  const auto modes = ideal_modes(f, 1500.0, effective_depth(zb, dz), true);
  ASSERT_EQ(modes.size(), 4u);
  const Comparison cmp = compare(p, modes, 1.0, {20.0, 50.0, 73.0}, 1000.0);
  report("ideal rigid (dense seabed, dz 0.025, dr 5)", cmp);
  EXPECT_GT(cmp.n_used, cmp.n_total / 2);
  EXPECT_LE(cmp.max_abs, 0.5);
  EXPECT_LE(cmp.mean_abs, 0.15);
}

// Pekeris: 50 Hz, water 1500 m/s over 100 m of water, half-space 1700 m/s, 1.5 g/cm³, lossless
// down to 200 m, then RAM's absorbing ramp to 10 dB/λ at 380 m; grid to 400 m. Ranges from
// 3 km on (30 water depths), where the leaky continuum the mode sum omits has died out.
pe::Problem pekeris_problem(double dz, double dr, double zs) {
  pe::Problem p = base_problem(50.0, zs, 10000.0, dr, 400.0, dz, 8);
  uniform_medium(p, 1500.0, 100.0, 1700.0, 1.5, pe::ram_absorbing_layer(0.0, 200.0, 380.0));
  return p;
}

TEST(Pekeris, MatchesTrappedModeSum) {
  const double dz = 0.1;
  const auto modes = pekeris_modes(50.0, 1500.0, 1700.0, 1.5, effective_depth(100.0, dz));
  ASSERT_EQ(modes.size(), 3u);
  const Comparison cmp = compare(pekeris_problem(dz, 5.0, 40.0), modes, 1.0, {30.0, 60.0, 90.0}, 3000.0);
  report("Pekeris (dz 0.1, dr 5)", cmp);
  EXPECT_GT(cmp.n_used, cmp.n_total / 2);
  EXPECT_LE(cmp.max_abs, 0.5);
  EXPECT_LE(cmp.mean_abs, 0.06);
}

TEST(Pekeris, ErrorShrinksWithDrAndDz) {
  const double steps[][2] = {{0.5, 25.0}, {0.25, 10.0}, {0.1, 5.0}};
  double prev = 1e9;
  for (const auto& s : steps) {
    const auto modes = pekeris_modes(50.0, 1500.0, 1700.0, 1.5, effective_depth(100.0, s[0]));
    const Comparison cmp = compare(pekeris_problem(s[0], s[1], 40.0), modes, 1.0, {30.0, 60.0, 90.0}, 3000.0);
    std::printf("Pekeris dz %.2f dr %.0f: mean |dTL| %.4f dB, max %.4f dB\n", s[0], s[1], cmp.mean_abs,
                cmp.max_abs);
    EXPECT_LT(cmp.mean_abs, prev);
    prev = cmp.mean_abs;
  }
}

// Reciprocity: TL from za to zb equals TL from zb to za in a range-independent guide with a
// downward-refracting water profile (both depths in the water).
TEST(Pekeris, Reciprocity) {
  const double za = 25.0, zb = 70.0;
  auto tl_at = [](double zs, double zr) {
    pe::Problem p = pekeris_problem(0.25, 10.0, zs);
    p.environment.profiles[0].water_c = {{0.0, 1520.0}, {30.0, 1515.0}, {60.0, 1490.0}, {100.0, 1485.0}};
    pe::Solver s(p);
    pe::OutputRequest req;
    req.ram_line = false;
    for (double r = 1000.0; r <= 10000.0; r += 50.0) req.receiver_ranges_m.push_back(r);
    req.receiver_depths_m = {zr};
    return s.run(req).tl_db;
  };
  const Eigen::MatrixXd ab = tl_at(za, zb), ba = tl_at(zb, za);
  double mean = 0.0, worst = 0.0, tl_mean = 0.0;
  for (Eigen::Index k = 0; k < ab.cols(); ++k) {
    const double e = std::abs(ab(0, k) - ba(0, k));
    mean += e;
    worst = std::max(worst, e);
    tl_mean += ab(0, k);
  }
  mean /= ab.cols();
  std::printf("reciprocity: mean |TL(a->b) - TL(b->a)| %.2e dB, max %.2e dB (mean TL %.1f dB)\n", mean, worst,
              tl_mean / ab.cols());
  EXPECT_LE(worst, 0.05);
}

}  // namespace
