#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "areabench/limits.hpp"
#include "areabench/pe/input.hpp"
#include "num.hpp"

namespace areabench::pe {
namespace {

[[noreturn]] void fail(const std::string& field, double value, const std::string& expected) {
  std::ostringstream os;
  os << field << " = " << value << ": expected " << expected;
  throw std::invalid_argument(os.str());
}

void require_positive(const std::string& field, double v) {
  if (!std::isfinite(v) || !(v > 0.0)) fail(field, v, "a finite value > 0");
}

// Checks a profile and folds its minimum into vmin (when speed is true).
void check_profile(const std::string& name, const DepthProfile& p, bool positive, double& vmin, bool speed) {
  if (p.empty()) throw std::invalid_argument(name + ": expected at least one (depth, value) point");
  for (std::size_t k = 0; k < p.size(); ++k) {
    const std::string at = name + "[" + std::to_string(k) + "]";
    if (!std::isfinite(p[k].z_m) || p[k].z_m < 0.0) fail(at + ".z_m", p[k].z_m, "a depth >= 0 m");
    if (k > 0 && !(p[k].z_m > p[k - 1].z_m))
      fail(at + ".z_m", p[k].z_m, "depths strictly increasing (previous " + detail::num(p[k - 1].z_m) + " m)");
    if (positive) {
      if (!std::isfinite(p[k].value) || !(p[k].value > 0.0)) fail(at + ".value", p[k].value, "> 0");
    } else if (!std::isfinite(p[k].value) || p[k].value < 0.0) {
      fail(at + ".value", p[k].value, ">= 0");
    }
    if (speed) vmin = std::min(vmin, p[k].value);
  }
}

}  // namespace

void validate(const Problem& problem) {
  const Config& c = problem.config;
  const Environment& e = problem.environment;
  require_positive("Config.frequency_hz", c.frequency_hz);
  require_positive("Config.dr_m", c.dr_m);
  require_positive("Config.dz_m", c.dz_m);
  require_positive("Config.max_depth_m", c.max_depth_m);
  require_positive("Config.c0_mps", c.c0_mps);
  if (!std::isfinite(c.max_range_m) || c.max_range_m < c.dr_m)
    fail("Config.max_range_m", c.max_range_m, "a finite range >= dr_m");
  if (c.max_range_m / c.dr_m > 1e8) fail("Config.max_range_m", c.max_range_m, "<= 1e8 range steps");
  if (c.pade_terms < 1 || c.pade_terms > kMaxPadeTerms)
    fail("Config.pade_terms", c.pade_terms, "1.." + std::to_string(kMaxPadeTerms));
  if (c.stability_constraints < 0 || c.stability_constraints > 2)
    fail("Config.stability_constraints", c.stability_constraints, "0, 1 or 2");
  if (c.stability_constraints > c.pade_terms)
    fail("Config.stability_constraints", c.stability_constraints,
         "<= pade_terms (each constraint is a zero of the degree-np numerator)");
  if (!std::isfinite(c.stability_range_m) || c.stability_range_m < 0.0)
    fail("Config.stability_range_m", c.stability_range_m, "a finite range >= 0 m");
  if (c.ndr < 1) fail("Config.ndr", c.ndr, ">= 1");
  if (c.ndz < 1) fail("Config.ndz", c.ndz, ">= 1");

  // A reference speed far from any sound speed makes the Padé system singular (RAM: k0 = 2πf/c0).
  if (!(c.c0_mps >= 300.0 && c.c0_mps <= 10000.0)) fail("Config.c0_mps", c.c0_mps, "a reference speed in [300, 10000] m/s");
  if (!(c.frequency_hz <= 1e6)) fail("Config.frequency_hz", c.frequency_hz, "at most 1e6 Hz");
  // A range step of more than 1000 wavelengths is outside what the rational approximation holds.
  if (!(c.dr_m * c.frequency_hz / c.c0_mps <= 1000.0))
    fail("Config.dr_m", c.dr_m, "at most 1000 wavelengths (c0 / frequency) per range step");
  const double zmax = c.max_depth_m, dz = c.dz_m;
  if (!(zmax / dz <= 1e7)) fail("Config.max_depth_m", zmax, "between 4·dz and 1e7·dz (grid of nz+2 points, nz >= 3)");
  const int nz = static_cast<int>(zmax / dz - 0.5);
  if (nz < 3) fail("Config.max_depth_m", zmax, "between 4·dz and 1e7·dz (grid of nz+2 points, nz >= 3)");
  // Memory and work of one march before anything is allocated (doubles: no overflow): per depth
  // point the Padé tridiagonals (np x 3 complex), the field and its history, the profiles; the
  // RAM tl.grid output (depths / ndz x steps / ndr); per step np tridiagonal solves.
  {
    const double steps = c.max_range_m / c.dr_m, pts = nz + 2.0, np = c.pade_terms;
    const double zplt = std::isfinite(c.plot_max_depth_m) ? std::max(0.0, c.plot_max_depth_m) : 0.0;
    const double grid_out = (zplt / dz / std::max(1, c.ndz) + 1) * (steps / std::max(1, c.ndr) + 1);
    std::string m = over_memory("the PE grid (" + std::to_string(nz) + " depth points, " + std::to_string(c.pade_terms) +
                                    " Pade terms) and its tl.grid output",
                                16.0 * pts * (4 * np + 16) + 8.0 * grid_out);
    if (!m.empty()) throw std::invalid_argument("Config.dz_m / Config.max_depth_m: expected " + m);
    m = over_work("one PE march (range steps x depth points x Pade terms)", steps * pts * np);
    if (!m.empty()) throw std::invalid_argument("Config.dr_m / Config.dz_m: expected " + m);
  }
  const double z_bottom = (nz + 1) * dz;  // pressure-release bottom of the grid
  if (!std::isfinite(c.plot_max_depth_m) || c.plot_max_depth_m < 0.0 || c.plot_max_depth_m > z_bottom + dz)
    fail("Config.plot_max_depth_m", c.plot_max_depth_m, "a depth in [0, " + detail::num(z_bottom) + "] m");
  if (!std::isfinite(c.receiver_depth_m) || c.receiver_depth_m < 0.0 || !(c.receiver_depth_m < z_bottom))
    fail("Config.receiver_depth_m", c.receiver_depth_m, "a depth in [0, " + detail::num(z_bottom) + ") m (inside the grid)");

  // Bathymetry.
  if (e.bathymetry.empty()) throw std::invalid_argument("Environment.bathymetry: expected at least one (range, depth) point");
  for (std::size_t k = 0; k < e.bathymetry.size(); ++k) {
    const auto& b = e.bathymetry[k];
    const std::string at = "Environment.bathymetry[" + std::to_string(k) + "]";
    if (k == 0 && b.range_m != 0.0) fail(at + ".range_m", b.range_m, "0 for the first point");
    if (k > 0 && !(b.range_m > e.bathymetry[k - 1].range_m)) fail(at + ".range_m", b.range_m, "ranges strictly increasing");
    if (!std::isfinite(b.range_m)) fail(at + ".range_m", b.range_m, "a finite range");
    // RAM 1.5 keeps at least one water point (iz >= 2), so a depth of 0 m (a wedge reaching the
    // shore) is a valid input.
    if (!std::isfinite(b.depth_m) || b.depth_m < 0.0) fail(at + ".depth_m", b.depth_m, ">= 0 m");
  }

  // Profiles.
  const bool has_field = !std::holds_alternative<std::monostate>(e.water_field);
  if (e.profiles.empty()) throw std::invalid_argument("Environment.profiles: expected at least one profile set (range 0)");
  double cmin = c.c0_mps;
  for (std::size_t k = 0; k < e.profiles.size(); ++k) {
    const auto& p = e.profiles[k];
    const std::string at = "Environment.profiles[" + std::to_string(k) + "]";
    if (k == 0 && p.range_m != 0.0) fail(at + ".range_m", p.range_m, "0 for the first set");
    if (k > 0 && !(p.range_m > e.profiles[k - 1].range_m)) fail(at + ".range_m", p.range_m, "ranges strictly increasing");
    if (!has_field) check_profile(at + ".water_c", p.water_c, true, cmin, true);
    check_profile(at + ".seabed_c", p.seabed_c, true, cmin, true);
    check_profile(at + ".seabed_rho", p.seabed_rho, true, cmin, false);
    check_profile(at + ".seabed_attn", p.seabed_attn, false, cmin, false);
  }
  if (const auto* g = std::get_if<SoundSpeedGrid>(&e.water_field)) {
    if (g->ranges_m.empty() || g->depths_m.empty())
      throw std::invalid_argument("SoundSpeedGrid: expected at least one range and one depth");
    for (std::size_t k = 1; k < g->ranges_m.size(); ++k)
      if (!(g->ranges_m[k] > g->ranges_m[k - 1]))
        fail("SoundSpeedGrid.ranges_m[" + std::to_string(k) + "]", g->ranges_m[k], "strictly increasing");
    for (std::size_t k = 1; k < g->depths_m.size(); ++k)
      if (!(g->depths_m[k] > g->depths_m[k - 1]))
        fail("SoundSpeedGrid.depths_m[" + std::to_string(k) + "]", g->depths_m[k], "strictly increasing");
    if (g->c_mps.size() != g->ranges_m.size() * g->depths_m.size())
      fail("SoundSpeedGrid.c_mps.size()", static_cast<double>(g->c_mps.size()),
           "ranges_m.size() * depths_m.size() = " + std::to_string(g->ranges_m.size() * g->depths_m.size()));
    for (std::size_t k = 0; k < g->c_mps.size(); ++k) {
      if (!std::isfinite(g->c_mps[k]) || !(g->c_mps[k] > 0.0))
        fail("SoundSpeedGrid.c_mps[" + std::to_string(k) + "]", g->c_mps[k], "a finite speed > 0 m/s");
      cmin = std::min(cmin, g->c_mps[k]);
    }
  } else if (const auto* f = std::get_if<SoundSpeedFunction>(&e.water_field)) {
    if (!*f) throw std::invalid_argument("Environment.water_field: empty SoundSpeedFunction");
  }

  const double lambda_min = cmin / c.frequency_hz;
  if (dz > lambda_min / kMaxDzPerWavelength)
    fail("Config.dz_m", dz,
         "<= lambda_min/" + std::to_string(static_cast<int>(kMaxDzPerWavelength)) + " = " +
             detail::num(lambda_min / kMaxDzPerWavelength) + " m (lambda_min = " + detail::num(lambda_min) + " m at " +
             detail::num(c.frequency_hz) + " Hz)");

  // Source: below the surface and inside the grid, as RAM 1.5 runs it. RAM puts the delta on
  // points is, is+1 (is = int(1 + zs/dz)); for zs < dz, is = 1 is the pressure-release surface
  // and only the share on point 2 enters. A source in the seabed is RAM's too.
  const double zs = c.source_depth_m;
  if (!std::isfinite(zs) || !(zs > 0.0)) fail("Config.source_depth_m", zs, "> 0 m (below the surface)");
  if (!(zs < nz * dz)) fail("Config.source_depth_m", zs, "inside the grid (< " + detail::num(nz * dz) + " m = nz·dz)");
}

DepthProfile ram_absorbing_layer(double seabed_attn_db, double z_start_m, double z_full_m, double max_attn_db) {
  if (!(z_full_m > z_start_m) || z_start_m < 0.0)
    throw std::invalid_argument("ram_absorbing_layer: expected 0 <= z_start_m < z_full_m");
  if (z_start_m == 0.0) return {{0.0, seabed_attn_db}, {z_full_m, max_attn_db}};
  return {{0.0, seabed_attn_db}, {z_start_m, seabed_attn_db}, {z_full_m, max_attn_db}};
}

}  // namespace areabench::pe
