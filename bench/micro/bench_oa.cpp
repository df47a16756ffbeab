// One OA objective evaluation on the MB06-like instance, one incremental segment push, and
// exhaustive-search throughput (paths per second) on small.json.
// Run: build/bench/micro/bench_oa [--benchmark_format=json]
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <utility>

#include <Eigen/Cholesky>
#include <cmath>

#include <algorithm>
#include <cstddef>

#include "areabench/bench/allocations.hpp"
#include "areabench/bench/scaling.hpp"
#include "areabench/graph.hpp"
#include "areabench/oa/svp_variance.hpp"
#include "areabench/registry.hpp"
#include "areabench/solvers/baselines.hpp"

namespace {

using namespace areabench;

long minor_faults() {
  rusage u{};
  getrusage(RUSAGE_THREAD, &u);
  return u.ru_minflt;
}

// Heap allocations and minor page faults per iteration of the timed loop (after one warm-up
// call done by the caller before the loop).
struct AllocProbe {
  long long a0 = bench::heap_allocations();
  long f0 = minor_faults();
  void report(benchmark::State& st) const {
    const double it = static_cast<double>(std::max<benchmark::IterationCount>(1, st.iterations()));
    st.counters["allocs_per_eval"] = static_cast<double>(bench::heap_allocations() - a0) / it;
    st.counters["page_faults_per_eval"] = static_cast<double>(minor_faults() - f0) / it;
  }
};

const Instance& mb06() {
  static const Instance i = load_instance(std::string(AREABENCH_INSTANCES) + "/mb06-b5.json");
  return i;
}

// The textbook dense evaluation with fresh Eigen matrices per call (the evaluator before the
// workspaces and kernels): the baseline measured in the same run.
double reference_reduction(const oa::OaModel& M, const oa::DataSet& d, const Eigen::VectorXd& b) {
  Eigen::MatrixXd K = M.data_cov(d);
  Eigen::LLT<Eigen::MatrixXd> llt(K);
  Eigen::MatrixXd H = (M.cross_cov(d).array().colwise() * b.array()).matrix().transpose();
  llt.matrixL().solveInPlace(H);
  return H.squaredNorm();
}

// Thread CPU seconds per call (areabench/bench/scaling.hpp), over at least 0.3 s.
template <class F>
double cpu_per_call(F&& f) {
  return bench::cpu_per_call(std::forward<F>(f), 0.3);
}

// Full evaluation: projection, Cov(d',d') assembly, Cholesky, Σ w UR_ii (Eq. 5.19).
void BM_OaEvaluateYoyo(benchmark::State& st) {
  oa::SvpVarianceObjective obj(mb06());
  const auto z = solvers::yoyo_path(PathGraph(mb06()));
  double v = obj.reduction(z);  // warm-up: the per-thread workspace grows once
  const AllocProbe probe;
  for (auto _ : st) benchmark::DoNotOptimize(v = obj.reduction(z));
  probe.report(st);
  const oa::DataSet d = oa::project_path(mb06(), obj.model().grid(), z);
  st.counters["data_nodes"] = static_cast<double>(d.size());
  // Same-run baseline (thread CPU time, robust to other processes on the cores).
  const Eigen::VectorXd b = obj.model().weights().cwiseSqrt();
  const double ref = reference_reduction(obj.model(), d, b);
  const double t_ref = cpu_per_call([&] { benchmark::DoNotOptimize(reference_reduction(obj.model(), d, b)); });
  const double t_new = cpu_per_call([&] { benchmark::DoNotOptimize(obj.reduction(z)); });
  st.counters["cpu_ms_per_eval"] = 1e3 * t_new;
  st.counters["reference_cpu_ms"] = 1e3 * t_ref;
  st.counters["speedup_vs_reference"] = t_ref / t_new;
  st.counters["rel_diff_vs_reference"] = std::abs(v - ref) / std::abs(ref);
  st.counters["evals_per_s"] = benchmark::Counter(static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_OaEvaluateYoyo)->Unit(benchmark::kMillisecond);

void BM_OaEvaluateFlat(benchmark::State& st) {
  oa::SvpVarianceObjective obj(mb06());
  const std::vector<double> z(11, 5.0);
  benchmark::DoNotOptimize(obj.reduction(z));
  const AllocProbe probe;
  for (auto _ : st) benchmark::DoNotOptimize(obj.reduction(z));
  probe.report(st);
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
  ev->push(prefix * 1000.0, z[prefix], (prefix + 1) * 1000.0, z[prefix + 1]);
  ev->pop();
  const AllocProbe probe;
  for (auto _ : st) {
    benchmark::DoNotOptimize(ev->push(prefix * 1000.0, z[prefix], (prefix + 1) * 1000.0, z[prefix + 1]));
    ev->pop();
  }
  probe.report(st);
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
