// Thesis findings on the MB06-like instance (Ch. 5.4.2, Fig. 5-9e / 9-15), with reduced Monte-Carlo
// counts (and, for the path study, a coarser PE grid); bench_tl --tl_study runs the full study.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "areabench/stats.hpp"
#include "areabench/graph.hpp"
#include "areabench/tl/linear_tl.hpp"
#include "areabench/tl/mc_tl.hpp"
#include "helpers.hpp"

namespace areabench::tl {
namespace {


TEST(Spearman, KnownValues) {
  EXPECT_DOUBLE_EQ(spearman_rank_correlation({1, 2, 3, 4}, {10, 20, 30, 40}), 1.0);
  EXPECT_DOUBLE_EQ(spearman_rank_correlation({1, 2, 3, 4}, {4, 3, 2, 1}), -1.0);
  EXPECT_NEAR(spearman_rank_correlation({1, 2, 3, 4, 5}, {2, 1, 4, 3, 5}), 0.8, 1e-12);
  // Ties take midranks (SciPy 1.10 spearmanr: 0.9486832980505139, 0.8603090020146066).
  EXPECT_NEAR(spearman_rank_correlation({1, 2, 2, 3}, {1, 3, 2, 4}), 0.9486832980505139, 1e-14);
  EXPECT_NEAR(spearman_rank_correlation({5, 5, 5, 1, 2}, {3, 2, 1, 0, 0}), 0.8603090020146066, 1e-14);
  EXPECT_TRUE(std::isnan(spearman_rank_correlation({1, 1, 1}, {1, 2, 3})));  // constant: undefined
}

// Ch. 5.4.2: against Monte Carlo, the linear approximation (Eq. 5.29) of the a-priori
// tr(W var) is much worse for TL (nulls; thesis: 125 %) than for TLr with α = 0.1 at 100 Hz,
// which is within a few tens of per cent (thesis: 0.5 % and 14 %). Measured on mb06-b5 with 100
// realizations: TL 9.9 %, TLr 0.2 %.
TEST(Thesis, LinearErrorMuchSmallerForTlrThanTl) {
  const Instance inst = test::bundled("mb06-b5.json");
  ASSERT_DOUBLE_EQ(inst.acoustics.frequency_hz, 100.0);
  ASSERT_DOUBLE_EQ(inst.acoustics.alpha, 0.1);
  JacobianOptions o;
  o.field = Field::Tl;
  const LinearTlObjective lin_tl(inst, o);
  o.field = Field::Tlr;
  const LinearTlObjective lin_tlr(inst, o);
  const MonteCarloTl mc(inst, McOptions{});
  Eigen::VectorXd var_tl, var_tlr;
  mc.prior(100, Field::Tlr, false, &var_tl, &var_tlr);
  const Eigen::VectorXd& w = lin_tlr.setup().grid.weights;
  const double mc_tl = w.dot(var_tl), mc_tlr = w.dot(var_tlr);
  const double e_tl = std::abs(lin_tl.prior_total() - mc_tl) / mc_tl;
  const double e_tlr = std::abs(lin_tlr.prior_total() - mc_tlr) / mc_tlr;
  std::printf("a-priori tr(W var): TL linear %.4g MC %.4g (%.1f%%), TLr linear %.4g MC %.4g (%.1f%%)\n",
              lin_tl.prior_total(), mc_tl, 100 * e_tl, lin_tlr.prior_total(), mc_tlr, 100 * e_tlr);
  EXPECT_LT(e_tlr, 0.3);
  EXPECT_GT(e_tl, 10 * e_tlr);
  EXPECT_GT(e_tl, 0.05);
}

// Fig. 5-9e / 9-15: over 20 random paths the linear and MC posterior values rank paths alike.
// Coarser PE grid (dr 20 m, dz 1 m, 4 Padé terms) and T = 2 truths x R = 20 realizations per path.
TEST(Thesis, LinearAndMonteCarloRankPathsAlike) {
  Instance inst = test::bundled("mb06-b5.json");
  inst.acoustics.pe.dr_m = 20;
  inst.acoustics.pe.dz_m = 1;
  inst.acoustics.pe.pade_terms = 4;
  const LinearTlObjective lin(inst, JacobianOptions{});
  McOptions mo;
  mo.truths = 2;
  mo.realizations = 20;
  const MonteCarloTl mc(inst, mo);
  const PathGraph g(inst);
  std::mt19937_64 rng(5);
  std::vector<double> a, b;
  for (int p = 0; p < 20; ++p) {
    std::vector<int> nodes{g.start()};
    for (;;) {
      std::vector<int> next;
      for (int x : g.successors(nodes.back()))
        if (x != g.end()) next.push_back(x);
      if (next.empty()) break;
      nodes.push_back(next[std::uniform_int_distribution<size_t>(0, next.size() - 1)(rng)]);
    }
    Solution s;
    s.depths_m = g.depths_of(nodes);
    double post = std::nan("");
    for (const auto& x : lin.details(s))
      if (x.name == "linear_tl.posterior_total") post = x.value;
    a.push_back(post);  // linear posterior total
    b.push_back(mc.posterior(s.depths_m).value);
  }
  const double rho = spearman_rank_correlation(a, b);
  std::printf("Spearman(linear, MC) over 20 paths = %.3f\n", rho);
  EXPECT_GE(rho, 0.8);
}

}  // namespace
}  // namespace areabench::tl
