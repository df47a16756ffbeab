#include "areabench/problems/adaptive_routing.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <limits>
#include <mutex>
#include <nlohmann/json.hpp>
#include <random>
#include <stdexcept>

#include "areabench/distribute.hpp"
#include "areabench/random.hpp"
#include "areabench/errors.hpp"
#include "areabench/limits.hpp"
#include "areabench/graph.hpp"
#include "areabench/routing/policy.hpp"
#include "areabench/oa/oa.hpp"
#include "areabench/sim/track.hpp"
#include "areabench/sim/truth.hpp"
#include "areabench/tl/linear_tl.hpp"
#include "areabench/tl/mc_tl.hpp"
#include "areabench/tl/setup.hpp"

namespace areabench {

namespace {

int segment_of(double r, double dr, int N) {
  const int s = static_cast<int>(std::floor(r / dr + 1e-9)) + 1;
  return std::clamp(s, 1, N);
}

void mean_se(const std::vector<double>& v, double& mean, double& se) {
  const int n = static_cast<int>(v.size());
  mean = 0;
  for (double x : v) mean += x;
  mean /= std::max(1, n);
  double ss = 0;
  for (double x : v) ss += (x - mean) * (x - mean);
  se = n >= 2 ? std::sqrt(ss / (n - 1) / n) : 0.0;
}

class SimSource : public routing::FeatureSource {
 public:
  SimSource(const RoutingSimulation& s, int t) : s_(s), t_(t) {}
  const double* segment(int stage, double zf, double zt) const override {
    const int i = s_.segment_index(stage, zf, zt);
    if (i < 0) throw std::logic_error("routing evaluation: a segment of the policy's tree was not simulated");
    return s_.segment_features(t_, i);
  }

 private:
  const RoutingSimulation& s_;
  int t_;
};

}  // namespace

int RoutingSimulation::segment_index(int stage, double zf, double zt) const {
  for (size_t i = 0; i < segments.size(); ++i) {
    const auto& g = segments[i];
    if (g.stage == stage && std::abs(g.z_from - zf) <= 1e-6 && std::abs(g.z_to - zt) <= 1e-6) return static_cast<int>(i);
  }
  return -1;
}

class RoutingObjective : public Objective {
 public:
  explicit RoutingObjective(AdaptiveRoutingProblem& p) : p_(p) {}
  std::string name() const override { return "routing_mc_tl"; }
  std::string unit() const override { return p_.unit(); }
  Sense sense() const override { return Sense::Minimize; }
  std::vector<ObjectiveValue> details(const Solution& s) const override;

 protected:
  double do_evaluate(const Solution& s) override {
    const routing::Policy pol = routing::parse_policy(s.policy_json, "(policy)");
    return p_.evaluate_policy(pol).policy_mean;
  }

