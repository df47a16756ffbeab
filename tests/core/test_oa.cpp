#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "areabench/errors.hpp"
#include "areabench/oa/oa.hpp"
#include "areabench/oa/svp_variance.hpp"
#include "helpers.hpp"

namespace areabench::oa {
namespace {

Instance tiny(double lr = 500, double lz = 5, double rw = 0.04) {
  return parse_instance(test::tiny_instance_text(lr, lz, rw), "tiny.json");
}

// One datum d hit by N samples: UR_ii = σi² σd² ρid² / (σd² + Rω/N) (Eq. 5.19 with m = 1).
TEST(Oa, SingleDatumClosedForm) {
  const Instance inst = tiny();
  const OaModel M(inst);
  const int node = M.grid().node(5, 10);  // r = 625 m, z = 25 m (in the thermocline)
  for (double N : {1.0, 7.0, 80.0}) {
    const DataSet d{{node, N}};
    const Eigen::VectorXd ur = M.ur_diagonal(d);
    const double sd = inst.svp.sigma_m_s.at(625, 25);
    for (int i = 0; i < M.size(); ++i) {
      const double dr = M.svp_range(i) - 625, dz = M.svp_depth(i) - 25;
      const double rho = std::exp(-0.5 * (dr * dr / (500.0 * 500) + dz * dz / 25.0));
      const double si = M.sigma()[i];
      const double expect = si * si * sd * sd * rho * rho / (sd * sd + inst.svp.noise_variance / N);
      EXPECT_NEAR(ur[i], expect, 1e-12 * std::max(1.0, expect)) << "i=" << i;
    }
  }
}

TEST(Oa, UrSymmetricPsdAndBelowPrior) {
  const Instance inst = tiny();
  const OaModel M(inst);
  const DataSet d = project_path(inst, M.grid(), {5, 15, 25, 35, 25});
  ASSERT_GT(d.size(), 10u);
  const Eigen::MatrixXd U = M.ur(d);
  EXPECT_LT((U - U.transpose()).cwiseAbs().maxCoeff(), 1e-12);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(U);
  EXPECT_GT(es.eigenvalues().minCoeff(), -1e-9 * es.eigenvalues().maxCoeff());
  const Eigen::VectorXd s2 = M.sigma().cwiseProduct(M.sigma());
  for (int i = 0; i < M.size(); ++i) {
    EXPECT_GE(U(i, i), -1e-12);
    EXPECT_LE(U(i, i), s2[i] + 1e-12) << "posterior variance above prior at i=" << i;
  }
  // Diagonal of the full UR equals the fast diagonal.
  EXPECT_LT((U.diagonal() - M.ur_diagonal(d)).cwiseAbs().maxCoeff(), 1e-10);
}

TEST(Oa, ProjectionCountsOnHandMadePath) {
  const Instance inst = tiny();
  const OaGrid g(inst);
  // Flat segment at z = 10 m (on the 2.5 m OA depth grid): samples at r = i·1.54 m, i·1.54 < 500.
  DataSet d;
  project_segment(g, 0, 10, 500, 10, 1.54, false, d);
  const int n = static_cast<int>(std::ceil(500 / 1.54));  // 325 samples
  std::vector<int> expect(5, 0);
  for (int i = 0; i < n; ++i) expect[static_cast<int>(std::lround(i * 1.54 / 125))]++;
  ASSERT_EQ(d.size(), 5u);  // OA range nodes 0, 125, 250, 375, 500 m
  double total = 0;
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(d[k].node, g.node(k, 4));
    EXPECT_EQ(d[k].count, expect[k]) << "node " << k;
    total += d[k].count;
  }
  EXPECT_EQ(total, n);
  // The final waypoint adds one sample at its own node.
  DataSet e;
  project_segment(g, 0, 10, 500, 10, 1.54, true, e);
  EXPECT_EQ(e.back().count, expect[4] + 1);
  // A whole path: per-segment counts merge at shared nodes; total = samples + the last waypoint.
  const DataSet p = project_path(inst, g, {5, 15, 25, 35, 25});
  double tp = 0;
  for (const auto& x : p) tp += x.count;
  double expect_total = 1;
  const double zs[] = {5, 15, 25, 35, 25};
  for (int k = 0; k < 4; ++k) expect_total += std::ceil(std::hypot(500.0, zs[k + 1] - zs[k]) / 1.54 - 1e-12);
  EXPECT_EQ(tp, expect_total);
  EXPECT_EQ(sample_path(inst, {5, 15, 25, 35, 25}).size(), static_cast<size_t>(expect_total));
}

TEST(Oa, IncrementalEqualsFull) {
  const Instance inst = test::bundled("small.json");
  SvpVarianceObjective obj(inst);
  const std::vector<double> z = {5, 25, 15, 25, 35, 25, 35};
  auto ev = obj.incremental();
  double sum = 0;
  for (int k = 0; k + 1 < static_cast<int>(z.size()); ++k) sum += ev->push(k * 1000.0, z[k], (k + 1) * 1000.0, z[k + 1]);
  const double full = obj.reduction(z);
  EXPECT_NEAR(ev->value(), full, 1e-9 * full);
  EXPECT_NEAR(sum, full, 1e-9 * full);
  // pop + push of a different last segment equals the full evaluation of that path.
  ev->pop();
  ev->push(5000, 25, 6000, 15);
  std::vector<double> z2 = z;
  z2.back() = 15;
  EXPECT_NEAR(ev->value(), obj.reduction(z2), 1e-9 * full);
}

TEST(Oa, ReductionGrowsWithData) {
  const Instance inst = test::bundled("small.json");
  const OaModel M(inst);
  DataSet a, b;
  project_segment(M.grid(), 0, 5, 1000, 25, 1.54, false, a);
  b = a;
  project_segment(M.grid(), 1000, 25, 2000, 15, 1.54, true, b);
  const Eigen::VectorXd w = M.weights().cwiseSqrt();
  const double ra = M.trace_reduction(a, w, {}), rb = M.trace_reduction(b, w, {});
  EXPECT_GT(ra, 0);
  EXPECT_GT(rb, ra);
  EXPECT_LE(rb, M.prior_total());
}

TEST(Oa, NoiseLimits) {
  // More noise, less reduction; as Rω -> ∞ the reduction tends to its first-order term
  // Σ_i w_i Σ_d G_id² N_d / Rω (K -> diag(Rω/N)).
  const std::vector<double> z = {5, 15, 25, 35, 25};
  const Instance lo = tiny(500, 5, 1e-4), hi = tiny(500, 5, 1e4);
  // Rω = 1e8 (m/s)² is beyond what an instance file may state (1e4); the asymptote is math, so
  // the parsed instance is edited in memory.
  Instance huge = tiny(500, 5, 1e4);
  huge.svp.noise_variance = 1e8;
  const double rlo = SvpVarianceObjective(lo).reduction(z), rhi = SvpVarianceObjective(hi).reduction(z);
  EXPECT_GT(rlo, 10 * rhi);
  const OaModel M(huge);
  const DataSet d = project_path(huge, M.grid(), z);
  const Eigen::MatrixXd G = M.cross_cov(d);
  double first = 0;
  for (int i = 0; i < M.size(); ++i)
    for (size_t c = 0; c < d.size(); ++c) first += M.weights()[i] * G(i, c) * G(i, c) * d[c].count / 1e8;
  const double r = SvpVarianceObjective(huge).reduction(z);
  EXPECT_NEAR(r, first, 1e-3 * first);
}

TEST(Oa, WeightsAreWaterCellAreas) {
  const Instance inst = tiny();
  const OaModel M(inst);
  // Flat 100 m seabed over 2 km: the cells tile the water exactly.
  EXPECT_NEAR(M.weights().sum(), 2000.0 * 100.0, 1e-6);
  EXPECT_EQ(M.size(), 9 * 21);
}

TEST(Oa, PosteriorMeanInterpolatesData) {
  const Instance inst = tiny(500, 5, 1e-6);
  const OaModel M(inst);
  const int node = M.grid().node(8, 10);  // r = 1000 m, z = 25 m: an SVP grid point
  const DataSet d{{node, 50.0}};
  Eigen::VectorXd data(1);
  data[0] = M.node_mean(node) + 1.0;  // 1 m/s warmer than the prior at that node
  const Eigen::VectorXd c = M.posterior_mean(d, data);
  const Eigen::VectorXd c0 = M.prior_mean();
  int hits = 0;
  for (int i = 0; i < M.size(); ++i) {
    if (std::abs(M.svp_range(i) - 1000) < 1e-9 && std::abs(M.svp_depth(i) - 25) < 1e-9) {
      EXPECT_NEAR(c[i] - c0[i], 1.0, 1e-4);
      ++hits;
    }
  }
  EXPECT_EQ(hits, 1);
}

TEST(Oa, NotPositiveDefiniteIsAnError) {
  Eigen::MatrixXd a(2, 2);
  a << 1, 2, 2, 1;
  EXPECT_THROW(checked_cholesky(a, "test"), NotPositiveDefinite);
}

}  // namespace
}  // namespace areabench::oa
