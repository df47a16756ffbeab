// Tracks: a graph path as a track scores exactly as the path (SVP variance, linear TL); measured
// values, datum means; the per-truth MC TL entry point against MonteCarloTl::posterior.
#include <gtest/gtest.h>

#include <cmath>

#include "areabench/oa/svp_variance.hpp"
#include "areabench/sim/relinearize.hpp"
#include "areabench/sim/track.hpp"
#include "areabench/sim/truth.hpp"
#include "areabench/tl/linear_tl.hpp"
#include "areabench/tl/mc_tl.hpp"
#include "helpers.hpp"

namespace areabench::sim {
namespace {

TEST(Track, PathTrackHasTheSamplePositionsOfTheObjectives) {
  for (const char* name : {"small.json", "mb06-b5.json", "fig7-10.json"}) {
    const Instance inst = test::bundled(name);
    const std::vector<double> z = test::zigzag(inst);
    const Track tr = path_track(inst, z);
    const auto pos = oa::sample_path(inst, z);
    ASSERT_EQ(tr.samples.size(), pos.size()) << name;
    for (std::size_t i = 0; i < pos.size(); ++i) {
      EXPECT_EQ(tr.samples[i].r_m, pos[i].x());
      EXPECT_EQ(tr.samples[i].z_m, pos[i].y());
      EXPECT_TRUE(std::isnan(tr.samples[i].c_m_s));
    }
    // Times: arc length / v, increasing; the last sample is at the final waypoint.
    for (std::size_t i = 1; i < pos.size(); ++i) EXPECT_GT(tr.samples[i].t_s, tr.samples[i - 1].t_s);
    EXPECT_NEAR(tr.samples[1].t_s, inst.auv.sample_spacing_m() / inst.auv.speed_m_s, 1e-12);
    ASSERT_EQ(tr.vertices.size(), z.size());
    EXPECT_EQ(tr.kinds.front(), VertexKind::Start);
    EXPECT_EQ(tr.kinds.back(), VertexKind::End);
    EXPECT_EQ(tr.vertices.back().x(), inst.stages() * inst.graph.stage_spacing_m);
    // Same DataSet, node for node and count for count.
    const oa::OaModel M(inst);
    const oa::DataSet a = project_track(M.grid(), tr), b = oa::project_path(inst, M.grid(), z);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].node, b[i].node);
      EXPECT_EQ(a[i].count, b[i].count);
    }
  }
}

TEST(Track, GraphPathTrackScoresExactlyAsThePath) {
  const Instance inst = test::bundled("small.json");
  const std::vector<double> z = test::zigzag(inst);
  const Track tr = path_track(inst, z);
  const oa::SvpVarianceObjective svp(inst);
  const oa::DataSet d = project_track(svp.model().grid(), tr);
  EXPECT_EQ(svp.reduction(d), svp.reduction(z));
  EXPECT_EQ(svp.reduction(d), svp.reduction(d));  // cached, same value
  EXPECT_EQ((svp.posterior_sigma(d) - svp.posterior_sigma(z)).cwiseAbs().maxCoeff(), 0.0);
  Solution s;
  s.depths_m = z;
  const auto pd = svp.details(s), td = svp.data_details(d);
  ASSERT_EQ(pd.size(), td.size());
  for (std::size_t i = 0; i < pd.size(); ++i) {
    EXPECT_EQ(pd[i].name, td[i].name);
    EXPECT_EQ(pd[i].value, td[i].value);
  }
  const tl::LinearTlObjective lin(inst, tl::JacobianOptions{});
  EXPECT_EQ(lin.reduction(d), lin.reduction(z));
  EXPECT_GT(lin.reduction(d), 0.0);
  const auto lp = lin.details(s), lt = lin.data_details(d);
  for (std::size_t i = 0; i < lp.size(); ++i) EXPECT_EQ(lp[i].value, lt[i].value);
  EXPECT_EQ((lin.posterior_variance_map(d) - lin.posterior_variance_map(z)).cwiseAbs().maxCoeff(), 0.0);
}

TEST(Track, MeasureAndDatumValues) {
  const Instance inst = test::bundled("small.json");
  const oa::OaModel M(inst);
  const TruthSet T(M);
  const std::vector<double> z = test::zigzag(inst);
  Track tr = path_track(inst, z);
  const oa::DataSet d = project_track(M.grid(), tr);
  EXPECT_THROW(datum_values(M.grid(), tr, d), std::invalid_argument);  // not measured yet
  measure(tr, T, 2);
  const TruthField F = T.truth(2);
  double worst = 0;
  for (const auto& s : tr.samples) {
    EXPECT_EQ(s.c_m_s, F.c(s.r_m, s.z_m) + T.noise_at(2, s.r_m, s.z_m));
    worst = std::max(worst, std::abs(s.c_m_s - F.c(s.r_m, s.z_m)));
  }
  EXPECT_LT(worst, 7 * T.noise_sd());
  EXPECT_GT(worst, 0.5 * T.noise_sd());
  Track again = path_track(inst, z);
  measure(again, T, 2);  // CRN: the same values for the same positions
  for (std::size_t i = 0; i < tr.samples.size(); ++i) EXPECT_EQ(tr.samples[i].c_m_s, again.samples[i].c_m_s);
  const Eigen::VectorXd v = datum_values(M.grid(), tr, d);
  ASSERT_EQ(v.size(), static_cast<Eigen::Index>(d.size()));
  // Datum 0 is the start node: the mean of the samples that went there.
  double sum = 0;
  int n = 0;
  for (const auto& s : tr.samples)
    if (M.grid().nearest(s.r_m, s.z_m) == d[0].node) sum += s.c_m_s, ++n;
  EXPECT_EQ(n, d[0].count);
  EXPECT_NEAR(v[0], sum / n, 1e-12);
  oa::DataSet missing(d.begin() + 1, d.end());
  EXPECT_THROW(datum_values(M.grid(), tr, missing), std::invalid_argument);
}

