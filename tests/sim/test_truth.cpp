// Truths: the grid rule, sampling statistics against (σσᵀ)∘ρ (Eq. 5.16), bilinear exactness,
// common random numbers of the truths and of the CTD noise.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "areabench/sim/truth.hpp"
#include "areabench/tl/linear_tl.hpp"
#include "helpers.hpp"

namespace areabench::sim {
namespace {

TEST(Truth, GridFollowsTheDocumentedRule) {
  const Instance inst = test::bundled("mb06-b5.json");
  const oa::OaModel M(inst);
  const TruthSet T(M);
  const TruthGrid& G = *T.grid();
  const double hr = std::min(inst.svp.Lr_m / 8, M.grid().dr()), hz = std::min(inst.svp.Lz_m / 8, M.grid().dz());
  for (std::size_t i = 0; i + 1 < G.r.size(); ++i) EXPECT_LE(G.r[i + 1] - G.r[i], hr + 1e-9);
  for (std::size_t j = 0; j + 1 < G.z.size(); ++j) EXPECT_LE(G.z[j + 1] - G.z[j], hz + 1e-9);
  EXPECT_DOUBLE_EQ(G.r.front(), 0.0);
  EXPECT_NEAR(G.r.back(), inst.section.max_range_m, 1e-9);
  // SVP points and OA nodes are nodes of the truth grid.
  auto has = [](const std::vector<double>& a, double v) {
    for (double x : a)
      if (std::abs(x - v) < 1e-9) return true;
    return false;
  };
  for (int i = 0; i < M.grid().nr(); ++i) EXPECT_TRUE(has(G.r, i * M.grid().dr()));
  for (int j = 0; j < M.grid().nz(); ++j) EXPECT_TRUE(has(G.z, j * M.grid().dz()));
  for (int k = 0; k < M.size(); ++k) {
    EXPECT_NEAR(G.r[G.svp_r[k]], M.svp_range(k), 1e-9);
    EXPECT_NEAR(G.z[G.svp_z[k]], M.svp_depth(k), 1e-9);
  }
  // Explicit caps override the rule.
  TruthOptions o;
  o.max_dz_m = 0.25;
  const TruthSet T2(M, o);
  for (std::size_t j = 0; j + 1 < T2.grid()->z.size(); ++j) EXPECT_LE(T2.grid()->z[j + 1] - T2.grid()->z[j], 0.25 + 1e-9);
}

// Empirical covariance of c1 over many truths matches (σσᵀ)∘ρ at SVP point pairs (nodes) and is
// within interpolation + sampling error at off-node points.
TEST(Truth, SamplingCovarianceMatchesTheModel) {
  const Instance inst = test::bundled("small.json");
  const oa::OaModel M(inst);
  const TruthSet T(M);
  const Eigen::MatrixXd C = tl::prior_covariance(M);
  // Pairs of SVP points: same point, Lz/ 5 m apart vertically, one range step apart, far apart.
  auto find = [&](double r, double z) {
    for (int i = 0; i < M.size(); ++i)
      if (std::abs(M.svp_range(i) - r) < 1e-9 && std::abs(M.svp_depth(i) - z) < 1e-9) return i;
    return -1;
  };
  const int a = find(1000, 20), b = find(1000, 25), c = find(1500, 20), d = find(3000, 60);
  ASSERT_TRUE(a >= 0 && b >= 0 && c >= 0 && d >= 0);
  const int N = 1500;
  double saa = 0, sab = 0, sac = 0, sad = 0, soff = 0, soff2 = 0;
  const double ro = 1234.5, zo = 21.3;  // off-node point, compared with the model between it and a
  const double so = inst.svp.sigma_m_s.at(ro, zo);
  for (int t = 0; t < N; ++t) {
    const TruthField f = T.truth(t);
    const Eigen::VectorXd v = f.at_svp_points() - M.prior_mean();
    saa += v[a] * v[a];
    sab += v[a] * v[b];
    sac += v[a] * v[c];
    sad += v[a] * v[d];
    const double o = f.c1(ro, zo);
    soff += v[a] * o;
    soff2 += o * o;
  }
  const double sa = M.sigma()[a];
  const double tol = 4.5 / std::sqrt(N);  // relative to σ_a σ_x: a few sampling standard errors
  EXPECT_NEAR(saa / N, C(a, a), tol * sa * sa);
  EXPECT_NEAR(sab / N, C(a, b), tol * sa * M.sigma()[b]);
  EXPECT_NEAR(sac / N, C(a, c), tol * sa * M.sigma()[c]);
  EXPECT_NEAR(sad / N, C(a, d), tol * sa * M.sigma()[d]);
  const double rho_o = std::exp(-0.5 * (std::pow((ro - 1000) / inst.svp.Lr_m, 2) + std::pow((zo - 20) / inst.svp.Lz_m, 2)));
  // Bilinear: σ and ρ interpolated between nodes (L/8 apart): a few % at most besides sampling.
  EXPECT_NEAR(soff / N, sa * so * rho_o, (tol + 0.03) * sa * so);
  EXPECT_NEAR(soff2 / N, so * so, (tol + 0.03) * so * so);
  // Means are zero.
  EXPECT_GT(C(a, b), 0.1 * sa * M.sigma()[b]);  // the pair is really correlated (the test has teeth)
}

// Bilinear at exact positions: an analytic bilinear c1 on the nodes is reproduced everywhere;
// c̄ is the instance's bilinear SVP mean exactly.
TEST(Truth, InterpolationIsExactOnBilinearFields) {
  const Instance inst = test::bundled("mb06-b5.json");
  const oa::OaModel M(inst);
  const TruthSet T(M);
  const TruthGrid& G = *T.grid();
  Eigen::MatrixXd c1(G.r.size(), G.z.size());
  auto f = [](double r, double z) { return 0.3 + 1e-4 * r - 0.05 * z + 2e-6 * r * z; };
  // Bilinear per cell only if the node values come from a function bilinear on every cell: this
  // one is (a + b r + c z + d r z).
  for (int i = 0; i < c1.rows(); ++i)
    for (int j = 0; j < c1.cols(); ++j) c1(i, j) = f(G.r[i], G.z[j]);
  const TruthField F(T.grid(), c1);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> ur(0, inst.section.max_range_m), uz(0, G.z.back());
  for (int k = 0; k < 2000; ++k) {
    const double r = ur(rng), z = uz(rng);
    EXPECT_NEAR(F.c1(r, z), f(r, z), 1e-9);
    EXPECT_NEAR(F.mean(r, z), inst.svp.mean_m_s.at(r, z), 1e-9);
    EXPECT_NEAR(F.c(r, z), F.mean(r, z) + F.c1(r, z), 1e-9);
  }
  // Nodes exactly, constant beyond the grid.
  EXPECT_NEAR(F.c1(G.r[3], G.z[7]), f(G.r[3], G.z[7]), 1e-12);
  EXPECT_NEAR(F.c1(-10, G.z[7]), f(0, G.z[7]), 1e-12);
  EXPECT_NEAR(F.c1(G.r.back() + 50, G.z.back() + 5), f(G.r.back(), G.z.back()), 1e-9);
  // SVP points are read at the nodes.
  const Eigen::VectorXd s = F.at_svp_points();
  for (int i = 0; i < M.size(); ++i) EXPECT_NEAR(s[i], M.prior_mean()[i] + f(M.svp_range(i), M.svp_depth(i)), 1e-9);
}

TEST(Truth, CommonRandomNumbers) {
  const Instance inst = test::bundled("small.json");
  const oa::OaModel M(inst);
  const TruthSet T(M), T_same(M);
  TruthOptions o;
  o.seed = 2;
  const TruthSet T_other(M, o);
  EXPECT_EQ((T.truth(3).c1_nodes() - T_same.truth(3).c1_nodes()).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT((T.truth(3).c1_nodes() - T.truth(4).c1_nodes()).cwiseAbs().maxCoeff(), 0.1);
  EXPECT_GT((T.truth(3).c1_nodes() - T_other.truth(3).c1_nodes()).cwiseAbs().maxCoeff(), 0.1);
  EXPECT_THROW(T.truth(-1), std::invalid_argument);
  // The truth cache: the same object while cached, the same values when not.
  EXPECT_EQ(T.shared_truth(5).get(), T.shared_truth(5).get());
  TruthOptions nc;
  nc.cache_truths = 0;
  const TruthSet T_nc(M, nc);
  EXPECT_NE(T_nc.shared_truth(5).get(), T_nc.shared_truth(5).get());
  EXPECT_EQ((T_nc.shared_truth(5)->c_nodes() - T.shared_truth(5)->c_nodes()).cwiseAbs().maxCoeff(), 0.0);
  TruthOptions small_cache;
  small_cache.cache_truths = 2;
  const TruthSet T2(M, small_cache);
  const auto first = T2.shared_truth(0);
  T2.shared_truth(1);
  T2.shared_truth(2);  // evicts truth 0
  EXPECT_NE(T2.shared_truth(0).get(), first.get());
  EXPECT_EQ((T2.shared_truth(0)->c_nodes() - first->c_nodes()).cwiseAbs().maxCoeff(), 0.0);
  // Noise: a function of (seed, t, position to 1 mm); N(0, Rω) over positions.
  EXPECT_EQ(T.noise_at(2, 123.4567, 20.1), T_same.noise_at(2, 123.4567, 20.1));
  EXPECT_EQ(T.noise_at(2, 123.4567, 20.1), T.noise_at(2, 123.45671, 20.10002));  // same mm
  EXPECT_NE(T.noise_at(2, 123.4567, 20.1), T.noise_at(3, 123.4567, 20.1));
  EXPECT_NE(T.noise_at(2, 123.4567, 20.1), T.noise_at(2, 123.4587, 20.1));
  const int N = 200000;
  double s = 0, s2 = 0, lag = 0, prev = 0;
  for (int k = 0; k < N; ++k) {
    const double e = T.noise_at(0, 1.49 * k, 20 + 0.026 * k);
    s += e;
    s2 += e * e;
    lag += e * prev;
    prev = e;
  }
  const double rw = inst.svp.noise_variance;
  EXPECT_NEAR(s / N, 0.0, 5 * std::sqrt(rw / N));
  EXPECT_NEAR(s2 / N, rw, 5 * rw * std::sqrt(2.0 / N));
  EXPECT_NEAR(lag / N, 0.0, 5 * rw / std::sqrt(N));
}

}  // namespace
}  // namespace areabench::sim
