#include "areabench/problems/yoyo_params.hpp"

#include <algorithm>
#include <cmath>

#include "areabench/errors.hpp"
#include "areabench/limits.hpp"
#include "areabench/tl/linear_tl.hpp"
#include "areabench/tl/setup.hpp"

namespace areabench {

namespace {
yoyo::YoyoOptions choice_options(yoyo::YoyoOptions o, const YoyoStreams& st) {
  if (st.seeding == Seeding::Streams) o.seed = stream_seed("validation", o.seed);
  return o;
}
}  // namespace

YoyoParamsProblem::YoyoParamsProblem(const Instance& inst, yoyo::YoyoOptions opt, YoyoStreams streams)
    : objective_(std::make_unique<yoyo::YoyoObjective>(inst, choice_options(opt, streams))), streams_(streams) {
  streams_.key = opt.seed;
  if (streams_.seeding == Seeding::Streams)
    test_ = std::make_unique<yoyo::YoyoObjective>(*objective_, stream_seed("test", streams_.test_key),
                                                  streams_.test_truths > 0 ? streams_.test_truths : opt.truths);
  const YoyoSpec& Y = objective_->instance().yoyo;
  ParamVariable p{"p", "", true, static_cast<double>(Y.p_min), static_cast<double>(Y.p_max), {}};
  for (int v : Y.grid_p) p.grid.push_back(v);
  ParamVariable g{"gamma", "1/s", false, Y.gamma_min_per_s, Y.gamma_max_per_s, Y.grid_gamma_per_s};
  vars_ = {p, g};
}

std::vector<double> YoyoParamsProblem::default_point() const {
  const YoyoSpec& Y = objective_->instance().yoyo;
  return {static_cast<double>(Y.empirical_p), Y.empirical_gamma_per_s};
}

std::vector<double> YoyoParamsProblem::samples(const std::vector<double>& x) const {
  if (x.size() != 2) return {};
  const yoyo::YoyoScore sc = objective_->score(static_cast<int>(x[0]), x[1]);
  std::vector<double> v;
  v.reserve(sc.per_truth.size());
  for (const auto& t : sc.per_truth) v.push_back(t.posterior);
  return v;
}

void YoyoParamsProblem::check(const Solution& s) const {
  if (s.params.size() != 2)
    throw InfeasibleSolution("yoyo_params: expected params {p, gamma} (2 values), got " + std::to_string(s.params.size()));
  const double p = s.params[0], g = s.params[1];
  if (!std::isfinite(p) || p != std::floor(p) || p < 2 || p > 100000)
    throw InfeasibleSolution("yoyo_params: p must be an integer in [2, 100000] (CTD samples per |dc/dz| fit), got " +
                             std::to_string(p));
  if (std::isnan(g) || g < 0)
    throw InfeasibleSolution("yoyo_params: gamma must be >= 0 s^-1 (or inf: the non-adaptive yoyo), got " + std::to_string(g));
}

std::vector<ObjectiveValue> YoyoParamsProblem::report(const Solution& s) {
  check(s);
  return report_objective().details(s);
}

namespace {

// The problem's own parameters; the Jacobian options of the TL objectives are appended.
struct YoyoParamsConfig {
  std::string evaluator = "linear";
  int truths = 0;
  int realizations = 0;
  long long seed = -1;
  Seeding seeding = Seeding::Streams;
  std::uint64_t test_key = 1;
  int test_truths = 0;
  int threads = 0;
  double memo_mb = 0;
};

const ParamSet<YoyoParamsConfig>& yoyo_params_params() {
  static const ParamSet<YoyoParamsConfig> ps = [] {
    ParamSet<YoyoParamsConfig> s("yoyo_params");
    s.add("evaluator", &YoyoParamsConfig::evaluator,
          "linear (A at the principal estimate, Eq. 5.29) | mc (PE realizations per truth, Eq. 5.23) | svp (SVP variance, cheap)")
        .choices({"linear", "mc", "svp"});
    s.add("truths", &YoyoParamsConfig::truths, "truths T of the expectation (0: the instance's yoyo.truths)").range(0, 100000);
    s.add("realizations", &YoyoParamsConfig::realizations,
          "mc: posterior realizations R per truth (0: the instance's yoyo.realizations)")
        .range(0, 100000);
    s.add("seed", &YoyoParamsConfig::seed,
          "seed of truths and noise, common to every (p, gamma) (-1: the instance's yoyo.seed); seeding=streams: key "
          "of the validation stream every choice reads")
        .min(-1);
    s.add_enum("seeding", &YoyoParamsConfig::seeding, {{"streams", Seeding::Streams}, {"legacy", Seeding::Legacy}},
               "streams: solvers compare (p, gamma) on the validation stream (key seed), the reported figures fly the "
               "test stream (key test_key); legacy: one stream (seed) for both, the figures before issue 26");
    s.add("test_key", &YoyoParamsConfig::test_key,
          "seeding=streams: key of the test stream of the reported figures (no choice reads it)");
    s.add("test_truths", &YoyoParamsConfig::test_truths,
          "seeding=streams: truths of the reported figures (0: truths)")
        .range(0, 100000);
    s.add("threads", &YoyoParamsConfig::threads, "threads over truths (0: all cores)").range(0, 1024);
    s.add("memo_mb", &YoyoParamsConfig::memo_mb,
          "cap (MB) of the score and per-truth memo tables, least recently used evicted; results do not depend on it "
          "(0: AREABENCH_MEMO_MB, default 256)")
        .range(0, 1e6);
    s.check([](const YoyoParamsConfig& c) { return c.realizations == 1 ? "realizations must be 0 or >= 2" : std::string(); });
    return s;
  }();
  return ps;
}

}  // namespace

ProblemInfo yoyo_params_info() {
  std::vector<ParamSpec> params = yoyo_params_params().specs();
  for (const auto& j : tl::jacobian_param_specs()) params.push_back(j);
  return {"yoyo_params",
          "thermocline-oriented yoyo controller parameters (p, gamma) minimising the expected posterior TLr variance "
          "over truths (Eq. 6.8-6.10); evaluator linear, mc or svp",
          params,
          // Every single-section instance: the svp evaluator needs no acoustics; make() refuses linear / mc without.
          [](const Instance& inst) { return !inst.fleet; },
          [](const Instance& inst, const Params& p) -> std::unique_ptr<Problem> {
            const YoyoParamsConfig c = yoyo_params_params().read(p);
            yoyo::YoyoOptions o;
            o.evaluator = yoyo::parse_evaluator(c.evaluator);
            if (o.evaluator != yoyo::Evaluator::Svp && !tl::has_acoustics(inst))
              throw InputError(inst.file, "acoustics", "expected an acoustic set-up for the yoyo_params evaluator '" +
                                                           c.evaluator + "' (or use evaluator=svp)");
            o.truths = c.truths > 0 ? c.truths : inst.yoyo.truths;
            o.realizations = c.realizations > 0 ? c.realizations : inst.yoyo.realizations;
            o.seed = c.seed >= 0 ? static_cast<std::uint64_t>(c.seed) : inst.yoyo.seed;
            o.threads = c.threads;
            o.memo_mb = c.memo_mb;
            // One score f(p, gamma): T truths flown, each with R PE realizations (mc).
            if (o.evaluator == yoyo::Evaluator::MonteCarlo) {
              const double runs = static_cast<double>(std::max(o.truths, c.test_truths)) * o.realizations;
              check_mc_options("yoyo_params: evaluator=mc, truths=" + std::to_string(o.truths) + ", realizations=" +
                                   std::to_string(o.realizations) + " (0 or absent: the instance's yoyo block)",
                               runs, pe_march_ops(inst), runs * tl_point_bound(inst));
            }
            o.jacobian = tl::jacobian_options(p);
            return std::make_unique<YoyoParamsProblem>(inst, o, YoyoStreams{c.seeding, o.seed, c.test_key, c.test_truths});
          },
          "nothing beyond the instance (the linear and mc evaluators need its \"acoustics\" object)",
          {DecisionSpace::IntegerReal}};
}

}  // namespace areabench
