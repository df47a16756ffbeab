// bench_sim: speed of the simulation layer on the MB06-like instance (instances/mb06-b5.json).
//   BM_Fly/<p>/<gamma*10>  the vehicle simulator with the yoyo controller (samples/s; target 1e6)
//   BM_FlyInfinite         γ = ∞ (the UB-LB yoyo)
//   BM_TruthDraw           one truth (Kronecker low-rank factors) on the truth grid, no cache
//   BM_TrackData           project_track + datum_values of a flown track
//   BM_LinearTlPerTruth/0  linear_tl reduction of a track's DataSet, every truth a new DataSet
//                          (adaptive tracks: nothing shared)
//   BM_LinearTlPerTruth/1  the same DataSet in every truth (non-adaptive track): cache hits
//   BM_McGainPerTruth/0,1  MonteCarloTl::posterior_given_data with 2 realizations, new DataSet per
//                          truth vs the same DataSet (the Cholesky of Cov(d',d') and the gain reused)
#include <benchmark/benchmark.h>

#include <cmath>
#include <limits>
#include <string>

#include "areabench/sim/track.hpp"
#include "areabench/sim/truth.hpp"
#include "areabench/sim/vehicle.hpp"
#include "areabench/tl/linear_tl.hpp"
#include "areabench/tl/mc_tl.hpp"

namespace sim = areabench::sim;
namespace oa = areabench::oa;
namespace tl = areabench::tl;
using areabench::Instance;

namespace {

const Instance& mb06() {
  static const Instance inst = areabench::load_instance(std::string(AREABENCH_INSTANCES) + "/mb06-b5.json");
  return inst;
}
const oa::OaModel& model() {
  static const oa::OaModel M(mb06());
  return M;
}
const sim::TruthSet& truths() {
  static const sim::TruthSet T(model());
  return T;
}

void fly_bench(benchmark::State& st, int p, double gamma) {
  const sim::TruthField f = truths().truth(0);
  sim::YoyoController ctl(p, gamma);
  long long n = 0;
  int turns = 0;
  for (auto _ : st) {
    const sim::Track tr = sim::fly(mb06(), ctl, f, truths(), 0);
    n += static_cast<long long>(tr.samples.size());
    turns = tr.turns();
    benchmark::DoNotOptimize(tr.samples.data());
  }
  st.SetItemsProcessed(n);
  st.counters["samples/s"] = benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsRate);
  st.counters["turns"] = turns;
}

void BM_Fly(benchmark::State& st) { fly_bench(st, static_cast<int>(st.range(0)), st.range(1) / 10.0); }
BENCHMARK(BM_Fly)->Args({20, 5})->Args({40, 5})->Args({10, 9})->Unit(benchmark::kMillisecond);

void BM_FlyInfinite(benchmark::State& st) { fly_bench(st, 20, std::numeric_limits<double>::infinity()); }
BENCHMARK(BM_FlyInfinite)->Unit(benchmark::kMillisecond);

void BM_TruthDraw(benchmark::State& st) {
  static const sim::TruthSet uncached(model(), sim::TruthOptions{1, 0, 0, 0});
  int t = 0;
  for (auto _ : st) {
    const auto f = uncached.shared_truth(t++);
    benchmark::DoNotOptimize(f->c_nodes().data());
  }
  st.counters["nodes"] = static_cast<double>(truths().grid()->r.size() * truths().grid()->z.size());
}
BENCHMARK(BM_TruthDraw)->Unit(benchmark::kMillisecond);

// Tracks of truths 0..7 flown with (20, 0.5): adaptive, so a different DataSet per truth.
const std::vector<sim::Track>& adaptive_tracks() {
  static const std::vector<sim::Track> v = [] {
    std::vector<sim::Track> out;
    for (int t = 0; t < 8; ++t) {
      sim::YoyoController ctl(20, 0.5);
      out.push_back(sim::fly(mb06(), ctl, truths(), t));
    }
    return out;
  }();
  return v;
}

void BM_TrackData(benchmark::State& st) {
  const sim::Track& tr = adaptive_tracks()[0];
  for (auto _ : st) {
    const oa::DataSet d = sim::project_track(model().grid(), tr);
    const Eigen::VectorXd v = sim::datum_values(model().grid(), tr, d);
    benchmark::DoNotOptimize(v.data());
  }
  st.counters["samples"] = static_cast<double>(tr.samples.size());
}
BENCHMARK(BM_TrackData)->Unit(benchmark::kMillisecond);

void BM_LinearTlPerTruth(benchmark::State& st) {
  const bool same = st.range(0) != 0;
  static const tl::LinearTlObjective lin(mb06(), tl::JacobianOptions{});
  std::vector<oa::DataSet> ds;
  for (const auto& tr : adaptive_tracks()) ds.push_back(sim::project_track(model().grid(), tr));
  // Without reuse, every DataSet must be new: perturb the counts so the cache never hits.
  long long k = 0;
  for (auto _ : st) {
    oa::DataSet d = ds[same ? 0 : k % ds.size()];
    if (!same) d[0].count += 1e-6 * static_cast<double>(k + 1);
    benchmark::DoNotOptimize(lin.reduction(d));
    ++k;
  }
  st.counters["data"] = static_cast<double>(ds[0].size());
}
BENCHMARK(BM_LinearTlPerTruth)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_McGainPerTruth(benchmark::State& st) {
  const bool same = st.range(0) != 0;
  tl::McOptions o;
  o.threads = 2;
  static const tl::MonteCarloTl mc(mb06(), o);
  std::vector<oa::DataSet> ds;
  std::vector<Eigen::VectorXd> vs;
  for (const auto& tr : adaptive_tracks()) {
    ds.push_back(sim::project_track(model().grid(), tr));
    vs.push_back(sim::datum_values(model().grid(), tr, ds.back()));
  }
  long long k = 0;
  for (auto _ : st) {
    const std::size_t i = same ? 0 : k % ds.size();
    oa::DataSet d = ds[i];
    if (!same) d[0].count += 1e-6 * static_cast<double>(k + 1);
    benchmark::DoNotOptimize(mc.posterior_given_data(d, vs[i], 2, static_cast<std::uint64_t>(k)).value);
    ++k;
  }
  st.counters["data"] = static_cast<double>(ds[0].size());
}
BENCHMARK(BM_McGainPerTruth)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
