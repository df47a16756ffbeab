// The yoyo_params problem: the grid optimum against the empirical pair under the same truths,
// linear-vs-MC ranking, the adaptive yoyo's turns in the thermocline, gamma = inf, the solvers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "areabench/problems/yoyo_params.hpp"
#include "areabench/registry.hpp"
#include "areabench/sim/track.hpp"
#include "areabench/sim/truth.hpp"
#include "areabench/sim/vehicle.hpp"
#include "areabench/solvers/param_solver.hpp"
#include "areabench/stats.hpp"
#include "helpers.hpp"
#include "yoyo_test_helpers.hpp"

namespace areabench {
namespace {

using test::params;

std::unique_ptr<Problem> yoyo_problem(const Instance& inst, const std::string& extra) {
  return make_problem("yoyo_params:" + extra, inst);
}

// Grid optimum vs the empirical (20, 0.5): on both MB06-like instances, f is evaluated by a fresh
// problem for (20, 0.5) (same seed: the same truths and noise) and the grid solver's optimum is at
// least as good. Linear evaluator, 12 truths.
TEST(YoyoParams, GridOptimumAtLeastAsGoodAsEmpirical) {
  for (const char* name : {"mb06-b5.json", "mb06-b5-lr400.json"}) {
    SCOPED_TRACE(name);
    const Instance inst = test::bundled(name);
    auto grid_problem = yoyo_problem(inst, "evaluator=linear,truths=12");
    auto grid = make_solver("grid");
    const SolveSummary s = grid->solve(*grid_problem, SolveOptions{});
    ASSERT_EQ(s.status, SolveStatus::Feasible) << s.message;
    ASSERT_EQ(s.solution.params.size(), 2u);
    EXPECT_EQ(s.evaluations, 16);
    auto fresh = yoyo_problem(inst, "evaluator=linear,truths=12");
    const double f_emp = fresh->objective().evaluate(params(20, 0.5));
    const double f_opt = fresh->objective().evaluate(s.solution);
    std::printf("%s: grid optimum p=%g gamma=%g f=%.6g, empirical f=%.6g %s\n", name, s.solution.params[0],
                s.solution.params[1], f_opt, f_emp, fresh->objective().unit().c_str());
    EXPECT_LE(f_opt, f_emp);
    EXPECT_EQ(s.stats.count("f(p=20,gamma=0.5)"), 1u);
    EXPECT_DOUBLE_EQ(s.stats.at("f(p=20,gamma=0.5)"), f_emp);  // common random numbers: reproducible
  }
}

// The grid's paired standard errors "dse(..)" of f(x) − f(empirical): recomputed from the
// problem's per-truth samples (their mean is f) at each of the 15 other points, and 0 at the
// empirical pair itself. Linear, 12 truths, mb06-b5.
TEST(YoyoParams, GridRecordsPairedStandardErrorsAgainstTheEmpiricalPair) {
  const Instance inst = test::bundled("mb06-b5.json");
  auto problem = yoyo_problem(inst, "evaluator=linear,truths=12");
  const SolveSummary s = make_solver("grid")->solve(*problem, SolveOptions{});
  ASSERT_EQ(s.status, SolveStatus::Feasible) << s.message;
  const auto& pp = dynamic_cast<const ParamProblem&>(*problem);
  const std::vector<double> s0 = pp.samples({20, 0.5});
  ASSERT_EQ(s0.size(), 12u);
  double mean0 = 0;
  for (double v : s0) mean0 += v / 12;
  EXPECT_NEAR(mean0, s.stats.at("f(p=20,gamma=0.5)"), 1e-9 * mean0);
  EXPECT_EQ(s.stats.at("dse(p=20,gamma=0.5)"), 0.0);
  int points = 0;
  for (double p : inst.yoyo.grid_p)
    for (double g : inst.yoyo.grid_gamma_per_s) {
      if (p == 20 && g == 0.5) continue;
      std::string label = "(";  // appended, not "(" + ...: a GCC 12 -Wrestrict false positive
      label += solvers::params_label(pp, {p, g}) + ")";
      ASSERT_EQ(s.stats.count("dse" + label), 1u) << label;
      const std::vector<double> sx = pp.samples({p, g});
      ASSERT_EQ(sx.size(), 12u);
      std::vector<double> d(12);
      for (int t = 0; t < 12; ++t) d[t] = sx[t] - s0[t];
      const double m = std::accumulate(d.begin(), d.end(), 0.0) / 12;
      double ss = 0;
      for (double v : d) ss += (v - m) * (v - m);
      EXPECT_NEAR(s.stats.at("dse" + label), std::sqrt(ss / 11 / 12), 1e-9 * (1 + std::abs(m))) << label;
      EXPECT_GT(s.stats.at("dse" + label), 0.0) << label;
      ++points;
    }
  EXPECT_EQ(points, 15);
}

// Depth band where the truth's |dc/dz| >= gamma within `tol` metres of z at range r.
bool near_gradient_band(const sim::TruthField& truth, double r, double z, double gamma, double tol) {
  for (double y = std::max(0.0, z - tol); y <= z + tol; y += 0.05) {
    const double g = std::abs(truth.c(r, y + 0.05) - truth.c(r, y - 0.05)) / 0.1;
    if (g >= gamma) return true;
  }
  return false;
}

// Ch. 6.3: the adaptive yoyo turns where the measured |dc/dz| has risen above gamma and fallen
// back, i.e. at the edge of the thermocline band of the truth it flies in; turns not forced by
// UB / LB / the seabed lie within one fit window (p samples of depth) of a depth where the truth's
// |dc/dz| >= gamma - 3 SE, SE = sqrt(Rw) / (dz sqrt(p(p^2-1)/12)) the noise of the least-squares
// slope (the estimate is the truth's mean gradient over the window plus that noise). Every truth
// has such turns (the test cannot pass vacuously).
TEST(YoyoController, TurnsInsideTheThermoclineBandOfEachTruth) {
  for (const char* name : {"mb06-b5.json", "mb06-b5-lr400.json"}) {
    SCOPED_TRACE(name);
    const Instance inst = test::bundled(name);
    const oa::OaModel model(inst);
    sim::TruthOptions to;
    to.seed = 1;
    const sim::TruthSet truths(model, to);
    const int p = 20;
    const double gamma = 0.5;
    const double dz_sample = inst.auv.sample_spacing_m() * std::sin(inst.auv.max_pitch_deg * M_PI / 180);
    const double window = p * dz_sample;
    const double slope_se = std::sqrt(inst.svp.noise_variance) / (dz_sample * std::sqrt(p * (p * p - 1.0) / 12.0));
    for (int t = 0; t < 5; ++t) {
      sim::YoyoController ctl(p, gamma);
      const sim::Track tr = sim::fly(inst, ctl, truths, t);
      const sim::TruthField truth = truths.truth(t);
      int adaptive = 0, near = 0;
      ASSERT_EQ(tr.kinds.size(), tr.vertices.size());
      for (size_t k = 1; k + 1 < tr.vertices.size(); ++k) {
        const double r = tr.vertices[k].x(), z = tr.vertices[k].y();
        if (tr.kinds[k] != sim::VertexKind::Adaptive) continue;  // forced by UB / LB / seabed
        const double floor = std::min(inst.auv.depth_max_m, inst.section.seabed_depth(r) - inst.auv.seabed_clearance_m);
        EXPECT_GT(z, inst.auv.depth_min_m - 1e-9);
        EXPECT_LT(z, floor + 1e-9);
        ++adaptive;
        near += near_gradient_band(truth, r, z, gamma - 3 * slope_se, window + 1.0);
      }
      SCOPED_TRACE("truth " + std::to_string(t));
      EXPECT_GE(adaptive, 5);
      EXPECT_EQ(near, adaptive);
    }
  }
}

// gamma = inf never triggers: the non-adaptive UB-LB yoyo (Ch. 8.4), the same track in every
// truth (vertices at UB and at min(LB, seabed - clearance)), so the linear objective has zero
// spread over truths.
TEST(YoyoController, InfiniteGammaIsTheNonAdaptiveYoyo) {
  for (const char* name : {"mb06-b5.json", "mb06-b5-lr400.json"}) {
    SCOPED_TRACE(name);
    const Instance inst = test::bundled(name);
    const oa::OaModel model(inst);
    const sim::TruthSet truths(model, sim::TruthOptions{});
    std::vector<sim::Track> tracks;
    for (int t = 0; t < 4; ++t) {
      sim::YoyoController ctl(20, HUGE_VAL);
      tracks.push_back(sim::fly(inst, ctl, truths, t));
    }
    ASSERT_GT(tracks[0].vertices.size(), 4u);
    for (size_t k = 1; k + 1 < tracks[0].vertices.size(); ++k) {
      EXPECT_NE(tracks[0].kinds[k], sim::VertexKind::Adaptive);
      const double r = tracks[0].vertices[k].x(), z = tracks[0].vertices[k].y();
      const double floor = std::min(inst.auv.depth_max_m, inst.section.seabed_depth(r) - inst.auv.seabed_clearance_m);
      EXPECT_TRUE(std::abs(z - inst.auv.depth_min_m) < 0.5 || std::abs(z - floor) < 0.5) << "vertex " << k << " at z = " << z;
    }
    for (int t = 1; t < 4; ++t) {
      ASSERT_EQ(tracks[t].vertices.size(), tracks[0].vertices.size());
      for (size_t k = 0; k < tracks[0].vertices.size(); ++k)
        EXPECT_NEAR((tracks[t].vertices[k] - tracks[0].vertices[k]).norm(), 0.0, 1e-9);
    }
    auto problem = yoyo_problem(inst, "evaluator=svp,truths=4");
    const auto d = problem->report(params(20, HUGE_VAL));
    EXPECT_EQ(d[1].name, "yoyo_svp.std_error");
    EXPECT_NEAR(d[1].value, 0.0, 1e-9 * d[0].value);
    // A finite gamma adapts: different tracks in different truths.
    const auto a = problem->report(params(20, 0.5));
    EXPECT_GT(a[1].value, 0.0);
  }
}

// Linear and MC rank candidates alike (Fig. 7-7 / 9-18 / 9-19), on both MB06-like instances. Cheap
// version of the benchmark (bench_yoyo --study --mc: the 16 grid points, 50 truths x 20
// realizations, rho = 0.988 ± 0.022 on mb06-b5 and 0.985 ± 0.012 on the 400 m twin):
// four candidates whose linear values are far apart, 6 truths x 8 realizations on a coarser PE grid.
TEST(YoyoParams, LinearAndMonteCarloAgreeOnWellSeparatedCandidates) {
  for (const char* name : {"mb06-b5.json", "mb06-b5-lr400.json"}) {
    SCOPED_TRACE(name);
    Instance inst = test::bundled(name);
    inst.acoustics.pe.dr_m = 20;
    inst.acoustics.pe.dz_m = 1;
    inst.acoustics.pe.pade_terms = 4;
    auto lin = yoyo_problem(inst, "evaluator=linear,truths=6");
    auto mc = yoyo_problem(inst, "evaluator=mc,truths=6,realizations=8");
    const std::vector<std::pair<double, double>> cands{{10, 0.1}, {20, 0.5}, {40, 1.3}, {20, HUGE_VAL}};
    std::vector<double> a, b;
    for (const auto& [p, g] : cands) {
      const auto dl = lin->report(params(p, g));
      const auto dm = mc->report(params(p, g));
      a.push_back(dl[0].value);
      b.push_back(dm[0].value);
      std::printf("p=%g gamma=%g linear %.5g ± %.2g, mc %.5g ± %.2g %s\n", p, g, dl[0].value, dl[1].value, dm[0].value,
                  dm[1].value, dm[0].unit.c_str());
    }
    const double rho = spearman_rank_correlation(a, b);
    std::printf("Spearman %.3f\n", rho);
    EXPECT_GE(rho, 0.7);
  }
}

TEST(YoyoSolvers, PathSolversAnswerUnsupportedAndViceVersa) {
  const Instance inst = test::bundled("small.json");
  auto yp = yoyo_problem(inst, "evaluator=svp,truths=2");
  for (const auto& info : solver_registry().all()) {
    auto s = info.make(Params(info.name, info.params, {}));
    const bool param = std::find(info.spaces.begin(), info.spaces.end(), DecisionSpace::IntegerReal) != info.spaces.end();
    EXPECT_EQ(s->supports(*yp), param) << info.name;
    if (!param) {
      SolveOptions o;
      o.budget.time_limit_s = 5;
      EXPECT_EQ(s->solve(*yp, o).status, SolveStatus::Unsupported) << info.name;
    }
  }
  auto path = make_problem("svp_path", inst);
  for (const char* n : {"grid", "lattice", "nlopt_gamma", "ga_mixed"}) {
    auto s = make_solver(n);
    EXPECT_FALSE(s->supports(*path)) << n;
    EXPECT_EQ(s->solve(*path, SolveOptions{}).status, SolveStatus::Unsupported) << n;
  }
}

// Every IntegerReal solver returns a point inside the bounds with p integer, scored by the shared
// objective; lattice and ga_mixed start from the empirical pair, so they are at least as good;
// the grid optimum bounds every solver that searches only grid points.
TEST(YoyoSolvers, SolversAgreeWithTheGridOnTheSvpEvaluator) {
  const Instance inst = test::bundled("mb06-b5.json");
  auto problem = yoyo_problem(inst, "evaluator=svp,truths=4");
  const double f_emp = problem->objective().evaluate(params(20, 0.5));
  const SolveSummary g = make_solver("grid")->solve(*problem, SolveOptions{});
  ASSERT_EQ(g.status, SolveStatus::Feasible);
  for (const char* spec : {"lattice", "nlopt_gamma:maxeval=6", "ga_mixed:pop=6,gens=2"}) {
    SCOPED_TRACE(spec);
    const SolveSummary s = make_solver(spec)->solve(*problem, SolveOptions{});
    ASSERT_EQ(s.status, SolveStatus::Feasible) << s.message;
    ASSERT_EQ(s.solution.params.size(), 2u);
    EXPECT_EQ(s.solution.params[0], std::round(s.solution.params[0]));
    EXPECT_GE(s.solution.params[0], inst.yoyo.p_min);
    EXPECT_LE(s.solution.params[1], inst.yoyo.gamma_max_per_s);
    const double f = problem->objective().evaluate(s.solution);
    if (std::string(spec) != "nlopt_gamma:maxeval=6") {
      EXPECT_LE(f, f_emp);
    }
    if (std::string(spec) == "lattice") {
      EXPECT_GE(f, g.solution.empty() ? f : problem->objective().evaluate(g.solution));
    }
  }
}

}  // namespace
}  // namespace areabench