// posterior_given_data with the data of posterior()'s truth 0 and stream seed = the MC seed
// reproduces per_truth[0]; with this library's truths and noise it agrees statistically.
TEST(Track, PerTruthMonteCarloMatchesThePathPosterior) {
  const Instance inst = test::bundled("fig7-10.json");
  tl::McOptions o;
  o.truths = 6;
  o.realizations = 12;
  o.threads = 2;
  const tl::MonteCarloTl mc(inst, o);
  const std::vector<double> z = test::zigzag(inst);
  const tl::McResult ref = mc.posterior(z);
  const tl::McPrepared prep = mc.prepare(&z, o.truths, o.unresolved);
  ASSERT_EQ(prep.data_values.size(), static_cast<std::size_t>(o.truths));
  const tl::McTruthResult r0 = mc.posterior_given_data(prep.data, prep.data_values[0], o.realizations, o.seed);
  EXPECT_NEAR(r0.value, ref.per_truth[0], 1e-9 * ref.per_truth[0]);
  EXPECT_EQ(r0.pe_runs, o.realizations);
  EXPECT_GT(r0.std_error, 0.0);
  // Deterministic in the stream seed.
  EXPECT_EQ(mc.posterior_given_data(prep.data, prep.data_values[0], o.realizations, o.seed).value, r0.value);
  // This library's truths flown along the same path: mean over truths within the combined SE.
  const oa::OaModel& M = mc.model();
  const TruthSet T(M, TruthOptions{99});
  const Track base = path_track(inst, z);
  const oa::DataSet d = project_track(M.grid(), base);
  double mean = 0, ss = 0;
  for (int t = 0; t < o.truths; ++t) {
    Track tr = base;
    measure(tr, T, t);
    const double v = mc.posterior_given_data(d, datum_values(M.grid(), tr, d), o.realizations, 1000 + t).value;
    mean += v;
    ss += v * v;
  }
  mean /= o.truths;
  const double se = std::sqrt(std::max(0.0, ss / o.truths - mean * mean) / (o.truths - 1));
  EXPECT_NEAR(mean, ref.value, 4 * std::hypot(se, ref.std_error) + 1e-12);
  EXPECT_GE(mc.gain_cache_hits(), o.truths - 1);  // same DataSet in every truth: one Cholesky
  EXPECT_THROW(mc.posterior_given_data(d, Eigen::VectorXd::Zero(1), 4, 1), std::invalid_argument);
  EXPECT_THROW(mc.posterior_given_data(d, prep.data_values[0], 1, 1), std::invalid_argument);
}

// Re-linearised at c̄ it is the objective's own A; at a truth's posterior mean it differs.
TEST(Track, RelinearizedTlAtThePrincipalEstimateIsTheLinearObjective) {
  const Instance inst = test::bundled("small.json");
  const tl::LinearTlObjective lin(inst, tl::JacobianOptions{});
  const oa::OaModel& M = lin.model();
  const std::vector<double> z = test::zigzag(inst);
  Track tr = path_track(inst, z);
  const oa::DataSet d = project_track(M.grid(), tr);
  const Relinearized at_mean = relinearize(lin, M.prior_mean());
  EXPECT_LT((at_mean.jacobian.A - lin.jacobian().A).cwiseAbs().maxCoeff(), 1e-9 * lin.jacobian().A.cwiseAbs().maxCoeff());
  EXPECT_NEAR(reduction(at_mean, M, d), lin.reduction(d), 1e-9 * lin.reduction(d));
  EXPECT_NEAR(at_mean.prior_total, lin.prior_total(), 1e-9 * lin.prior_total());
  const TruthSet T(M);
  measure(tr, T, 0);
  const Eigen::VectorXd cplus = M.posterior_mean(d, datum_values(M.grid(), tr, d));
  const Relinearized at_post = relinearize(lin, cplus);
  EXPECT_GT((at_post.jacobian.A - lin.jacobian().A).cwiseAbs().maxCoeff(), 1e-3 * lin.jacobian().A.cwiseAbs().maxCoeff());
  EXPECT_GT(reduction(at_post, M, d), 0.0);
  EXPECT_THROW(relinearize(lin, Eigen::VectorXd::Zero(3)), std::invalid_argument);
}

}  // namespace
}  // namespace areabench::sim

namespace areabench::oa {
namespace {

// The DataSet-keyed cache: hits on equal data sets (node and count), FIFO eviction.
TEST(DataSetCache, HitsAndEviction) {
  DataSetCache<double> c(2);
  int computed = 0;
  auto make = [&](double v) { return [&computed, v] { ++computed; return v; }; };
  const DataSet a{{1, 2.0}, {5, 1.0}}, a2{{1, 2.0}, {5, 1.0}}, b{{1, 2.0}, {5, 2.0}}, e{{7, 1.0}};
  EXPECT_EQ(*c.get(a, make(1.0)), 1.0);
  EXPECT_EQ(*c.get(a2, make(9.0)), 1.0);  // equal key: cached value, not recomputed
  EXPECT_EQ(computed, 1);
  EXPECT_EQ(*c.get(b, make(2.0)), 2.0);   // counts differ: a different key
  EXPECT_EQ(*c.get(e, make(3.0)), 3.0);   // evicts a
  EXPECT_EQ(*c.get(a, make(4.0)), 4.0);
  EXPECT_EQ(computed, 4);
  EXPECT_EQ(c.hits(), 1);
  EXPECT_EQ(c.misses(), 4);
}

}  // namespace
}  // namespace areabench::oa
