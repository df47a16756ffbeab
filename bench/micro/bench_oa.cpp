// One OA objective evaluation on the MB06-like instance, one incremental segment push, and
// exhaustive-search throughput (paths per second) on small.json.
// Run: build/bench/micro/bench_oa [--benchmark_format=json]
#include <benchmark/benchmark.h>

#include "areabench/graph.hpp"
#include "areabench/oa/svp_variance.hpp"
#include "areabench/registry.hpp"
#include "baselines/baselines.hpp"

namespace {

using namespace areabench;

const Instance& mb06() {
  static const Instance i = load_instance(std::string(AREABENCH_INSTANCES) + "/mb06-b5.json");
  return i;
}

// Full evaluation: projection, Cov(d',d') assembly, Cholesky, Σ w UR_ii (Eq. 5.19).
void BM_OaEvaluateYoyo(benchmark::State& st) {
  oa::SvpVarianceObjective obj(mb06());
  const auto z = solvers::yoyo_path(PathGraph(mb06()));
  double v = 0;
  for (auto _ : st) benchmark::DoNotOptimize(v = obj.reduction(z));
  st.counters["data_nodes"] = static_cast<double>(oa::project_path(mb06(), obj.model().grid(), z).size());
  st.counters["evals_per_s"] = benchmark::Counter(static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_OaEvaluateYoyo)->Unit(benchmark::kMillisecond);

void BM_OaEvaluateFlat(benchmark::State& st) {
  oa::SvpVarianceObjective obj(mb06());
  const std::vector<double> z(11, 5.0);
  for (auto _ : st) benchmark::DoNotOptimize(obj.reduction(z));
  st.counters["evals_per_s"] = benchmark::Counter(static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_OaEvaluateFlat)->Unit(benchmark::kMillisecond);

// One segment pushed onto `prefix` segments already factored, then popped.
void BM_IncrementalPush(benchmark::State& st) {
  oa::SvpVarianceObjective obj(mb06());
  auto ev = obj.incremental();
  const auto z = solvers::yoyo_path(PathGraph(mb06()));
  const int prefix = static_cast<int>(st.range(0));
  for (int k = 0; k < prefix; ++k) ev->push(k * 1000.0, z[k], (k + 1) * 1000.0, z[k + 1]);
  for (auto _ : st) {
    benchmark::DoNotOptimize(ev->push(prefix * 1000.0, z[prefix], (prefix + 1) * 1000.0, z[prefix + 1]));
    ev->pop();
  }
  st.counters["pushes_per_s"] = benchmark::Counter(static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_IncrementalPush)->Arg(0)->Arg(2)->Arg(5)->Arg(9)->Unit(benchmark::kMicrosecond);

void BM_ExhaustiveSmall(benchmark::State& st) {
  const Instance inst = load_instance(std::string(AREABENCH_INSTANCES) + "/small.json");
  auto p = make_problem("svp_path", inst);
  auto s = make_solver("exhaustive");
  double paths = 0;
  for (auto _ : st) {
    const SolveSummary r = s->solve(*p, SolveOptions{});
    paths += r.stats.at("paths_evaluated");
  }
  st.counters["paths_per_s"] = benchmark::Counter(paths, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ExhaustiveSmall)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
