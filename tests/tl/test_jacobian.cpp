// A = ∂TLr/∂c: the instance -> PE adapter, tangent-linear vs central differences, the cache.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>

#include "areabench/errors.hpp"
#include "areabench/oa/oa.hpp"
#include "areabench/tl/jacobian.hpp"
#include "areabench/tl/setup.hpp"
#include "helpers.hpp"

namespace areabench::tl {
namespace {

double rel_frobenius(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return (a - b).norm() / b.norm(); }

TEST(TlSetup, Mb06TlGridAndPeDefaults) {
  const Instance inst = test::bundled("mb06-b5.json");
  const PeSetup s = make_pe_setup(inst);
  // TL grid: 192 m x 15 m from one step to 10 km / to the deepest seabed (149.4 m).
  EXPECT_EQ(s.grid.ranges_m.size(), 52u);
  EXPECT_DOUBLE_EQ(s.grid.ranges_m.front(), 192.0);
  EXPECT_EQ(s.grid.depths_m.size(), 9u);
  EXPECT_DOUBLE_EQ(s.grid.depths_m.back(), 135.0);
  // Only water points: 6 depths (15..90 m) on the 98 m shelf, all 9 near the deep end.
  for (int q = 0; q < s.grid.size(); ++q) EXPECT_LE(s.grid.depth(q), inst.section.seabed_depth(s.grid.range(q)) + 1e-9);
  EXPECT_GT(s.grid.size(), 52 * 6);
  EXPECT_LT(s.grid.size(), 52 * 9);
  EXPECT_EQ(s.grid.weights.size(), s.grid.size());
  // Interior cell area 192 x 15 m².
  EXPECT_NEAR(s.grid.weights[1], 192.0 * 15.0, 1e-9);
  double zb_max = 0;
  for (const auto& [r, z] : inst.section.bathymetry_m.pts) zb_max = std::max(zb_max, z);
  EXPECT_NEAR(zb_max, 150.0, 1.0);
  EXPECT_NEAR(s.zmax_m, 2 * zb_max, 1e-9);  // 2 x deepest seabed
  EXPECT_NEAR(s.absorbing_layer_m, 2.0 / 3.0 * zb_max, 1e-9);
  EXPECT_EQ(s.problem.config.source_depth_m, inst.acoustics.hydrophone_depth_m);
  EXPECT_GT(s.problem.environment.profiles.size(), 3u);  // sediment follows the shelf break
}

TEST(TlSetup, BadPeSettingsAreInputErrors) {
  Instance inst = test::bundled("small.json");
  inst.acoustics.pe.dz_m = 8;  // coarser than λ/4 at 100 Hz
  EXPECT_THROW(make_pe_setup(inst), InputError);
  inst = test::bundled("small.json");
  inst.acoustics.pe.max_depth_m = 100;  // above the 115 m seabed
  EXPECT_THROW(make_pe_setup(inst), InputError);
}

// The tangent-linear PE and central differences with h = 1e-3 m/s give the same A on the
// MB06-like instance (full PE grid), for TLr and TL.
TEST(TlJacobian, TangentMatchesCentralDifferencesMb06) {
  const Instance inst = test::bundled("mb06-b5.json");
  const PeSetup s = make_pe_setup(inst);
  const oa::OaModel M(inst);
  JacobianOptions o;
  o.use_cache = false;
  o.threads = 2;
  const auto t0 = std::chrono::steady_clock::now();
  const Jacobian tan = compute_jacobian(inst, s, M, o);
  const auto t1 = std::chrono::steady_clock::now();
  o.method = Method::CentralDifference;
  o.step_m_s = 1e-3;
  const Jacobian fd = compute_jacobian(inst, s, M, o);
  const auto t2 = std::chrono::steady_clock::now();
  ASSERT_EQ(tan.A.rows(), s.grid.size());
  ASSERT_EQ(tan.A.cols(), M.size());
  const double rel = rel_frobenius(tan.A, fd.A);
  std::printf("mb06 A %dx%d: |A|_F = %.4g dB/(m/s), rel diff tangent vs FD(1e-3) = %.3g; tangent %.2f s, FD %.2f s\n",
              static_cast<int>(tan.A.rows()), static_cast<int>(tan.A.cols()), fd.A.norm(), rel,
              std::chrono::duration<double>(t1 - t0).count(), std::chrono::duration<double>(t2 - t1).count());
  EXPECT_LE(rel, 1e-4);
  EXPECT_GT(fd.A.norm(), 1.0);  // TLr does depend on c: not a trivially zero matrix
  EXPECT_LT((tan.value0_db - fd.value0_db).cwiseAbs().maxCoeff(), 1e-9);
}

// The thesis's step ±σ_j is a secant: on a field that is non-linear over σ it differs from the
// derivative far more than the h = 1e-3 difference does.
TEST(TlJacobian, SigmaStepIsASecantNotTheDerivative) {
  const Instance inst = test::bundled("fig7-10.json");
  const PeSetup s = make_pe_setup(inst);
  const oa::OaModel M(inst);
  JacobianOptions o;
  o.use_cache = false;
  o.field = Field::Tl;
  const Jacobian tan = compute_jacobian(inst, s, M, o);
  o.method = Method::CentralDifference;
  const Jacobian fd = compute_jacobian(inst, s, M, o);
  o.sigma_step = true;
  const Jacobian sec = compute_jacobian(inst, s, M, o);
  const double e_fd = rel_frobenius(fd.A, tan.A), e_sec = rel_frobenius(sec.A, tan.A);
  std::printf("fig7-10 TL: rel diff FD(1e-3) %.3g, FD(sigma) %.3g\n", e_fd, e_sec);
  EXPECT_LE(e_fd, 1e-4);
  EXPECT_GT(e_sec, 100 * e_fd);
}

TEST(TlJacobian, DiskCacheRoundTripAndKey) {
  const Instance inst = test::bundled("fig7-10.json");
  const PeSetup s = make_pe_setup(inst);
  const oa::OaModel M(inst);
  const std::string dir = ::testing::TempDir() + "/areabench_tl_cache_test";
  std::filesystem::remove_all(dir);
  JacobianOptions o;
  o.cache_dir = dir;
  const std::string key = jacobian_key(inst, s, o);
  const auto a = jacobian(inst, s, M, o);  // computed and written (or from memory of an earlier test)
  const std::string file = dir + "/A-" + key_hash(key) + ".bin";
  ASSERT_TRUE(std::filesystem::exists(file)) << file;
  Jacobian b;
  JacobianOptions fresh = o;
  fresh.use_cache = false;
  const Jacobian c = compute_jacobian(inst, s, M, fresh);
  EXPECT_EQ((a->A - c.A).cwiseAbs().maxCoeff(), 0.0);  // deterministic
  // A different step, field or method changes the key.
  JacobianOptions o2 = o;
  o2.method = Method::CentralDifference;
  EXPECT_NE(jacobian_key(inst, s, o2), key);
  o2.step_m_s = 2e-3;
  EXPECT_NE(jacobian_key(inst, s, o2), jacobian_key(inst, s, [&] { auto x = o2; x.step_m_s = 1e-3; return x; }()));
  o2 = o;
  o2.field = Field::Tl;
  EXPECT_NE(jacobian_key(inst, s, o2), key);
  // A changed instance (another hash) changes the key.
  Instance other = inst;
  other.content_hash = "0000000000000000";
  EXPECT_NE(jacobian_key(other, s, o), key);
  // No temporary files are left behind.
  for (const auto& e : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(e.path().extension(), ".bin") << e.path();
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace areabench::tl