 private:
  AdaptiveRoutingProblem& p_;
};

struct AdaptiveRoutingProblem::Impl {
  Instance inst;
  std::unique_ptr<PathGraph> graph;
  std::unique_ptr<tl::MonteCarloTl> mc;
  std::unique_ptr<tl::RelinearisedTl> relin;  // terminal_cost = relin_tl
  std::unique_ptr<sim::TruthSet> truths;  // legacy single stream (seed)
  std::unique_ptr<RoutingObjective> objective;
  std::string unit;
  std::mutex cache_mu;
  std::map<std::string, std::shared_ptr<const RoutingSimulation>> test_cache;
  std::map<std::string, std::shared_ptr<const RoutingSimulation>> sim_cache;  // simulate_cached
  std::map<std::string, std::vector<int>> plan_cache;                         // replan / rollout choices
  std::map<std::string, std::vector<std::vector<double>>> plan_weights;       // prior=mixture: regime weights per truth
  std::map<std::uint64_t, std::unique_ptr<sim::TruthSet>> stream_truths;      // seeding=streams, per seed
  long long plan_pe_runs = 0;
  double plan_seconds = 0;
  double prior = -1;  // mc_tl a-priori TLr variance (prior_variance), -1 until computed
  const sim::TruthSet& truth_set(std::uint64_t seed, std::uint64_t legacy_seed) {
    if (seed == legacy_seed) return *truths;
    std::lock_guard<std::mutex> lk(cache_mu);
    auto& slot = stream_truths[seed];
    if (!slot) {
      sim::TruthOptions to;
      to.seed = seed;
      slot = std::make_unique<sim::TruthSet>(mc->model(), to);
    }
    return *slot;
  }
};

AdaptiveRoutingProblem::AdaptiveRoutingProblem(const Instance& inst, RoutingSimOptions sim, int test_truths)
    : impl_(std::make_unique<Impl>()), sim_(sim), test_truths_(test_truths) {
  if (sim_.realizations < 2) throw std::invalid_argument("adaptive_routing: realizations must be >= 2");
  if (test_truths_ < 1) throw std::invalid_argument("adaptive_routing: test_truths must be >= 1");
  impl_->inst = inst;
  impl_->graph = std::make_unique<PathGraph>(impl_->inst);
  tl::McOptions mo;
  mo.truths = 1;
  mo.realizations = sim_.realizations;
  mo.seed = sim_.seed;
  mo.threads = sim_.threads;
  impl_->mc = std::make_unique<tl::MonteCarloTl>(impl_->inst, mo);
  if (sim_.terminal_cost == TerminalCost::RelinTl) {
    tl::JacobianOptions jo;  // TLr by the tangent PE, as linear_tl's default
    jo.threads = sim_.threads;
    impl_->relin = std::make_unique<tl::RelinearisedTl>(impl_->inst, jo);
  }
  sim::TruthOptions to;
  to.seed = sim_.seed;
  impl_->truths = std::make_unique<sim::TruthSet>(impl_->mc->model(), to);
  impl_->unit = tl::tl_variance_unit(impl_->inst);
  impl_->objective = std::make_unique<RoutingObjective>(*this);
}

AdaptiveRoutingProblem::~AdaptiveRoutingProblem() = default;

const Instance& AdaptiveRoutingProblem::instance() const { return impl_->inst; }
Objective& AdaptiveRoutingProblem::objective() { return *impl_->objective; }
std::string AdaptiveRoutingProblem::unit() const { return impl_->unit; }

const char* to_string(TerminalCost c) { return c == TerminalCost::McTl ? "mc_tl" : "relin_tl"; }
const char* to_string(TruthStream s) {
  switch (s) {
    case TruthStream::Test: return "test";
    case TruthStream::Train: return "train";
    case TruthStream::Validation: return "validation";
  }
  return "?";
}

StreamInfo AdaptiveRoutingProblem::stream_info(TruthStream s) const {
  StreamInfo i;
  i.stream = s;
  i.seeding = sim_.seeding;
  if (sim_.seeding == Seeding::Legacy) {
    i.key = sim_.seed;
    i.seed = sim_.seed;
    i.first = s == TruthStream::Test ? 0 : s == TruthStream::Train ? kTrainTruthBase : kValidationTruthBase;
    return i;
  }
  i.key = s == TruthStream::Test ? sim_.test_key : sim_.seed;
  i.seed = stream_seed(to_string(s), i.key);
  // A derived seed equal to the legacy seed would alias the legacy TruthSet (never in practice).
  if (i.seed == sim_.seed) i.seed ^= 0x5bd1e995ull;
  return i;
}

double AdaptiveRoutingProblem::prior_variance() {
  {
    std::lock_guard<std::mutex> lk(impl_->cache_mu);
    if (impl_->prior >= 0) return impl_->prior;
  }
  // The thesis's 200 Monte-Carlo runs (Ch. 9.3), or more when the problem asks for more.
  const double v = impl_->mc->prior(std::max(200, sim_.realizations), tl::Field::Tlr).value;
  std::lock_guard<std::mutex> lk(impl_->cache_mu);
  impl_->prior = v;
  return v;
}

long long AdaptiveRoutingProblem::planning_pe_runs() const { return impl_->plan_pe_runs; }
double AdaptiveRoutingProblem::planning_seconds() const { return impl_->plan_seconds; }

std::string AdaptiveRoutingProblem::terminal_cost_what() const {
  return sim_.terminal_cost == TerminalCost::McTl
             ? "Monte-Carlo posterior tr{var(TLr) o W} given the truth's CTD data (Eq. 6.4)"
             : "TLr re-linearised at the truth's OA posterior mean c(+): tr(W A(c+) P+ A(c+)^T) + Lambda_c2 tr(W A(c+) "
               "A(c+)^T), A by the tangent PE at c(+) (Eq. 6.4 with Eq. 5.28-5.29)";
}

void AdaptiveRoutingProblem::check_candidates(const std::vector<std::vector<double>>& cands) const {
  if (cands.empty()) throw InfeasibleSolution("routing policy: no candidate path");
  for (size_t c = 0; c < cands.size(); ++c) {
    try {
      impl_->graph->nodes_of(cands[c]);
    } catch (const InfeasibleSolution& e) {
      throw InfeasibleSolution("routing candidate " + std::to_string(c) + ": " + e.what());
    }
  }
  try {
    routing::tree_nodes(cands, 0);
  } catch (const std::invalid_argument& e) {
    throw InfeasibleSolution(e.what());
  }
}

void AdaptiveRoutingProblem::check(const Solution& s) const {
  if (s.policy_json.empty()) throw InfeasibleSolution("adaptive_routing: the solution has no policy");
  routing::Policy p;
  try {
    p = routing::parse_policy(s.policy_json, "(policy)");
  } catch (const InputError& e) {
    throw InfeasibleSolution(std::string("routing policy: ") + e.what());
  }
  if (std::abs(p.stage_spacing_m - impl_->inst.graph.stage_spacing_m) > 1e-9)
    throw InfeasibleSolution("routing policy: stage_spacing_m differs from the instance's graph.stage_spacing_m");
  check_candidates(p.candidates);
}

namespace {
// The simulation tables grow with the truths asked for (test_truths, a solver's T_train or
// validation_truths): refused before they are allocated (std::invalid_argument).
void check_simulation_memory(int count, int C, int G, int groups) {
  const std::string mem = over_memory("the routing simulation tables (" + std::to_string(count) + " truths x " +
                                          std::to_string(C) + " candidates, " + std::to_string(G) + " segments x " +
                                          std::to_string(groups) + " feature groups)",
                                      8.0 * count * (2.0 * C + static_cast<double>(G) * groups + 2));
  if (!mem.empty()) throw std::invalid_argument("adaptive_routing: expected " + mem);
}
}  // namespace

RoutingSimulation AdaptiveRoutingProblem::simulate(const std::vector<std::vector<double>>& cands, int groups, int first,
                                                   int count, const std::function<void(int, int)>& progress) const {
  StreamInfo si;
  si.stream = first >= kValidationTruthBase ? TruthStream::Validation : first >= kTrainTruthBase ? TruthStream::Train : TruthStream::Test;
  si.seeding = Seeding::Legacy;
  si.key = si.seed = sim_.seed;
  si.first = first;
  return simulate_stream(cands, groups, si, count, progress);
}

RoutingSimulation AdaptiveRoutingProblem::simulate(const std::vector<std::vector<double>>& cands, int groups, TruthStream stream,
                                                   int count, const std::function<void(int, int)>& progress) const {
  return simulate_stream(cands, groups, stream_info(stream), count, progress);
}

std::shared_ptr<const RoutingSimulation> AdaptiveRoutingProblem::simulate_cached(const std::vector<std::vector<double>>& cands,
                                                                                 int groups, TruthStream stream, int count,
                                                                                 const std::function<void(int, int)>& progress) const {
  const std::string key = nlohmann::json(cands).dump() + "|" + std::to_string(groups) + "|" + to_string(stream) + "|" +
                          std::to_string(count);
  {
    std::lock_guard<std::mutex> lk(impl_->cache_mu);
    auto it = impl_->sim_cache.find(key);
    if (it != impl_->sim_cache.end()) return it->second;
  }
  auto sim = std::make_shared<const RoutingSimulation>(simulate(cands, groups, stream, count, progress));
  std::lock_guard<std::mutex> lk(impl_->cache_mu);
  auto& slot = impl_->sim_cache[key];
  if (!slot) slot = sim;
  return slot;
}

RoutingSimulation AdaptiveRoutingProblem::simulate_stream(const std::vector<std::vector<double>>& cands, int groups,
                                                          const StreamInfo& si, int count,
                                                          const std::function<void(int, int)>& progress) const {
  const int first = si.first;
  const sim::TruthSet& truths = impl_->truth_set(si.seed, sim_.seed);
  const auto t0 = std::chrono::steady_clock::now();
  check_candidates(cands);
  if (groups < 1) throw std::invalid_argument("adaptive_routing: feature groups must be >= 1");
  const Instance& I = impl_->inst;
  const oa::OaGrid& grid = impl_->mc->model().grid();
  const int N = I.stages();
  const double dr = I.graph.stage_spacing_m;
  const int C = static_cast<int>(cands.size());
  RoutingSimulation out;
  out.truths = count;
  out.stream = si;
  out.candidates = C;
  out.groups = groups;
  // Tracks (positions only), their data sets (truth-independent), and the distinct segments.
  std::vector<sim::Track> tracks(C);
  std::vector<oa::DataSet> data(C);
  std::vector<std::vector<int>> seg_of_sample(C);  // per candidate sample: distinct-segment index
  std::vector<std::vector<int>> seg_first(C);      // per candidate and stage: first sample index
  std::vector<std::vector<sim::TrackSample>> seg_samples;  // distinct segment -> sample positions
  for (int c = 0; c < C; ++c) {
    tracks[c] = sim::path_track(I, cands[c]);
    data[c] = sim::project_track(grid, tracks[c]);
    const auto& S = tracks[c].samples;
    seg_of_sample[c].resize(S.size());
    for (size_t i = 0; i < S.size(); ++i) {
      const int s = segment_of(S[i].r_m, dr, N);
      int id = out.segment_index(s, cands[c][s - 1], cands[c][s]);
      if (id < 0) {
        id = static_cast<int>(out.segments.size());
        out.segments.push_back({s, cands[c][s - 1], cands[c][s]});
        seg_samples.emplace_back();
      }
      // The first candidate flying a segment defines its samples; the others index into them.
      seg_of_sample[c][i] = id;
    }
  }
  // Sample lists per distinct segment (from the first candidate that flies it), and per
  // candidate sample its index within its segment.
  std::vector<std::vector<int>> pos_in_seg(C);
  std::vector<char> filled(out.segments.size(), 0);
  for (int c = 0; c < C; ++c) {
    const auto& S = tracks[c].samples;
    pos_in_seg[c].resize(S.size());
    std::vector<int> next(out.segments.size(), 0);
    std::vector<char> mine(out.segments.size(), 0);
    for (size_t i = 0; i < S.size(); ++i) {
      const int id = seg_of_sample[c][i];
      if (!filled[id]) {
        mine[id] = 1;
        seg_samples[id].push_back(S[i]);
      }
      pos_in_seg[c][i] = next[id]++;
    }
    for (size_t id = 0; id < mine.size(); ++id)
      if (mine[id]) filled[id] = 1;
  }
  const int G = static_cast<int>(out.segments.size());
  check_simulation_memory(count, C, G, groups);
  out.cost.assign(static_cast<size_t>(count) * C, 0.0);
  out.cost_se.assign(out.cost.size(), 0.0);
  out.features.assign(static_cast<size_t>(count) * G * groups, 0.0);
  out.truth_ids.resize(count);
  out.regime.assign(count, -1);
  const auto& shifts = I.routing ? I.routing->regime_shift_m : std::vector<double>{};
  std::vector<std::vector<sim::TrackSample>> measured(G);
  std::vector<routing::CtdSample> buf;
  // Under MPI each rank flies its share of the truths (areabench/distribute.hpp); a truth's row:
  // truth id, regime, costs, their SEs, features. Seeds are per truth, so the rows do not depend
  // on the rank that computed them.
  const int F = G * groups;
  dist::Split split("routing truths", count, 2 + 2 * C + F);
  double pe_runs = 0, jacobians = 0, jacobian_s = 0;  // this rank's part, summed over the ranks
  split.add_total(&pe_runs);
  split.add_total(&jacobians);
  split.add_total(&jacobian_s);
  split.run([&] {
  for (int ti = 0; ti < count; ++ti) {
    if (!split.mine(ti)) continue;
    const int t = first + ti;
    out.truth_ids[ti] = t;
    const sim::TruthField field = truths.truth(t);
    double shift = 0;
    if (!shifts.empty()) {
      out.regime[ti] = static_cast<int>(splitmix64(si.seed * 0x100000001b3ull + static_cast<std::uint64_t>(t) + 0x7e9) % shifts.size());
      shift = shifts[out.regime[ti]] * sim_.regime_scale;
    }
    for (int g = 0; g < G; ++g) {
      measured[g] = seg_samples[g];
      buf.resize(measured[g].size());
      for (size_t i = 0; i < measured[g].size(); ++i) {
        auto& s = measured[g][i];
        const double truth = shifts.empty() ? field.c(s.r_m, s.z_m) : field.mean(s.r_m, std::max(0.0, s.z_m - shift)) + field.c1(s.r_m, s.z_m);
        s.c_m_s = truth + truths.noise_at(t, s.r_m, s.z_m);
        buf[i] = {s.r_m, s.z_m, s.c_m_s};
      }
      routing::segment_features(buf.data(), static_cast<int>(buf.size()), groups,
                                out.features.data() + (static_cast<size_t>(ti) * G + g) * groups);
    }
    const std::uint64_t stream = splitmix64(si.seed ^ splitmix64(static_cast<std::uint64_t>(t) + 0x51ed));
    for (int c = 0; c < C; ++c) {
      sim::Track tr = tracks[c];
      for (size_t i = 0; i < tr.samples.size(); ++i) tr.samples[i].c_m_s = measured[seg_of_sample[c][i]][pos_in_seg[c][i]].c_m_s;
      const Eigen::VectorXd vals = sim::datum_values(grid, tr, data[c]);
      if (impl_->relin) {
        const Eigen::VectorXd cplus = impl_->mc->posterior_mean_given_data(data[c], vals);
        const auto r = impl_->relin->posterior_total(data[c], cplus);
        out.cost[static_cast<size_t>(ti) * C + c] = r.value;
        out.jacobians += 1;
        out.jacobian_seconds += r.jacobian_s;
        continue;
      }
      const auto r = impl_->mc->posterior_given_data(data[c], vals, sim_.realizations, stream, tl::Field::Tlr);
      out.cost[static_cast<size_t>(ti) * C + c] = r.value;
      out.cost_se[static_cast<size_t>(ti) * C + c] = r.std_error;
      out.pe_runs += r.pe_runs;
    }
    if (progress) progress(ti + 1, count);
  }
  pe_runs = static_cast<double>(out.pe_runs);
  jacobians = static_cast<double>(out.jacobians);
  jacobian_s = out.jacobian_seconds;
  },
  [&](int ti, double* row) {
    const std::size_t o = static_cast<std::size_t>(ti) * C;
    row[0] = out.truth_ids[ti];
    row[1] = out.regime[ti];
    std::copy_n(out.cost.data() + o, C, row + 2);
    std::copy_n(out.cost_se.data() + o, C, row + 2 + C);
    std::copy_n(out.features.data() + static_cast<std::size_t>(ti) * F, F, row + 2 + 2 * C);
  },
  [&](int ti, const double* row) {
    const std::size_t o = static_cast<std::size_t>(ti) * C;
    out.truth_ids[ti] = static_cast<int>(row[0]);
    out.regime[ti] = static_cast<int>(row[1]);
    std::copy_n(row + 2, C, out.cost.data() + o);
    std::copy_n(row + 2 + C, C, out.cost_se.data() + o);
    std::copy_n(row + 2 + 2 * C, F, out.features.data() + static_cast<std::size_t>(ti) * F);
  });
  if (split.active()) {
    out.pe_runs = static_cast<long long>(pe_runs);
    out.jacobians = static_cast<long long>(jacobians);
    out.jacobian_seconds = jacobian_s;
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

RoutingSimulation AdaptiveRoutingProblem::simulate_truths(const std::vector<std::vector<double>>& cands, int groups,
                                                          TruthStream stream, int first, int count) const {
  if (first < 0) throw std::invalid_argument("adaptive_routing: truth index must be >= 0");
  StreamInfo si = stream_info(stream);
  si.first += first;
  return simulate_stream(cands, groups, si, count, {});
}

int AdaptiveRoutingProblem::regime_of(int i, TruthStream stream) const {
  const auto& shifts = impl_->inst.routing ? impl_->inst.routing->regime_shift_m : std::vector<double>{};
  if (shifts.empty()) return -1;
  const StreamInfo si = stream_info(stream);
  const std::uint64_t t = static_cast<std::uint64_t>(si.first + i);
  return static_cast<int>(splitmix64(si.seed * 0x100000001b3ull + t + 0x7e9) % shifts.size());
}

double AdaptiveRoutingProblem::measured_c(const sim::TruthSet& truths, const sim::TruthField& field, int t, double shift,
                                          double r_m, double z_m) const {
  const bool regimes = impl_->inst.routing && !impl_->inst.routing->regime_shift_m.empty();
  const double truth = regimes ? field.mean(r_m, std::max(0.0, z_m - shift)) + field.c1(r_m, z_m) : field.c(r_m, z_m);
  return truth + truths.noise_at(t, r_m, z_m);
}

std::vector<routing::CtdSample> AdaptiveRoutingProblem::measure_path(const std::vector<double>& path, int i,
                                                                     TruthStream stream) const {
  check_candidates({path});
  if (i < 0) throw std::invalid_argument("adaptive_routing: truth index must be >= 0");
  const StreamInfo si = stream_info(stream);
  const sim::TruthSet& truths = impl_->truth_set(si.seed, sim_.seed);
  const int t = si.first + i;
  const sim::TruthField field = truths.truth(t);
  const int regime = regime_of(i, stream);
  const double shift = regime < 0 ? 0.0 : impl_->inst.routing->regime_shift_m[regime] * sim_.regime_scale;
  const sim::Track track = sim::path_track(impl_->inst, path);
  std::vector<routing::CtdSample> out;
  out.reserve(track.samples.size());
  for (const auto& s : track.samples) out.push_back({s.r_m, s.z_m, measured_c(truths, field, t, shift, s.r_m, s.z_m)});
  return out;
}

const RoutingSimulation& AdaptiveRoutingProblem::test_simulation(const routing::Policy& p) {
  const std::string key = nlohmann::json(p.candidates).dump() + "|" + std::to_string(p.groups);
  {
    std::lock_guard<std::mutex> lk(impl_->cache_mu);
    auto it = impl_->test_cache.find(key);
    if (it != impl_->test_cache.end()) return *it->second;
  }
  auto sim = std::make_shared<const RoutingSimulation>(simulate(p.candidates, p.groups, TruthStream::Test, test_truths_));
  std::lock_guard<std::mutex> lk(impl_->cache_mu);
  auto& slot = impl_->test_cache[key];
  if (!slot) slot = sim;
  return *slot;
}

namespace {

PlanningOptions planning_of(const routing::Policy& p) {
  PlanningOptions o;
  const bool replan = p.rule == routing::Rule::Replan;
  if (replan) o.completions = 0;  // certainty equivalence unless meta.planning.completions says otherwise
  const nlohmann::json meta = nlohmann::json::parse(p.meta_json.empty() ? "{}" : p.meta_json, nullptr, false);
  if (meta.is_object() && meta.contains("planning") && meta["planning"].is_object()) {
    const auto& pl = meta["planning"];
    if (pl.contains("realizations") && pl["realizations"].is_number_integer()) o.realizations = pl["realizations"].get<int>();
    if (pl.contains("completions") && pl["completions"].is_number_integer()) o.completions = pl["completions"].get<int>();
    if (pl.contains("prior")) {
      if (pl["prior"] == "mixture") o.mixture = true;
      else if (pl["prior"] != "oa") throw InfeasibleSolution("routing policy: meta.planning.prior must be \"oa\" or \"mixture\"");
    }
  }
  if (o.realizations < 2) throw InfeasibleSolution("routing policy: meta.planning.realizations must be >= 2");
  if (o.completions < (replan ? 0 : 1))
    throw InfeasibleSolution(std::string("routing policy: meta.planning.completions must be >= ") + (replan ? "0" : "1"));
  return o;
}

}  // namespace

std::vector<double> regime_weights(const std::vector<double>& quad, const std::vector<double>& prior) {
  if (quad.empty() || quad.size() != prior.size())
    throw std::invalid_argument("regime_weights: expected one quadratic form per prior weight (at least one)");
  double lmax = -std::numeric_limits<double>::infinity();
  std::vector<double> l(quad.size());
  for (size_t j = 0; j < quad.size(); ++j) {
    if (!(prior[j] > 0) || !std::isfinite(prior[j])) throw std::invalid_argument("regime_weights: prior weights must be > 0");
    l[j] = std::log(prior[j]) - 0.5 * quad[j];
    lmax = std::max(lmax, l[j]);
  }
  if (!std::isfinite(lmax)) throw std::invalid_argument("regime_weights: no finite log-likelihood");
  double sum = 0;
  for (double& v : l) sum += (v = std::exp(v - lmax));
  for (double& v : l) v /= sum;
  return l;
}

std::vector<double> regime_weights(const std::vector<double>& cov, const std::vector<std::vector<double>>& innovations,
                                   const std::vector<double>& prior) {
  const size_t m = innovations.empty() ? 0 : innovations[0].size();
  if (cov.size() != m * m) throw std::invalid_argument("regime_weights: the covariance must be m x m");
  const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> C(
      cov.data(), static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(m));
  const Eigen::MatrixXd Cd = C;
  const Eigen::LDLT<Eigen::MatrixXd> ck(Cd);
  std::vector<double> quad;
  for (const auto& e : innovations) {
    if (e.size() != m) throw std::invalid_argument("regime_weights: every innovation must have m values");
    const Eigen::Map<const Eigen::VectorXd> v(e.data(), static_cast<Eigen::Index>(m));
    quad.push_back(v.dot(ck.solve(Eigen::VectorXd(v))));
  }
  return regime_weights(quad, prior);
}

// Receding-horizon decisions on the OA posterior (problems/routing/README.md, "replan" and
// "rollout"). At a decision node at waypoint k the vehicle knows the samples of segments 1..k:
// d_k with values v_k. The posterior-predictive mean of the averaged future data of candidate c
// at its data nodes is m = c̄_d + Cov(d_c, d_k) Cov(d_k, d_k)⁻¹ (v_k − c̄_dk) (Gaussian OA model,
// Eq. 5.8 at the data nodes); its covariance Σ = Cov(f, f) + diag(Rω/n_f) − Cov(f, d_k)
// Cov(d_k, d_k)⁻¹ Cov(d_k, f).
// - replan (certainty equivalence): the future data read m, so c(+) of the full candidate stays
//   the current posterior mean (exactly where no data node mixes flown and future samples);
//   cost of c = the MC posterior TLr variance given those data; child = argmin over the best
//   candidate through it (re-planning the rest of the path over the tree).
// - rollout: the base continuation through each child (its lowest-index candidate), cost
//   averaged over `completions` draws of the future data from N(m, Σ).
// The realizations of a decision node use one stream for every candidate and every truth (common
// random numbers; equal data give equal decisions); the planning stream depends on `seed`, never
// on the test key.
std::vector<int> AdaptiveRoutingProblem::plan_choices(const routing::Policy& p, const RoutingSimulation& ts) {
  const PlanningOptions po = planning_of(p);
  const bool rollout = p.rule == routing::Rule::Rollout;
  // Future data drawn from the predictive law (rollout; replan with completions > 0), else set
  // to its mean (replan's certainty equivalence).
  const bool sampled = rollout || po.completions > 0;
  const std::string key = nlohmann::json(p.candidates).dump() + "|" + routing::to_string(p.rule) + "|" +
                          std::to_string(po.realizations) + "|" + std::to_string(po.completions) + "|" +
                          to_string(ts.stream.stream) + "|" + std::to_string(ts.stream.seed) + "|" + std::to_string(ts.truths) +
                          (po.mixture ? "|mixture" : "");
  {
    std::lock_guard<std::mutex> lk(impl_->cache_mu);
    auto it = impl_->plan_cache.find(key);
    if (it != impl_->plan_cache.end()) return it->second;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const Instance& I = impl_->inst;
  const oa::OaModel& M = impl_->mc->model();
  const oa::OaGrid& grid = M.grid();
  const int N = I.stages();
  const double dr = I.graph.stage_spacing_m;
  const int C = static_cast<int>(p.candidates.size());
  std::vector<sim::Track> tracks(C);
  std::vector<oa::DataSet> data(C);
  for (int c = 0; c < C; ++c) {
    tracks[c] = sim::path_track(I, p.candidates[c]);
    data[c] = sim::project_track(grid, tracks[c]);
  }
  const sim::TruthSet& truths = impl_->truth_set(ts.stream.seed, sim_.seed);
  const auto& shifts = I.routing ? I.routing->regime_shift_m : std::vector<double>{};
  // prior=mixture: the distinct scaled shifts, each with its prior weight and the regimes it merges.
  struct Regime {
    double shift = 0, prior = 0;
    std::vector<int> members;
  };
  std::vector<Regime> regimes;
  const bool mixture = po.mixture && !shifts.empty();
  if (mixture)
    for (size_t j = 0; j < shifts.size(); ++j) {
      const double s = shifts[j] * sim_.regime_scale;
      auto it = std::find_if(regimes.begin(), regimes.end(), [&](const Regime& g) { return g.shift == s; });
      if (it == regimes.end()) it = regimes.insert(regimes.end(), Regime{s, 0.0, {}});
      it->prior += 1.0 / static_cast<double>(shifts.size());
      it->members.push_back(static_cast<int>(j));
    }
  const int nreg = mixture ? static_cast<int>(regimes.size()) : 1;
  std::vector<double> reg_prior(nreg, 1.0);
  for (int j = 0; j < nreg && mixture; ++j) reg_prior[j] = regimes[j].prior;
  // Mean of regime j minus the OA prior mean, averaged per datum like the data: c̄(r, max(0, z − s_j)) − c̄(r, z), m/s.
  auto regime_offsets = [&](const sim::Track& tr, const oa::DataSet& d, double s) {
    sim::Track o = tr;
    for (auto& smp : o.samples)
      smp.c_m_s = I.svp.mean_m_s.at(smp.r_m, std::max(0.0, smp.z_m - s)) - I.svp.mean_m_s.at(smp.r_m, smp.z_m);
    return sim::datum_values(grid, o, d);
  };
  std::vector<std::vector<Eigen::VectorXd>> cand_offset(nreg);  // [regime][candidate]
  for (int j = 0; j < nreg && mixture; ++j)
    for (int c = 0; c < C; ++c) cand_offset[j].push_back(regime_offsets(tracks[c], data[c], regimes[j].shift));
  const std::uint64_t plan_seed =
      sim_.seeding == Seeding::Legacy ? splitmix64(sim_.seed ^ 0x706c616eull) : stream_seed("plan", sim_.seed);
  long long pe = 0;
  std::vector<int> chosen(ts.truths, 0);
  std::vector<std::vector<double>> last_weights(mixture ? ts.truths : 0);
  // Under MPI each rank plans its share of the test truths (areabench/distribute.hpp); a row is
  // the choice and, with prior=mixture, the regime weights of the last decision.
  const int nshift = static_cast<int>(shifts.size());
  dist::Split split("routing planning truths", ts.truths, 1 + (mixture ? nshift : 0));
  double pe_total = 0;  // this rank's part, summed over the ranks
  split.add_total(&pe_total);
  split.run([&] {
  for (int i = 0; i < ts.truths; ++i) {
    if (!split.mine(i)) continue;
    const int t = ts.stream.first + i;
    const sim::TruthField field = truths.truth(t);
    const double shift = ts.regime[i] >= 0 ? shifts[ts.regime[i]] * sim_.regime_scale : 0.0;
    auto measure = [&](double r, double z) {
      const double truth = shifts.empty() ? field.c(r, z) : field.mean(r, std::max(0.0, z - shift)) + field.c1(r, z);
      return truth + truths.noise_at(t, r, z);
    };
    std::vector<int> set(C);
    for (int c = 0; c < C; ++c) set[c] = c;
    for (int k = 0; k < N && set.size() > 1; ++k) {
      int ni = -1;
      for (size_t j = 0; j < p.nodes.size() && ni < 0; ++j) {
        if (p.nodes[j].stage != k) continue;
        for (const auto& cc : p.nodes[j].child_candidates)
          if (std::find(cc.begin(), cc.end(), set[0]) != cc.end()) ni = static_cast<int>(j);
      }
      if (ni < 0) continue;
      const routing::DecisionNode& nd = p.nodes[ni];
      // The flown prefix: samples of segments 1..k (range < k·Δr), measured on this truth.
      sim::Track pre;
      for (const auto& smp : tracks[set[0]].samples)
        if (segment_of(smp.r_m, dr, N) <= k) {
          pre.samples.push_back(smp);
          pre.samples.back().c_m_s = measure(smp.r_m, smp.z_m);
        }
      const oa::DataSet dk = sim::project_track(grid, pre);
      std::vector<Eigen::VectorXd> w(nreg);  // Cov(d_k, d_k)⁻¹ (v_k − mean of regime j at d_k)
      std::vector<double> quad(nreg, 0.0);
      Eigen::LDLT<Eigen::MatrixXd> ck;
      std::map<int, std::pair<int, double>> at;  // OA node -> (datum index in d_k, flown count)
      Eigen::VectorXd vk;
      if (!dk.empty()) {
        vk = sim::datum_values(grid, pre, dk);
        Eigen::VectorXd innov(vk.size());
        for (size_t a = 0; a < dk.size(); ++a) {
          innov[static_cast<Eigen::Index>(a)] = vk[static_cast<Eigen::Index>(a)] - M.node_mean(dk[a].node);
          at[dk[a].node] = {static_cast<int>(a), dk[a].count};
        }
        ck.compute(M.data_cov(dk));
        if (!mixture) {
          w[0] = ck.solve(innov);
        } else {
          for (int j = 0; j < nreg; ++j) {
            const Eigen::VectorXd e = innov - regime_offsets(pre, dk, regimes[j].shift);
            w[j] = ck.solve(e);
            quad[j] = e.dot(w[j]);
          }
        }
      }
      const std::vector<double> weight = mixture ? regime_weights(quad, reg_prior) : std::vector<double>{1.0};
      if (mixture) {
        auto& lw = last_weights[i];
        lw.assign(nshift, 0.0);
        for (int j = 0; j < nreg; ++j)
          for (int m : regimes[j].members) lw[m] = weight[j] / static_cast<double>(regimes[j].members.size());
      }
      double included = 0;
      for (int j = 0; j < nreg; ++j)
        if (weight[j] >= kMixtureMinWeight) included += weight[j];
      // Keyed by the node, not the truth: equal data give equal decisions (a deterministic planner).
      const std::uint64_t stream = splitmix64(plan_seed ^ splitmix64(static_cast<std::uint64_t>(ni) + 1));
      std::vector<double> score(nd.child_count(), std::numeric_limits<double>::infinity());
      for (int u = 0; u < nd.child_count(); ++u) {
        std::vector<int> through = nd.child_candidates[u];
        if (rollout) through = {*std::min_element(through.begin(), through.end())};
        for (int c : through) {
          const oa::DataSet& dc = data[c];
          const Eigen::Index m = static_cast<Eigen::Index>(dc.size());
          Eigen::VectorXd prior_mean(m), flown(m), vals(m);
          for (Eigen::Index a = 0; a < m; ++a) prior_mean[a] = M.node_mean(dc[a].node);
          Eigen::MatrixXd cross;
          if (!dk.empty()) cross = M.data_cross(dc, dk);
          for (Eigen::Index a = 0; a < m; ++a) {
            auto it = at.find(dc[a].node);
            flown[a] = it == at.end() ? 0.0 : std::min(it->second.second, dc[a].count);
          }
          auto value_with = [&](const Eigen::VectorXd& future) {
            for (Eigen::Index a = 0; a < m; ++a) {
              auto it = at.find(dc[a].node);
              const double seen = it == at.end() ? 0.0 : vk[it->second.first];
              vals[a] = (flown[a] * seen + (dc[a].count - flown[a]) * future[a]) / dc[a].count;
            }
          };
          // Future datums (nodes with unflown samples) and their joint predictive law (rollout;
          // the covariance is the same under every regime).
          std::vector<Eigen::Index> fut;
          Eigen::LLT<Eigen::MatrixXd> L;
          if (sampled) {
            oa::DataSet df;
            for (Eigen::Index a = 0; a < m; ++a)
              if (dc[a].count - flown[a] > 0.5) {
                fut.push_back(a);
                df.push_back({dc[a].node, dc[a].count - flown[a]});
              }
            Eigen::MatrixXd S = M.data_cov(df);
            if (!dk.empty()) {
              const Eigen::MatrixXd x = M.data_cross(dk, df);
              S.noalias() -= x.transpose() * ck.solve(x);
            }
            const Eigen::Index nf = static_cast<Eigen::Index>(fut.size());
            const double jitter = 1e-10 * (nf ? S.trace() / static_cast<double>(nf) : 1.0);
            S.diagonal().array() += jitter;
            L.compute(S);
          }
          double cost = 0;
          for (int j = 0; j < nreg; ++j) {
            if (weight[j] < kMixtureMinWeight) continue;
            Eigen::VectorXd mean = prior_mean;
            if (mixture) mean += cand_offset[j][c];
            if (!dk.empty()) mean.noalias() += cross * w[j];
            double cj = 0;
            if (!sampled) {
              value_with(mean);
              cj = impl_->mc->posterior_given_data(dc, vals, po.realizations, stream, tl::Field::Tlr).value;
              pe += po.realizations;
            } else {
              const Eigen::Index nf = static_cast<Eigen::Index>(fut.size());
              for (int q = 0; q < po.completions; ++q) {
                std::mt19937_64 rng(splitmix64(stream + 0x9e37u * static_cast<std::uint64_t>(q + 1) + static_cast<std::uint64_t>(c)));
                std::normal_distribution<double> nrm;
                Eigen::VectorXd z(nf);
                for (Eigen::Index a = 0; a < nf; ++a) z[a] = nrm(rng);
                const Eigen::VectorXd draw = L.matrixL() * z;
                Eigen::VectorXd future = mean;
                for (Eigen::Index a = 0; a < nf; ++a) future[fut[a]] += draw[a];
                value_with(future);
                cj += impl_->mc->posterior_given_data(dc, vals, po.realizations, splitmix64(stream ^ static_cast<std::uint64_t>(q + 1)),
                                                      tl::Field::Tlr)
                          .value /
                      po.completions;
                pe += po.realizations;
              }
            }
            cost += mixture ? weight[j] / included * cj : cj;
          }
          score[u] = std::min(score[u], cost);
        }
      }
      int best = nd.reference;
      for (int u = 0; u < nd.child_count(); ++u)
        if (score[u] < score[best]) best = u;
      set = nd.child_candidates[best];
    }
    chosen[i] = *std::min_element(set.begin(), set.end());
  }
  pe_total = static_cast<double>(pe);
  },
  [&](int i, double* row) {
    row[0] = chosen[i];
    for (int m = 0; m < nshift && mixture; ++m) row[1 + m] = last_weights[i].empty() ? -1.0 : last_weights[i][m];
  },
  [&](int i, const double* row) {
    chosen[i] = static_cast<int>(row[0]);
    if (mixture && row[1] >= 0) last_weights[i].assign(row + 1, row + 1 + nshift);
  });
  if (split.active()) pe = static_cast<long long>(pe_total);
  std::lock_guard<std::mutex> lk(impl_->cache_mu);
  impl_->plan_pe_runs += pe;
  impl_->plan_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  impl_->plan_cache[key] = chosen;
  impl_->plan_weights[key] = last_weights;
  return chosen;
}

std::vector<std::vector<double>> AdaptiveRoutingProblem::plan_regime_weights(const routing::Policy& p) {
  if (p.rule != routing::Rule::Replan && p.rule != routing::Rule::Rollout) return {};
  const RoutingSimulation& ts = test_simulation(p);
  plan_choices(p, ts);
  const PlanningOptions po = planning_of(p);
  const std::string key = nlohmann::json(p.candidates).dump() + "|" + routing::to_string(p.rule) + "|" +
                          std::to_string(po.realizations) + "|" + std::to_string(po.completions) + "|" +
                          to_string(ts.stream.stream) + "|" + std::to_string(ts.stream.seed) + "|" + std::to_string(ts.truths) +
                          (po.mixture ? "|mixture" : "");
  std::lock_guard<std::mutex> lk(impl_->cache_mu);
  auto it = impl_->plan_weights.find(key);
  return it == impl_->plan_weights.end() ? std::vector<std::vector<double>>{} : it->second;
}

RoutingEvaluation AdaptiveRoutingProblem::evaluate_policy(const routing::Policy& p) { return evaluate_on(p, test_simulation(p)); }

double min_detectable_effect(double sd, int n) { return n > 0 ? (kPowerZ + kPowerZQuantile) * sd / std::sqrt(static_cast<double>(n)) : HUGE_VAL; }

long long test_truths_needed(double sd, double delta) {
  if (delta == 0) return -1;
  const double n = std::ceil(std::pow((kPowerZ + kPowerZQuantile) * sd / std::abs(delta), 2));
  return n < 9e18 ? static_cast<long long>(n) : -1;
}

RoutingPower AdaptiveRoutingProblem::validation_power(const routing::Policy& p) { return validation_power(p, sim_.power_truths); }

RoutingPower AdaptiveRoutingProblem::validation_power(const routing::Policy& p, int truths) {
  if (truths < 2)
    throw std::invalid_argument("adaptive_routing: the power calculation needs power_truths >= 2 (got " + std::to_string(truths) +
                                ")");
  const auto vs = simulate_cached(p.candidates, p.groups, TruthStream::Validation, truths);
  const RoutingEvaluation e = evaluate_on(p, *vs);
  RoutingPower w;
  w.stream = vs->stream;
  w.truths = vs->truths;
  w.best_static = e.best_static;
  w.policy_mean = e.policy_mean;
  auto mean_sd = [](const std::vector<double>& a, const std::vector<double>& b, double& m, double& sd) {
    const size_t n = a.size();
    m = 0;
    for (size_t i = 0; i < n; ++i) m += (a[i] - b[i]) / static_cast<double>(n);
    double ss = 0;
    for (size_t i = 0; i < n; ++i) ss += (a[i] - b[i] - m) * (a[i] - b[i] - m);
    sd = n >= 2 ? std::sqrt(ss / static_cast<double>(n - 1)) : 0.0;
  };
  std::vector<double> bs(vs->truths);
  for (int t = 0; t < vs->truths; ++t) bs[t] = vs->c(t, e.best_static);
  mean_sd(e.policy_cost, e.base_cost, w.minus_base_mean, w.minus_base_sd);
  mean_sd(e.policy_cost, bs, w.minus_best_static_mean, w.minus_best_static_sd);
  return w;
}

RoutingEvaluation AdaptiveRoutingProblem::evaluate_on(const routing::Policy& p, const RoutingSimulation& s) {
  RoutingEvaluation e;
  const int T = s.truths;
  int left = 0;
  std::vector<double> diff(T);
  const bool planned = p.rule == routing::Rule::Replan || p.rule == routing::Rule::Rollout;
  const std::vector<int> plan = planned ? plan_choices(p, s) : std::vector<int>{};
  for (int t = 0; t < T; ++t) {
    int chosen = 0;
    if (planned) {
      chosen = plan[t];
    } else if (p.rule == routing::Rule::Oracle) {
      for (int c = 1; c < s.candidates; ++c)
        if (s.c(t, c) < s.c(t, chosen)) chosen = c;
    } else {
      SimSource src(s, t);
      routing::walk(p, src, p.stages(), &chosen);
      if (chosen < 0) throw std::logic_error("routing evaluation: the policy's walk did not end on a candidate");
    }
    int oc = 0;
    for (int c = 1; c < s.candidates; ++c)
      if (s.c(t, c) < s.c(t, oc)) oc = c;
    const double best = s.c(t, oc);
    e.chosen.push_back(chosen);
    e.oracle_chosen.push_back(oc);
    e.policy_cost.push_back(s.c(t, chosen));
    e.base_cost.push_back(s.c(t, 0));
    e.oracle_cost.push_back(best);
    diff[t] = s.c(t, chosen) - s.c(t, 0);
    if (chosen != 0) ++left;
  }
  mean_se(e.policy_cost, e.policy_mean, e.policy_se);
  mean_se(e.base_cost, e.base_mean, e.base_se);
  mean_se(e.oracle_cost, e.oracle_mean, e.oracle_se);
  mean_se(diff, e.diff_mean, e.diff_se);
  e.left_base_fraction = T ? static_cast<double>(left) / T : 0.0;
  e.candidate_mean.assign(s.candidates, 0.0);
  for (int c = 0; c < s.candidates; ++c) {
    for (int t = 0; t < T; ++t) e.candidate_mean[c] += s.c(t, c) / T;
    if (e.candidate_mean[c] < e.candidate_mean[e.best_static]) e.best_static = c;
  }
  {
    std::vector<double> bs(T), d(T);
    for (int t = 0; t < T; ++t) {
      bs[t] = s.c(t, e.best_static);
      d[t] = e.policy_cost[t] - bs[t];
    }
    mean_se(bs, e.best_static_mean, e.best_static_se);
    mean_se(d, e.diff_vs_best_static, e.diff_vs_best_static_se);
  }
  const double gap = e.base_mean - e.oracle_mean;
  e.oracle_gap_closed = gap > 0 ? (e.base_mean - e.policy_mean) / gap : 0.0;
  return e;
}

std::vector<ObjectiveValue> RoutingObjective::details(const Solution& s) const {
  const routing::Policy pol = routing::parse_policy(s.policy_json, "(policy)");
  const RoutingEvaluation e = p_.evaluate_policy(pol);
  const RoutingSimulation& sim = p_.test_simulation(pol);
  const std::string u = p_.unit();
  std::vector<ObjectiveValue> reduction;
  if (p_.sim_options().terminal_cost == TerminalCost::McTl) {
    // The thesis's quantity (Fig. 9-15 / 9-17): the reduction prior - posterior, and the relative
    // gain of the policy over the base path in it.
    const double prior = p_.prior_variance();
    reduction = {{"routing_mc_tl.prior", prior, u},
                 {"routing_mc_tl.policy_reduction", prior - e.policy_mean, u},
                 {"routing_mc_tl.base_reduction", prior - e.base_mean, u},
                 {"routing_mc_tl.reduction_gain_vs_base", prior > e.base_mean ? (e.base_mean - e.policy_mean) / (prior - e.base_mean) : 0.0, ""}};
  }
  std::vector<ObjectiveValue> out = {{"routing_mc_tl.policy", e.policy_mean, u},
          {"routing_mc_tl.policy_se", e.policy_se, u},
          {"routing_mc_tl.base", e.base_mean, u},
          {"routing_mc_tl.base_se", e.base_se, u},
          {"routing_mc_tl.oracle", e.oracle_mean, u},
          {"routing_mc_tl.oracle_se", e.oracle_se, u},
          {"routing_mc_tl.diff_vs_base", e.diff_mean, u},
          {"routing_mc_tl.diff_vs_base_se", e.diff_se, u},
          {"routing_mc_tl.best_static", e.best_static_mean, u},
          {"routing_mc_tl.best_static_se", e.best_static_se, u},
          {"routing_mc_tl.diff_vs_best_static", e.diff_vs_best_static, u},
          {"routing_mc_tl.diff_vs_best_static_se", e.diff_vs_best_static_se, u},
          {"routing_mc_tl.best_static_candidate", static_cast<double>(e.best_static), ""},
          {"routing_mc_tl.left_base_fraction", e.left_base_fraction, ""},
          {"routing_mc_tl.oracle_gap_closed", e.oracle_gap_closed, ""},
          {"routing_mc_tl.test_truths", static_cast<double>(sim.truths), ""},
          {"routing_mc_tl.realizations", static_cast<double>(p_.sim_options().realizations), ""},
          {"routing_mc_tl.candidates", static_cast<double>(sim.candidates), ""}};
  out.insert(out.end(), reduction.begin(), reduction.end());
  // The validation score (power_truths validation truths, never the test stream): what a choice
  // among rules may read, e.g. the report's best adaptive rule.
  // On min(power_truths, test_truths) truths: never more work than the test evaluation; the same
  // truths (and cached simulation) as routing.power when test_truths >= power_truths.
  const int score_truths = std::min(p_.sim_options().power_truths, p_.test_truths());
  if (score_truths >= 2) {
    const RoutingPower w = p_.validation_power(pol, score_truths);
    out.push_back({"routing_mc_tl.validation_policy", w.policy_mean, u});
    out.push_back({"routing_mc_tl.validation_minus_best_static", w.minus_best_static_mean, u});
    out.push_back({"routing_mc_tl.validation_truths", static_cast<double>(w.truths), ""});
  }
  return out;
}

std::vector<ObjectiveValue> AdaptiveRoutingProblem::report(const Solution& s) {
  check(s);
  return impl_->objective->details(s);
}

namespace {

struct ProblemConfig : RoutingSimOptions {
  int test_truths = 40;
};

const ParamSet<ProblemConfig>& problem_params() {
  static const ParamSet<ProblemConfig> ps = [] {
    ParamSet<ProblemConfig> s("adaptive_routing");
    s.add("test_truths", &ProblemConfig::test_truths,
          "held-out test truths T_test (truths 0..T_test-1 of the test stream)")
        .range(1, kTrainTruthBase - 1);
    s.add("realizations", &ProblemConfig::realizations, "MC posterior realizations R per (truth, candidate) (terminal_cost=mc_tl)").range(2, 1000000);
    s.add("seed", &ProblemConfig::seed,
          "key of the training and validation streams (seeding=streams; legacy: of every stream); common random numbers "
          "across candidates");
    s.add_enum("seeding", &ProblemConfig::seeding, {{"streams", Seeding::Streams}, {"legacy", Seeding::Legacy}},
               "streams: disjoint train / validation / test streams, seeds = hash(stream name, key); legacy: one stream "
               "(test t = 0.., training 1000000.., validation 2000000..), the results before issue 26");
    s.add("test_key", &ProblemConfig::test_key,
          "seeding=streams: key of the test stream (read by the evaluation only: no training or choice sees it)");
    s.add("regime_scale", &ProblemConfig::regime_scale,
          "multiplies the instance's routing.truth_regimes shifts (the regime-shift strength; 0: one regime, the "
          "forecast's thermocline; 1: the instance's)")
        .range(0, 100);
    s.add("power_truths", &ProblemConfig::power_truths,
          "validation truths of the power calculation of solve --json (routing.power; 0: none): the policy's paired "
          "differences there give the test truths needed at 3 SE")
        .range(0, kTrainTruthBase - 1);
    s.add("threads", &ProblemConfig::threads, "MC / tangent-PE threads (0: hardware concurrency)").range(0, 1024).limit_env("AREABENCH_MAX_THREADS");
    s.add_enum("terminal_cost", &ProblemConfig::terminal_cost, {{"mc_tl", TerminalCost::McTl}, {"relin_tl", TerminalCost::RelinTl}},
               "g_N per (truth, candidate): mc_tl (MC posterior TLr variance) or relin_tl (TLr re-linearised at the truth's "
               "posterior mean; one tangent Jacobian each)");
    return s;
  }();
  return ps;
}

}  // namespace

ProblemInfo adaptive_routing_info() {
  return {"adaptive_routing",
          "adaptive on-board routing (Ch. 6.1, 7.4): a policy over a candidate tree, scored by the mean terminal cost "
          "over held-out test truths (Eq. 6.6): the MC posterior TLr variance, or TLr re-linearised at each truth's "
          "posterior mean (terminal_cost)",
          problem_params().specs(),
          [](const Instance& inst) { return tl::has_acoustics(inst); },
          [](const Instance& inst, const Params& p) -> std::unique_ptr<Problem> {
            const ProblemConfig c = problem_params().read(p);
            // The test evaluation flies every test truth on every candidate (at least the base
            // path and one branch); mc_tl runs R PE realizations for each, holding R x TL points.
            if (c.terminal_cost == TerminalCost::McTl)
              check_mc_options("adaptive_routing: test_truths=" + std::to_string(c.test_truths) +
                                   ", realizations=" + std::to_string(c.realizations),
                               2.0 * c.test_truths * c.realizations, pe_march_ops(inst),
                               static_cast<double>(c.realizations) * tl_point_bound(inst) + 2.0 * c.test_truths * 4);
            return std::make_unique<AdaptiveRoutingProblem>(inst, c, c.test_truths);
          },
          "an acoustic set-up (the instance's \"acoustics\" object: source, frequency, TL grid; instances/README.md)",
          {DecisionSpace::Policy}};
}

}  // namespace areabench
