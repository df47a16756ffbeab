// Seed streams of yoyo_params (issue 26): every choice reads the validation stream (key seed), the
// reported figures the test stream (key test_key); seeding=legacy is the single stream of before.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "areabench/problems/yoyo_params.hpp"
#include "areabench/registry.hpp"
#include "areabench/runner/solve_json.hpp"
#include "helpers.hpp"
#include "yoyo_test_helpers.hpp"

namespace areabench {
namespace {

using test::params;

// The grid solver's choice, every figure it recorded (f, se, paired dse of all 16 points) and the
// per-truth samples at the chosen point are identical whatever test_key; the reported figure
// (report(), what a run stores) differs, and is not the figure the choice saw. svp evaluator, 4
// truths, mb06-b5.
TEST(YoyoStreams, ChoiceDoesNotReadTheTestKey) {
  const Instance inst = test::bundled("mb06-b5.json");
  auto a = make_problem("yoyo_params:evaluator=svp,truths=4,test_key=1", inst);
  auto b = make_problem("yoyo_params:evaluator=svp,truths=4,test_key=2", inst);
  const SolveSummary sa = make_solver("grid")->solve(*a, SolveOptions{});
  const SolveSummary sb = make_solver("grid")->solve(*b, SolveOptions{});
  ASSERT_EQ(sa.status, SolveStatus::Feasible) << sa.message;
  ASSERT_EQ(sb.status, SolveStatus::Feasible) << sb.message;
  EXPECT_EQ(sa.solution.params, sb.solution.params);
  EXPECT_EQ(sa.stats, sb.stats);
  EXPECT_GE(sa.stats.size(), 16u);
  const auto& pa = dynamic_cast<const ParamProblem&>(*a);
  const auto& pb = dynamic_cast<const ParamProblem&>(*b);
  EXPECT_EQ(pa.samples(sa.solution.params), pb.samples(sb.solution.params));
  const auto ra = a->report(sa.solution), rb = b->report(sb.solution);
  ASSERT_EQ(ra[0].name, "yoyo_svp.posterior");
  EXPECT_NE(ra[0].value, rb[0].value);
  // The test stream is not the validation stream: at an adaptive point the figures differ.
  EXPECT_NE(a->report(params(20, 0.5))[0].value, a->objective().evaluate(params(20, 0.5)));
  // solve --json states the streams.
  const nlohmann::json j = runner::yoyo_streams_json(*a);
  EXPECT_EQ(j.at("seeding"), "streams");
  EXPECT_EQ(j.at("test").at("key"), 1u);
  EXPECT_EQ(j.at("validation").at("key"), inst.yoyo.seed);
  EXPECT_EQ(j.at("test").at("truths"), 4);
  EXPECT_NE(j.at("test").at("seed"), j.at("validation").at("seed"));
}

// legacy: one stream; the choice's and the report's figures are the same numbers, those of a
// YoyoObjective on the seed itself (the figures before issue 26). test_truths sets the reported
// truths only (streams).
TEST(YoyoStreams, LegacyIsTheSingleSeedStreamAndTestTruthsSizeTheReport) {
  const Instance inst = test::bundled("mb06-b5.json");
  auto legacy = make_problem("yoyo_params:evaluator=svp,truths=4,seeding=legacy,test_key=7", inst);
  yoyo::YoyoOptions o;
  o.evaluator = yoyo::Evaluator::Svp;
  o.truths = 4;
  o.seed = inst.yoyo.seed;
  yoyo::YoyoObjective direct(inst, o);
  const double f = direct.evaluate(params(20, 0.5));
  EXPECT_EQ(legacy->objective().evaluate(params(20, 0.5)), f);
  EXPECT_EQ(legacy->report(params(20, 0.5))[0].value, f);
  EXPECT_EQ(runner::yoyo_streams_json(*legacy).at("seeding"), "legacy");

  auto big = make_problem("yoyo_params:evaluator=svp,truths=4,test_truths=9", inst);
  double reported_truths = -1;
  for (const auto& v : big->report(params(20, 0.5)))
    if (v.name == "yoyo_svp.truths") reported_truths = v.value;
  EXPECT_EQ(reported_truths, 9.0);
  EXPECT_EQ(dynamic_cast<const ParamProblem&>(*big).samples({20, 0.5}).size(), 4u);
}

// The Monte-Carlo evaluator: the same split for the PE realization streams. evaluate() (a
// solver's comparison) is the same whatever test_key, report() is not. Coarse PE grid, 2 truths x
// 2 realizations.
TEST(YoyoStreams, MonteCarloEvaluatorReportsOnTheTestStream) {
  Instance inst = test::bundled("mb06-b5.json");
  inst.acoustics.pe.dr_m = 20;
  inst.acoustics.pe.dz_m = 1;
  inst.acoustics.pe.pade_terms = 4;
  auto a = make_problem("yoyo_params:evaluator=mc,truths=2,realizations=2,threads=1,test_key=1", inst);
  auto b = make_problem("yoyo_params:evaluator=mc,truths=2,realizations=2,threads=1,test_key=2", inst);
  const Solution x = params(20, HUGE_VAL);  // the same track in every truth: only the MC streams differ
  EXPECT_EQ(a->objective().evaluate(x), b->objective().evaluate(x));
  const double ta = a->report(x)[0].value, tb = b->report(x)[0].value;
  EXPECT_GT(ta, 0.0);
  EXPECT_NE(ta, tb);
  EXPECT_NE(ta, a->objective().evaluate(x));
}

}  // namespace
}  // namespace areabench
