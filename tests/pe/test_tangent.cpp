// Tangent-linear dTLr/dc against central finite differences (step 1e-3 m/s).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include "areabench/pe/solver.hpp"
#include "areabench/pe/tangent.hpp"

namespace pe = areabench::pe;

namespace {

pe::Problem small_problem() {
  pe::Problem p;
  auto& c = p.config;
  c.frequency_hz = 60.0;
  c.source_depth_m = 35.0;
  c.receiver_depth_m = 35.0;
  c.max_range_m = 3000.0;
  c.dr_m = 25.0;
  c.max_depth_m = 300.0;
  c.dz_m = 1.0;
  c.plot_max_depth_m = 100.0;
  c.c0_mps = 1500.0;
  c.pade_terms = 4;
  c.stability_constraints = 1;
  p.environment.bathymetry = {{0.0, 100.0}, {3000.0, 112.0}};  // sloping: the seabed index moves
  pe::RangeProfiles s;
  s.seabed_c = {{0.0, 1650.0}};
  s.seabed_rho = {{0.0, 1.7}};
  s.seabed_attn = pe::ram_absorbing_layer(0.4, 180.0, 290.0);
  p.environment.profiles = {s};
  pe::SoundSpeedGrid g;
  g.ranges_m = {0.0, 1000.0, 2000.0, 3000.0};
  g.depths_m = {0.0, 30.0, 60.0, 90.0, 120.0};
  for (double r : g.ranges_m)
    for (double z : g.depths_m) g.c_mps.push_back(1510.0 - 0.2 * z + 0.002 * r * (z > 20.0 && z < 70.0));
  p.environment.water_field = g;
  return p;
}

pe::OutputRequest receivers(double alpha) {
  pe::OutputRequest req;
  req.ram_line = false;
  req.receiver_ranges_m = {1500.0, 2000.0, 2500.0, 2900.0};
  req.receiver_depths_m = {20.0, 50.0, 80.0};
  req.range_average_alpha = alpha;
  return req;
}

void check_against_fd(double alpha) {
  const pe::Problem p = small_problem();
  const pe::OutputRequest req = receivers(alpha);
  const auto t0 = std::chrono::steady_clock::now();
  const pe::TlJacobian jac = pe::tl_jacobian(p, req);
  const auto t1 = std::chrono::steady_clock::now();

  pe::Solver s(p);
  const pe::Result base = s.run(req);
  const Eigen::MatrixXd& v0 = alpha > 0.0 ? base.tlr_db : base.tl_db;
  EXPECT_LT((jac.value_db - v0).cwiseAbs().maxCoeff(), 1e-9);

  const auto& g = std::get<pe::SoundSpeedGrid>(p.environment.water_field);
  const double h = 1e-3;
  Eigen::MatrixXd fd(jac.d_value_dc.rows(), jac.d_value_dc.cols());
  for (std::size_t j = 0; j < g.c_mps.size(); ++j) {
    std::vector<double> c = g.c_mps;
    c[j] += h;
    s.set_water_grid_values(c);
    const pe::Result rp = s.run(req);
    c[j] -= 2.0 * h;
    s.set_water_grid_values(c);
    const pe::Result rm = s.run(req);
    const Eigen::MatrixXd d = ((alpha > 0.0 ? rp.tlr_db : rp.tl_db) - (alpha > 0.0 ? rm.tlr_db : rm.tl_db)) / (2.0 * h);
    fd.col(static_cast<Eigen::Index>(j)) = d.reshaped();
  }
  const auto t2 = std::chrono::steady_clock::now();
  const double rel = (jac.d_value_dc - fd).norm() / fd.norm();
  std::printf("alpha %.2f: |J_tl - J_fd|_F / |J_fd|_F = %.3e, |J_fd|_F = %.3f dB/(m/s); tangent %.1f ms, FD %.1f ms\n",
              alpha, rel, fd.norm(), std::chrono::duration<double, std::milli>(t1 - t0).count(),
              std::chrono::duration<double, std::milli>(t2 - t1).count());
  EXPECT_LE(rel, 1e-4);
}

TEST(Tangent, TlrMatchesCentralDifferences) { check_against_fd(0.1); }
TEST(Tangent, TlMatchesCentralDifferences) { check_against_fd(0.0); }

TEST(Tangent, ThreadsGiveIdenticalResults) {
  const pe::Problem p = small_problem();
  const pe::OutputRequest req = receivers(0.1);
  const pe::TlJacobian a = pe::tl_jacobian(p, req, {1});
  const pe::TlJacobian b = pe::tl_jacobian(p, req, {2});
  EXPECT_EQ((a.d_value_dc - b.d_value_dc).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_THROW(pe::tl_jacobian(p, req, {0}), std::invalid_argument);
}

TEST(Tangent, RequiresSvpGrid) {
  pe::Problem p = small_problem();
  pe::RangeProfiles& s = p.environment.profiles[0];
  s.water_c = {{0.0, 1500.0}};
  p.environment.water_field = {};
  EXPECT_THROW(pe::tl_jacobian(p, receivers(0.1)), std::invalid_argument);
}

}  // namespace
