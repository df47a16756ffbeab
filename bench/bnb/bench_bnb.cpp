// Branch and bound (solvers/bnb) on the SVP-variance path problem. Wall time (UseRealTime: the
// tables and the leaf evaluations use every core) and process CPU seconds (`cpu_s`), each beside a
// baseline run in the same process:
//   BM_BnbMb06: the issue-13 target, proven optimum of mb06-b5 within 600 s (`target_s`); counters
//     proven (1 = status optimal), gap_rel, bound, leaves, tables_s, and the 3-step look-back's wall
//     time and value from the same run (`lookback3_s`, `optimum_over_lookback3`).
//   BM_BnbMb06Monotone: the previous bound (bound=monotone) with a 60-s budget: its proven gap.
//   BM_WindowBoundTables/before/after: the tables alone on mb06-b5; root_bound and its size.
//   BM_BnbSmallVsExhaustive: bnb and exhaustive search on small.json (4183 paths), same optimum.
//   BM_BnbSetupLength: the set-up (look-back incumbent, window tables) against the section length,
//     10-100 stages, with fitted exponents, and a 100-stage bnb run's proven gap (issue 25).
//   BM_ParallelJobsCall/threads: the cost of one parallel_jobs call (threads started and joined per
//     call, core/include/areabench/parallel.hpp) with 8 empty jobs (bnb hands out its leaves in
//     batches of 4·threads); the wall time per call times leaves / 8 is a run's thread start-up cost.
//   build/bench/bnb/bench_bnb --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <time.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "areabench/bench/long_section.hpp"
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
  solvers::WindowBoundOptions o;
  o.before = static_cast<int>(state.range(0));
  o.after = static_cast<int>(state.range(1));
  o.threads = 2;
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

// Peak resident memory of the process since the last reset (Linux: VmHWM, reset by writing 5 to
// /proc/self/clear_refs), MB; 0 where that is not available.
void reset_peak_rss() {
  if (FILE* f = std::fopen("/proc/self/clear_refs", "w")) std::fputs("5", f), std::fclose(f);
}
double rss_mb(const char* key) {
  double kb = 0;
  if (FILE* f = std::fopen("/proc/self/status", "r")) {
    char line[256];
    const size_t n = std::strlen(key);
    while (std::fgets(line, sizeof line, f))
      if (std::strncmp(line, key, n) == 0) kb = std::atof(line + n + 1);
    std::fclose(f);
  }
  return kb / 1024;
}
double slope(const std::vector<double>& x, const std::vector<double>& y) {
  double mx = 0, my = 0, sxx = 0, sxy = 0;
  for (size_t i = 0; i < x.size(); ++i) mx += std::log(x[i]) / x.size(), my += std::log(std::max(y[i], 1e-12)) / x.size();
  for (size_t i = 0; i < x.size(); ++i) {
    const double dx = std::log(x[i]) - mx;
    sxx += dx * dx, sxy += dx * (std::log(std::max(y[i], 1e-12)) - my);
  }
  return sxy / sxx;
}

