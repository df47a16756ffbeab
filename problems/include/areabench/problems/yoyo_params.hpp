#pragma once
// The yoyo_params problem (thesis Ch. 6.3, Eq. 6.8-6.10; Ch. 7.2; Ch. 9.4): choose the parameters
// of the thermocline-oriented yoyo controller, p (integer >= 2: CTD samples in the least-squares
// |dc/dz| window) and gamma (>= 0 s^-1: the threshold; +inf = the non-adaptive UB-LB yoyo), to
// minimise f(p, gamma) = E_truth[tr{var(TLr)} ∘ W] (objectives/yoyo). Decision space IntegerReal,
// Solution.params = {p, gamma}. Search bounds, the grid and the empirical (20, 0.5) come from the
// instance's yoyo block (instances/README.md); problem parameters choose the evaluator and
// override the instance's truths / realizations / seed.
// Seed streams (issue 26, `seeding`): with streams (default) every choice (the objective a solver
// evaluates, its standard errors and per-truth samples) reads the validation stream, truths of
// seed stream_seed("validation", seed); report() (the figures a run records) flies the test
// stream, test_truths truths of seed stream_seed("test", test_key), which no choice reads.
// legacy: one stream, seed, for both (the figures before issue 26).
#include <memory>

#include "areabench/problem.hpp"
#include "areabench/random.hpp"
#include "areabench/registry.hpp"
#include "areabench/yoyo/yoyo_objective.hpp"

namespace areabench {

struct YoyoStreams {
  Seeding seeding = Seeding::Streams;
  std::uint64_t key = 1;       // the `seed` given (validation key; legacy: the seed itself)
  std::uint64_t test_key = 1;  // streams: key of the test stream
  int test_truths = 0;         // streams: truths of report() (0: the truths of the choice)
};

class YoyoParamsProblem : public ParamProblem {
 public:
  // opt.seed is the key; the streams' seeds are derived here.
  YoyoParamsProblem(const Instance& inst, yoyo::YoyoOptions opt, YoyoStreams streams = {Seeding::Legacy, 0, 1, 0});
  std::string name() const override { return "yoyo_params"; }
  const Instance& instance() const override { return objective_->instance(); }
  Objective& objective() override { return *objective_; }
  // The objective of the choices (validation stream; legacy: the only one).
  const yoyo::YoyoObjective& yoyo_objective() const { return *objective_; }
  // The objective of report() (test stream; legacy: yoyo_objective()).
  const yoyo::YoyoObjective& report_objective() const { return test_ ? *test_ : *objective_; }
  const YoyoStreams& streams() const { return streams_; }
  // p integer in [2, 100000], gamma >= 0 or +inf (not NaN); throws InfeasibleSolution naming it.
  void check(const Solution& s) const override;
  std::vector<ObjectiveValue> report(const Solution& s) override;
  const std::vector<ParamVariable>& variables() const override { return vars_; }
  std::vector<double> default_point() const override;
  // Per-truth posterior totals at {p, gamma} (the truths and noise are common to every point).
  std::vector<double> samples(const std::vector<double>& x) const override;

 private:
  std::unique_ptr<yoyo::YoyoObjective> objective_;
  std::unique_ptr<yoyo::YoyoObjective> test_;  // streams only
  YoyoStreams streams_;
  std::vector<ParamVariable> vars_;
};

ProblemInfo yoyo_params_info();

}  // namespace areabench
