#pragma once
// The PE benchmark case (RAM-test-like, scaled to a 1200 m grid): bathymetry 200 m at r = 0
// sloping to 400 m at 10 km, RAM's test water profile (1480, 1520, 1530 m/s at 0, 100, 400 m),
// seabed 1700 m/s, 1.5 g/cm³, 0.5 dB/λ to 800 m and an absorbing ramp to 10 dB/λ at 1100 m;
// source and receiver at 50 m, c0 = 1500 m/s, 6 Padé terms, 1 stability constraint.
#include "areabench/pe/solver.hpp"

namespace areabench::bench {

inline pe::Problem pe_shelf_problem(double frequency_hz, double dr_m, double dz_m, double max_range_m) {
  pe::Problem p;
  auto& c = p.config;
  c.frequency_hz = frequency_hz;
  c.source_depth_m = 50.0;
  c.receiver_depth_m = 50.0;
  c.max_range_m = max_range_m;
  c.dr_m = dr_m;
  c.max_depth_m = 1200.0;
  c.dz_m = dz_m;
  c.ndz = 1;
  c.plot_max_depth_m = 500.0;
  c.c0_mps = 1500.0;
  c.pade_terms = 6;
  c.stability_constraints = 1;
  c.stability_range_m = 0.0;
  p.environment.bathymetry = {{0.0, 200.0}, {10000.0, 400.0}};
  pe::RangeProfiles s;
  s.water_c = {{0.0, 1480.0}, {100.0, 1520.0}, {400.0, 1530.0}};
  s.seabed_c = {{0.0, 1700.0}};
  s.seabed_rho = {{0.0, 1.5}};
  s.seabed_attn = pe::ram_absorbing_layer(0.5, 800.0, 1100.0);
  p.environment.profiles = {s};
  return p;
}

}  // namespace areabench::bench
