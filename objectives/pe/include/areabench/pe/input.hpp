// Input value types of the split-step Padé PE (Collins, JASA 93, 1993; RAM 1.5 conventions).
//
// Depths z are measured downward from the sea surface (m); ranges r from the source (m).
// The computational grid has points z_I = (I-1)·dz, I = 1..nz+2, nz = int(zmax/dz - 0.5)
// (RAM 1.5); z_1 = 0 is a pressure-release surface and z_{nz+2} a pressure-release bottom of
// the grid. RAM 1.5 adds no absorbing layer of its own: the caller ramps the seabed attenuation
// over the lower part of the grid (RAM's test: 0.5 dB/λ to 500 m, 10 dB/λ at 700 m, grid to
// 1000 m). ram_absorbing_layer() builds such a ramp.
#pragma once

#include <functional>
#include <string>
#include <variant>
#include <vector>

namespace areabench::pe {

// One (depth, value) node of a piecewise-linear profile.
struct ProfilePoint {
  double z_m = 0.0;    // depth below the surface, m, >= 0
  double value = 0.0;  // unit depends on the profile (see RangeProfiles)
};
// Strictly increasing depths. Interpolated as RAM 1.5 does (zread): every node is snapped to the
// nearest grid point (I = int(1.5 + z/dz); a node landing on the previous node's point moves one
// point down), values are linear in grid index between nodes and constant above the first and
// below the last node (so a profile need not reach the bottom of the grid).
using DepthProfile = std::vector<ProfilePoint>;

// One RAM profile set. It governs every range step whose start range r satisfies
// r >= range_m, until the next set's range (RAM's "rp" update).
struct RangeProfiles {
  double range_m = 0.0;      // m; the first set must have range_m == 0
  DepthProfile water_c;      // water sound speed cw, m/s (> 0)
  DepthProfile seabed_c;     // seabed compressional speed cb, m/s (> 0)
  DepthProfile seabed_rho;   // seabed density, g/cm^3 (> 0); water density is 1
  DepthProfile seabed_attn;  // seabed attenuation, dB/wavelength (>= 0); water is lossless
};

// A point of the bathymetry polyline (linear interpolation; constant beyond the last point).
struct BathymetryPoint {
  double range_m = 0.0;  // m; first point at 0, strictly increasing
  double depth_m = 0.0;  // m, > 0; a seabed below the grid bottom means "all water"
};

// Water sound speed c(r, z) on a rectangular grid, bilinear in (r, z), constant outside the
// grid in both directions. c_mps is row-major: c_mps[ir * depths_m.size() + iz].
struct SoundSpeedGrid {
  std::vector<double> ranges_m;  // strictly increasing, m
  std::vector<double> depths_m;  // strictly increasing, m
  std::vector<double> c_mps;     // m/s, > 0, size ranges_m.size() * depths_m.size()
};

// Water sound speed as a callable c(r_m, z_m) -> m/s. Must be thread-compatible with the
// solver using it and return finite positive values (checked when evaluated).
using SoundSpeedFunction = std::function<double(double r_m, double z_m)>;

// Optional full 2-D water field replacing RangeProfiles::water_c. It is evaluated at every grid
// depth at the mid-range r + dr/2 of every range step (and at r = 0 for the self-starter), so
// the field is updated at every step.
using WaterField = std::variant<std::monostate, SoundSpeedGrid, SoundSpeedFunction>;

// Run parameters; names in brackets are RAM 1.5's.
struct Config {
  double frequency_hz = 0.0;       // [freq] Hz, > 0
  double source_depth_m = 0.0;     // [zs] m, 0 < zs < seabed depth at r = 0 and inside the grid
  double receiver_depth_m = 0.0;   // [zr] m, depth of the RAM tl.line output, inside the grid
  double max_range_m = 0.0;        // [rmax] m, >= dr; the march stops at the first k·dr >= rmax
  double dr_m = 0.0;               // [dr] range step, m, > 0
  int ndr = 1;                     // [ndr] tl.grid range decimation, >= 1
  double max_depth_m = 0.0;        // [zmax] grid depth, m (grid bottom at (nz+1)·dz)
  double dz_m = 0.0;               // [dz] m, > 0 and <= lambda_min / kMaxDzPerWavelength
  int ndz = 1;                     // [ndz] tl.grid depth decimation, >= 1
  double plot_max_depth_m = 0.0;   // [zmplt] deepest tl.grid depth, m, <= zmax
  double c0_mps = 1500.0;          // [c0] reference sound speed, m/s, > 0
  int pade_terms = 6;              // [np] 1..kMaxPadeTerms
  int stability_constraints = 1;   // [ns] 0, 1 or 2, <= np (numerator zeros at X = -3, -1.5)
  double stability_range_m = 0.0;  // [rs] constraints switched off for steps starting at r >= rs;
                                   // rs < dr keeps them on for the whole march (RAM 1.5)
};

inline constexpr int kMaxPadeTerms = 10;
// dz must not exceed lambda_min / 4, lambda_min = min sound speed / frequency: coarser grids
// give TL errors of many dB (RAM's own test uses lambda/16).
inline constexpr double kMaxDzPerWavelength = 4.0;

struct Environment {
  std::vector<BathymetryPoint> bathymetry;  // non-empty
  std::vector<RangeProfiles> profiles;      // non-empty, ranges strictly increasing from 0
  WaterField water_field;                   // if set, overrides every water_c profile
};

struct Problem {
  Config config;
  Environment environment;
};

// Throws std::invalid_argument naming the offending field and what was expected.
void validate(const Problem& problem);

// RAM-style absorbing layer: attenuation seabed_attn_db down to z_start_m, rising linearly to
// max_attn_db at z_full_m, constant below (RAM's test: 0.5, 500 m, 10 dB/λ, 700 m).
DepthProfile ram_absorbing_layer(double seabed_attn_db, double z_start_m, double z_full_m, double max_attn_db = 10.0);

}  // namespace areabench::pe