// bnb's set-up against the section length (issue 25 item 3), long_section(N) (mb06-b5 mirrored,
// 1-km stages), N = 10, 25, 50, 100 in one run, one thread:
//   lb_*: the look-back n=1 run bnb starts with (its incumbent), CPU s and peak RSS growth (MB);
//   wb_*: the window bound's set-up when no column's conditioning fits (seconds_left = 1e-6, as on
//     a long section under any budget): every column on R_c(U) from the banded OA; CPU s, peak RSS
//     growth, the columns so bounded, the root bound over the look-back value (a proven gap), and
//     prior_gap_N, the gap when every column takes its prior variance instead (what the set-up
//     returned before when no conditioning fitted);
//   fitted exponents (log-log slope over N) of both times and memories;
//   old_*: the same tables without a time limit (every column tabled, the set-up before this change
//     when the budget allowed it) at N = 10 and 20 only, with its exponent: each conditioning is a
//     Cholesky of all the dominating data (cubic in N), so the set-up is quartic in N;
//   bnb100_*: a whole bnb run on N = 100 with a 30-s budget: status (1 timeout, 0 optimal), gap,
//     set-up (tables) s, wall s.
void BM_BnbSetupLength(benchmark::State& state) {
  const std::vector<int> Ns{10, 25, 50, 100};
  std::vector<double> x, lb_t, lb_m, wb_t, wb_m;
  for (auto _ : state) {
    for (int N : Ns) {
      const Instance inst = bench::long_section(N, AREABENCH_INSTANCES);
      const std::string k = std::to_string(N);
      auto p = make_problem("svp_path", inst);
      reset_peak_rss();
      double m0 = rss_mb("VmRSS:"), c0 = process_cpu_s();
      const SolveSummary lr = make_solver("lookback:n=1,threads=1")->solve(*p, SolveOptions{});
      lb_t.push_back(process_cpu_s() - c0), lb_m.push_back(rss_mb("VmHWM:") - m0);
      const PathGraph g(inst);
      const oa::SvpVarianceObjective obj(inst);
      solvers::WindowBoundOptions o;
      o.threads = 1;
      o.seconds_left = [] { return 1e-6; };  // no time for a table: every column on R_c(U)
      reset_peak_rss();
      m0 = rss_mb("VmRSS:"), c0 = process_cpu_s();
      double root = 0;
      {
        const solvers::WindowBound wb(g, obj.model(), o);
        wb_t.push_back(process_cpu_s() - c0), wb_m.push_back(rss_mb("VmHWM:") - m0);
        root = wb.root();
        state.counters["wb_monotone_" + k] = wb.monotone_columns();
      }
      x.push_back(N);
      const double lv = p->report(lr.solution).front().value;
      state.counters["lb_s_" + k] = lb_t.back(), state.counters["lb_MB_" + k] = lb_m.back();
      state.counters["wb_s_" + k] = wb_t.back(), state.counters["wb_MB_" + k] = wb_m.back();
      state.counters["wb_gap_" + k] = root / lv - 1;
      state.counters["prior_gap_" + k] = obj.model().prior_total() / lv - 1;
    }
  }
  state.counters["lb_exp_time"] = slope(x, lb_t), state.counters["lb_exp_mem"] = slope(x, lb_m);
  state.counters["wb_exp_time"] = slope(x, wb_t), state.counters["wb_exp_mem"] = slope(x, wb_m);
  std::vector<double> ox, ot;
  for (int N : {10, 20}) {
    const Instance inst = bench::long_section(N, AREABENCH_INSTANCES);
    const PathGraph g(inst);
    const oa::SvpVarianceObjective obj(inst);
    solvers::WindowBoundOptions o;
    o.threads = 1;
    reset_peak_rss();
    const double m0 = rss_mb("VmRSS:"), c0 = process_cpu_s();
    const solvers::WindowBound wb(g, obj.model(), o);
    ox.push_back(N), ot.push_back(process_cpu_s() - c0);
    state.counters["old_s_" + std::to_string(N)] = ot.back();
    state.counters["old_MB_" + std::to_string(N)] = rss_mb("VmHWM:") - m0;
  }
  state.counters["old_exp_time"] = slope(ox, ot);
  const Run b = solve(bench::long_section(100, AREABENCH_INSTANCES), "bnb:threads=1", 30);
  state.counters["bnb100_timeout"] = b.s.status == SolveStatus::Timeout ? 1 : 0;
  state.counters["bnb100_gap"] = b.s.stats.at("gap_rel");
  state.counters["bnb100_tables_s"] = b.s.stats.at("window_tables_s");
  state.counters["bnb100_wall_s"] = b.wall;
}
BENCHMARK(BM_BnbSetupLength)->Unit(benchmark::kSecond)->Iterations(1);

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
