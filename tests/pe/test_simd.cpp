// The AVX2 factorisation kernel of StageMatrices (two Padé stages per register) is bit-identical
// to the portable code: a full range-dependent march with an odd and an even number of Padé
// terms gives the same TL, TLr and envelope bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "areabench/pe/solver.hpp"

namespace pe = areabench::pe;

namespace {

pe::Problem field_problem(int pade_terms) {
  pe::Problem p;
  auto& c = p.config;
  c.frequency_hz = 100.0;
  c.source_depth_m = 40.0;
  c.receiver_depth_m = 40.0;
  c.max_range_m = 4000.0;
  c.dr_m = 10.0;
  c.max_depth_m = 300.0;
  c.dz_m = 0.5;
  c.plot_max_depth_m = 150.0;
  c.c0_mps = 1500.0;
  c.pade_terms = pade_terms;
  c.stability_constraints = 1;
  p.environment.bathymetry = {{0.0, 100.0}, {2500.0, 100.0}, {4000.0, 140.0}};  // the seabed index moves
  pe::RangeProfiles s;
  s.seabed_c = {{0.0, 1650.0}, {50.0, 1750.0}};
  s.seabed_rho = {{0.0, 1.7}};
  s.seabed_attn = pe::ram_absorbing_layer(0.3, 200.0, 280.0);
  p.environment.profiles = {s};
  // Range-dependent thermocline on a 1 km x 5 m grid: every step re-factors the water rows.
  pe::SoundSpeedGrid g;
  for (int i = 0; i <= 4; ++i) g.ranges_m.push_back(1000.0 * i);
  for (int j = 0; j <= 30; ++j) g.depths_m.push_back(5.0 * j);
  for (double r : g.ranges_m)
    for (double z : g.depths_m)
      g.c_mps.push_back(1490.0 + 20.0 / (1.0 + std::exp((z - 25.0 - r / 500.0) / 4.0)) + 0.017 * z +
                        0.3 * std::sin(0.37 * z + r / 700.0));
  p.environment.water_field = std::move(g);
  return p;
}

template <class M>
bool same_bits(const M& a, const M& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(*a.data()) * a.size()) == 0;
}

}  // namespace

TEST(PeSimd, FactorisationKernelIsBitIdenticalToPortable) {
  for (int np : {5, 6}) {
    pe::Solver simd(field_problem(np)), portable(field_problem(np));
    simd.set_portable(false);
    portable.set_portable(true);
    if (simd.stage_matrices().portable()) GTEST_SKIP() << "no AVX2 on this CPU: only the portable kernel exists";
    pe::OutputRequest req;
    for (double r = 500.0; r <= 4000.0; r += 250.0) req.receiver_ranges_m.push_back(r);
    req.receiver_depths_m = {10.0, 40.0, 90.0};
    req.range_average_alpha = 0.1;
    const pe::Result a = simd.run(req), b = portable.run(req);
    EXPECT_TRUE(same_bits(a.tl_db, b.tl_db)) << "np = " << np;
    EXPECT_TRUE(same_bits(a.tlr_db, b.tlr_db)) << "np = " << np;
    EXPECT_TRUE(same_bits(a.line_tl_db, b.line_tl_db)) << "np = " << np;
    EXPECT_TRUE(same_bits(simd.envelope(), portable.envelope())) << "np = " << np;
    // Not trivially equal: the field is non-zero and range dependent.
    EXPECT_GT(a.tl_db.maxCoeff() - a.tl_db.minCoeff(), 5.0);
  }
}
