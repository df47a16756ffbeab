// Branch and bound (solvers/bnb) on the SVP-variance path problem. Wall time (UseRealTime: the
// tables and the leaf evaluations use every core) and process CPU seconds (`cpu_s`), each beside a
// baseline run in the same process:
//   BM_BnbMb06: the issue-13 target, proven optimum of mb06-b5 within 600 s (`target_s`); counters
//     proven (1 = status optimal), gap_rel, bound, leaves, tables_s, and the 3-step look-back's wall
//     time and value from the same run (`lookback3_s`, `optimum_over_lookback3`).
//   BM_BnbMb06Monotone: the previous bound (bound=monotone) with a 60-s budget: its proven gap.
//   BM_WindowBoundTables/before/after: the tables alone on mb06-b5; root_bound and its size.
//   BM_BnbSmallVsExhaustive: bnb and exhaustive search on small.json (4183 paths), same optimum.
//   BM_ParallelJobsCall/threads: the cost of one parallel_jobs call (threads started and joined per
//     call, core/include/areabench/parallel.hpp) with 8 empty jobs (bnb hands out its leaves in
//     batches of 4·threads); the wall time per call times leaves / 8 is a run's thread start-up cost.
//   build/bench/bnb/bench_bnb --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <time.h>

#include <chrono>
#include <string>
#include <vector>

#include "areabench/graph.hpp"
#include "areabench/instance.hpp"
#include "areabench/oa/svp_variance.hpp"
#include "areabench/parallel.hpp"
#include "areabench/registry.hpp"
#include "areabench/solvers/bnb_bound.hpp"

namespace areabench {
namespace {

Instance load(const std::string& name) { return load_instance(std::string(AREABENCH_INSTANCES) + "/" + name + ".json"); }

double process_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}
double wall_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

struct Run {
  SolveSummary s;
  double value = 0, wall = 0, cpu = 0;
};
Run solve(const Instance& inst, const std::string& spec, double time_limit_s) {
  auto p = make_problem("svp_path", inst);
  SolveOptions o;
  o.budget.time_limit_s = time_limit_s;
  Run r;
  const double w0 = wall_s(), c0 = process_cpu_s();
  r.s = make_solver(spec)->solve(*p, o);
  r.wall = wall_s() - w0;
  r.cpu = process_cpu_s() - c0;
  r.value = p->report(r.s.solution).front().value;
  return r;
}

void BM_BnbMb06(benchmark::State& state) {
  const Instance inst = load("mb06-b5");
  Run b;
  for (auto _ : state) b = solve(inst, "bnb", 600);
  const Run l = solve(inst, "lookback:n=3", 600);
  state.counters["proven"] = b.s.status == SolveStatus::Optimal ? 1 : 0;
  state.counters["gap_rel"] = b.s.stats.at("gap_rel");
  state.counters["bound"] = b.s.stats.at("bound");
  state.counters["value"] = b.value;
  state.counters["leaves"] = b.s.stats.at("leaves_evaluated");
  state.counters["tables_s"] = b.s.stats.at("window_tables_s");
  state.counters["wall_s"] = b.wall;
  state.counters["cpu_s"] = b.cpu;
  state.counters["target_s"] = 600;
  state.counters["lookback3_s"] = l.wall;
  state.counters["optimum_over_lookback3"] = b.value / l.value;
}
BENCHMARK(BM_BnbMb06)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

void BM_BnbMb06Monotone(benchmark::State& state) {
  const Instance inst = load("mb06-b5");
  Run b;
  for (auto _ : state) b = solve(inst, "bnb:bound=monotone", 60);
  state.counters["gap_rel"] = b.s.stats.at("gap_rel");
  state.counters["bound"] = b.s.stats.at("bound");
  state.counters["value"] = b.value;
  state.counters["cpu_s"] = b.cpu;
}
BENCHMARK(BM_BnbMb06Monotone)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

void BM_WindowBoundTables(benchmark::State& state) {
  const Instance inst = load("mb06-b5");
  const PathGraph g(inst);
  const oa::SvpVarianceObjective obj(inst);
  const solvers::WindowBoundOptions o{static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), 2};
  double root = 0, tuples = 0, cpu = 0;
  for (auto _ : state) {
    const double c0 = process_cpu_s();
    const solvers::WindowBound wb(g, obj.model(), o);
    cpu = process_cpu_s() - c0;
    root = wb.root();
    tuples = static_cast<double>(wb.windows());
  }
  state.counters["root_bound"] = root;
  state.counters["tuples"] = tuples;
  state.counters["cpu_s"] = cpu;
  state.counters["us_per_tuple"] = 1e6 * cpu / tuples;
}
BENCHMARK(BM_WindowBoundTables)
    ->Args({1, 1})
    ->Args({1, 2})
    ->Args({2, 2})
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);

void BM_BnbSmallVsExhaustive(benchmark::State& state) {
  const Instance inst = load("small");
  Run b;
  for (auto _ : state) b = solve(inst, "bnb", 600);
  const Run e = solve(inst, "exhaustive", 600);
  state.counters["cpu_s"] = b.cpu;
  state.counters["exhaustive_cpu_s"] = e.cpu;
  state.counters["speedup_vs_exhaustive"] = e.cpu / b.cpu;
  state.counters["rel_diff_vs_exhaustive"] = (b.value - e.value) / e.value;
  state.counters["proven"] = b.s.status == SolveStatus::Optimal ? 1 : 0;
}
BENCHMARK(BM_BnbSmallVsExhaustive)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

void BM_ParallelJobsCall(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  std::vector<double> out(8);
  for (auto _ : state) {
    parallel_jobs(8, threads, [] { return 0; }, [&](int&, int j) { out[j] = j; });
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_ParallelJobsCall)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace areabench

BENCHMARK_MAIN();
