#include "areabench/yoyo/yoyo_objective.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "areabench/distribute.hpp"
#include "areabench/random.hpp"
#include "areabench/limits.hpp"
#include "areabench/oa/svp_variance.hpp"
#include "areabench/parallel.hpp"
#include "areabench/sim/track.hpp"
#include "areabench/sim/truth.hpp"
#include "areabench/sim/vehicle.hpp"
#include "areabench/tl/linear_tl.hpp"
#include "areabench/tl/mc_tl.hpp"

namespace areabench::yoyo {

const char* to_string(Evaluator e) {
  switch (e) {
    case Evaluator::Linear: return "linear";
    case Evaluator::MonteCarlo: return "mc";
    case Evaluator::Svp: return "svp";
  }
  return "?";
}

Evaluator parse_evaluator(const std::string& s) {
  if (s == "linear") return Evaluator::Linear;
  if (s == "mc") return Evaluator::MonteCarlo;
  if (s == "svp") return Evaluator::Svp;
  throw std::invalid_argument("yoyo evaluator must be linear, mc or svp (got '" + s + "')");
}

std::uint64_t truth_stream_seed(std::uint64_t seed, int t) {
  // SplitMix64-mixed (seed, t): decorrelated streams, the same for every candidate.
  return mix64(seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(t) + 0x632BE59BD9B4E019ull);
}

namespace {
// Bytes of one entry of each memo: the LruCache cost functions of both constructors. The keys are
// YoyoObjective::ReductionKey ((OA node, count) per datum) and McKey (truth, values).
std::size_t score_entry_bytes(const std::pair<int, double>&, const YoyoScore& v) {
  return sizeof(std::pair<int, double>) + sizeof(YoyoScore) + v.per_truth.capacity() * sizeof(TruthScore);
}
std::size_t reduction_entry_bytes(const std::vector<std::pair<int, double>>& k, const double&) {
  return sizeof(k) + k.capacity() * sizeof(std::pair<int, double>) + sizeof(double);
}
std::size_t mc_entry_bytes(const std::pair<int, std::vector<double>>& k, const TruthScore&) {
  return sizeof(k) + k.second.capacity() * sizeof(double) + sizeof(TruthScore);
}
}  // namespace

std::size_t YoyoObjective::memo_bytes(double memo_mb) {
  const double mb = memo_mb > 0 ? memo_mb : limits().memo_mb;
  if (!(mb > 0) || !std::isfinite(mb)) throw std::invalid_argument("yoyo: memo_mb must be a positive number of MB");
  return static_cast<std::size_t>(std::min(mb * 1024.0 * 1024.0, 1e18));
}

YoyoObjective::YoyoObjective(const Instance& inst, YoyoOptions opt)
    : inst_(std::make_shared<Instance>(inst)),
      opt_(std::move(opt)),
      scores_(memo_bytes(opt_.memo_mb) / 4, score_entry_bytes),
      reductions_(memo_bytes(opt_.memo_mb) / 4 * 3, reduction_entry_bytes),
      mc_memo_(memo_bytes(opt_.memo_mb) / 4 * 3, mc_entry_bytes) {
  if (opt_.truths < 1) throw std::invalid_argument("yoyo: truths must be >= 1 (got " + std::to_string(opt_.truths) + ")");
  if (opt_.evaluator == Evaluator::MonteCarlo && opt_.realizations < 2)
    throw std::invalid_argument("yoyo: realizations must be >= 2 (got " + std::to_string(opt_.realizations) + ")");
  svp_ = std::make_shared<oa::SvpVarianceObjective>(*inst_);
  sim::TruthOptions to;
  to.seed = opt_.seed;
  truths_ = std::make_unique<sim::TruthSet>(svp_->model(), to);
  switch (opt_.evaluator) {
    case Evaluator::Svp:
      unit_ = svp_->unit();
      prior_total_ = svp_->model().prior_total();
      unresolved_total_ = svp_->model().unresolved_total();
      break;
    case Evaluator::Linear: {
      tl::JacobianOptions jo = opt_.jacobian;
      linear_ = std::make_shared<tl::LinearTlObjective>(*inst_, jo);
      unit_ = linear_->unit();
      prior_total_ = linear_->prior_total();
      unresolved_total_ = linear_->unresolved_total();
      break;
    }
    case Evaluator::MonteCarlo: {
      tl::McOptions mo;
      mo.truths = opt_.truths;
      mo.realizations = opt_.realizations;
      mo.seed = opt_.seed;
      mo.threads = 1;  // the truths run in parallel here
      mc_ = std::make_shared<tl::MonteCarloTl>(*inst_, mo);
      unit_ = tl::tl_variance_unit(*inst_);
      break;
    }
  }
}

YoyoObjective::YoyoObjective(const YoyoObjective& other, std::uint64_t seed, int truths)
    : inst_(other.inst_),
      opt_(other.opt_),
      svp_(other.svp_),
      linear_(other.linear_),
      mc_(other.mc_),
      unit_(other.unit_),
      prior_total_(other.prior_total_),
      unresolved_total_(other.unresolved_total_),
      scores_(memo_bytes(opt_.memo_mb) / 4, score_entry_bytes),
      reductions_(memo_bytes(opt_.memo_mb) / 4 * 3, reduction_entry_bytes),
      mc_memo_(memo_bytes(opt_.memo_mb) / 4 * 3, mc_entry_bytes) {
  if (truths < 1) throw std::invalid_argument("yoyo: truths must be >= 1 (got " + std::to_string(truths) + ")");
  opt_.seed = seed;
  opt_.truths = truths;
  sim::TruthOptions to;
  to.seed = seed;
  truths_ = std::make_unique<sim::TruthSet>(svp_->model(), to);
}

YoyoObjective::~YoyoObjective() = default;

std::string YoyoObjective::name() const { return std::string("yoyo_") + to_string(opt_.evaluator); }

LruCacheStats YoyoObjective::truth_memo_stats() const {
  return opt_.evaluator == Evaluator::MonteCarlo ? mc_memo_.stats() : reductions_.stats();
}

TruthScore YoyoObjective::score_truth(int p, double gamma, int t) const {
  sim::YoyoController ctl(p, gamma);
  const sim::Track track = sim::fly(*inst_, ctl, *truths_, t);
  const oa::OaGrid& grid = svp_->model().grid();
  const oa::DataSet d = sim::project_track(grid, track);
  TruthScore s;
  s.samples = static_cast<long long>(track.samples.size());
  s.turns = track.turns();
  if (opt_.evaluator == Evaluator::MonteCarlo) {
    const Eigen::VectorXd values = sim::datum_values(grid, track, d);
    McKey key{t, {}};
    key.second.reserve(3 * d.size());
    for (size_t i = 0; i < d.size(); ++i) key.second.insert(key.second.end(), {double(d[i].node), d[i].count, values[i]});
    if (auto hit = mc_memo_.get(key)) return *hit;
    const tl::McTruthResult r = mc_->posterior_given_data(d, values, opt_.realizations, truth_stream_seed(opt_.seed, t));
    s.posterior = r.value;
    s.std_error = r.std_error;
    mc_memo_.put(key, s);
    return s;
  }
  ReductionKey key;
  key.reserve(d.size());
  for (const auto& x : d) key.emplace_back(x.node, x.count);
  std::sort(key.begin(), key.end());
  double red;
  if (auto hit = reductions_.get(key)) {
    red = *hit;
  } else {
    // Concurrent misses on one key may both compute (identical values); the last put wins.
    red = opt_.evaluator == Evaluator::Linear ? linear_->reduction(d) : svp_->reduction(d);
    reductions_.put(key, red);
  }
  s.posterior = prior_total_ - red + unresolved_total_;
  return s;
}

YoyoScore YoyoObjective::score(int p, double gamma) const {
  const auto key = std::make_pair(p, gamma);
  if (auto hit = scores_.get(key)) return *hit;
  YoyoScore r;
  r.truths = opt_.truths;
  r.per_truth.resize(opt_.truths);
  // Under MPI each rank scores its share of the truths (areabench/distribute.hpp); the sums
  // below run over every truth in truth order on every rank.
  dist::Split split("yoyo truths", opt_.truths, 4);
  const std::vector<int>& mine = split.local_jobs();
  split.run(
      [&] {
        parallel_jobs(static_cast<int>(mine.size()), resolve_thread_count(opt_.threads), [] { return 0; },
                      [&](int&, int i) { r.per_truth[mine[i]] = score_truth(p, gamma, mine[i]); });
      },
      [&](int t, double* row) {
        const TruthScore& s = r.per_truth[t];
        row[0] = s.posterior;
        row[1] = s.std_error;
        row[2] = static_cast<double>(s.samples);
        row[3] = s.turns;
      },
      [&](int t, const double* row) {
        r.per_truth[t] = {row[0], row[1], static_cast<long long>(row[2]), static_cast<int>(row[3])};
      });
  double sum = 0;
  for (const auto& s : r.per_truth) sum += s.posterior;
  r.value = sum / r.truths;
  double ss = 0;
  for (const auto& s : r.per_truth) ss += (s.posterior - r.value) * (s.posterior - r.value);
  r.std_error = r.truths >= 2 ? std::sqrt(ss / (r.truths - 1) / r.truths) : 0.0;
  if (opt_.evaluator == Evaluator::MonteCarlo) {
    r.pe_runs = static_cast<long long>(r.truths) * opt_.realizations;
    // A-priori total by the same estimator, shared by all candidates.
    r.prior_total = std::nan("");
  } else {
    r.prior_total = prior_total_ + unresolved_total_;
  }
  scores_.put(key, r);
  return r;
}

std::vector<std::pair<std::pair<int, double>, YoyoScore>> YoyoObjective::scored() const {
  std::vector<std::pair<std::pair<int, double>, YoyoScore>> out;
  scores_.for_each([&](const std::pair<int, double>& k, const YoyoScore& v) { out.emplace_back(k, v); });
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  return out;
}

std::vector<sim::Track> YoyoObjective::tracks(int p, double gamma, int count) const {
  const int n = count <= 0 ? opt_.truths : count;
  std::vector<sim::Track> out(n);
  for (int t = 0; t < n; ++t) {
    sim::YoyoController ctl(p, gamma);
    out[t] = sim::fly(*inst_, ctl, *truths_, t);
  }
  return out;
}

namespace {
void read_params(const Solution& s, int& p, double& gamma) {
  if (s.params.size() != 2) throw std::invalid_argument("yoyo: expected params {p, gamma}");
  p = static_cast<int>(std::lround(s.params[0]));
  gamma = s.params[1];
}
}  // namespace

double YoyoObjective::do_evaluate(const Solution& s) {
  int p;
  double g;
  read_params(s, p, g);
  return score(p, g).value;
}

std::vector<ObjectiveValue> YoyoObjective::details(const Solution& s) const {
  int p;
  double g;
  read_params(s, p, g);
  const YoyoScore r = score(p, g);
  const std::string n = name();
  std::vector<ObjectiveValue> v{{n + ".posterior", r.value, unit_},
                                {n + ".std_error", r.std_error, unit_},
                                {n + ".truths", static_cast<double>(r.truths), "truths"}};
  if (std::isfinite(r.prior_total)) {
    // As svp_variance and linear_tl: prior_total without the unresolved Λc2 part, which is its
    // own figure; posterior = prior_total − reduction + unresolved_total.
    v.push_back({n + ".prior_total", r.prior_total - unresolved_total_, unit_});
    v.push_back({n + ".unresolved_total", unresolved_total_, unit_});
    v.push_back({n + ".reduction", r.prior_total - r.value, unit_});
  }
  if (opt_.evaluator == Evaluator::MonteCarlo) {
    v.push_back({n + ".realizations", static_cast<double>(opt_.realizations), "realizations per truth"});
    v.push_back({n + ".pe_runs", static_cast<double>(r.pe_runs), "PE runs"});
  }
  return v;
}

}  // namespace areabench::yoyo
