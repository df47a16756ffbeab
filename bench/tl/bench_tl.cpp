// bench_tl: speed of the acoustic objectives on the MB06-like instance (instances/mb06-b5.json).
//   BM_PeSolve            one PE solve with the TL-grid receivers (the unit of every MC run)
//   BM_JacobianTangent    A = ∂TLr/∂c by the tangent-linear PE, 1 and 2 threads
//   BM_JacobianFD         A by central differences (Eq. 5.30, 2 PE runs per SVP point), 1 and 2 threads
//   BM_McRealizations     Monte-Carlo TL throughput (realizations/s) on 2 threads
//   BM_LinearTlEvaluate   one linear_tl evaluation of a path (A cached)
//   BM_LinearTlStore      linear_tl with store=dense and store=gram on one instance
//                         ($AREABENCH_BENCH_TL_INSTANCE, default mb06-b5; issue 25 item 2): set-up
//                         CPU (the tangent march, 1 thread), peak-RSS growth, the estimates, one
//                         evaluation of the yoyo path, the relative difference of the two values
//   BM_PeRunTl            one solve_tl on a reused solver (the PE run of an MC realization):
//                         CPU time, heap allocations and minor page faults per run
//   BM_McRealization      MonteCarloTl::posterior_given_data, 1 thread, R realizations per call
//                         (the yoyo MC evaluator's / routing trainer's call): the same counters
//                         per realization (PE run + realization draw + field assembly)
// Study mode (not timed): `bench_tl --tl_study[=quick]` prints
//   1. a-priori linear vs MC tr(W var) for TL and TLr (thesis Ch. 5.4.2) with relative errors,
//   2. MC convergence tables (estimate ± standard error vs realizations, Fig. 5-8c), a priori and
//      posterior for one path,
//   3. Spearman rank correlation of linear vs MC posterior over 24 random paths (Fig. 5-9e, 9-15).
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <cstddef>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numeric>
#include <random>
#include <string>

#include "areabench/bench/allocations.hpp"
#include "areabench/stats.hpp"
#include "areabench/graph.hpp"
#include "areabench/solvers/baselines.hpp"
#include "areabench/tl/linear_tl.hpp"
#include "areabench/tl/mc_tl.hpp"

namespace tl = areabench::tl;
using areabench::Instance;

namespace {

long minor_faults() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);  // the process: worker threads included
  return u.ru_minflt;
}

double process_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Heap allocations, minor page faults and process CPU ms per unit (PE run / realization) over the
// timed loop, after the warm-up call done by the caller.
struct AllocProbe {
  long long a0 = areabench::bench::heap_allocations();
  long f0 = minor_faults();
  double c0 = process_cpu_s();
  void report(benchmark::State& st, double units_per_iteration) const {
    const double u =
        units_per_iteration * static_cast<double>(std::max<benchmark::IterationCount>(1, st.iterations()));
    st.counters["allocs_per_run"] = static_cast<double>(areabench::bench::heap_allocations() - a0) / u;
    st.counters["page_faults_per_run"] = static_cast<double>(minor_faults() - f0) / u;
    st.counters["cpu_ms_per_run"] = 1e3 * (process_cpu_s() - c0) / u;
  }
};

const Instance& mb06() {
  static const Instance inst = areabench::load_instance(std::string(AREABENCH_INSTANCES) + "/mb06-b5.json");
  return inst;
}

void BM_PeSolve(benchmark::State& st) {
  const tl::PeSetup s = tl::make_pe_setup(mb06());
  areabench::pe::Solver solver(s.problem);
  areabench::pe::Result r;
  for (auto _ : st) {
    solver.run(s.request, r);
    benchmark::DoNotOptimize(r.tlr_db.data());
  }
  st.counters["steps"] = solver.grid().n_steps;
  st.counters["points"] = solver.grid().n;
  st.counters["tl_points"] = s.grid.size();
}

void BM_Jacobian(benchmark::State& st, tl::Method method) {
  const Instance& inst = mb06();
  const tl::PeSetup s = tl::make_pe_setup(inst);
  const areabench::oa::OaModel M(inst);
  tl::JacobianOptions o;
  o.method = method;
  o.use_cache = false;
  o.threads = static_cast<int>(st.range(0));
  for (auto _ : st) {
    const tl::Jacobian J = tl::compute_jacobian(inst, s, M, o);
    benchmark::DoNotOptimize(J.A.data());
  }
  st.counters["svp_points"] = M.size();
  st.counters["tl_points"] = s.grid.size();
}

std::vector<double> random_path(const areabench::PathGraph& g, std::mt19937_64& rng) {
  std::vector<int> nodes{g.start()};
  for (;;) {
    const auto& su = g.successors(nodes.back());
    std::vector<int> real;
    for (int x : su)
      if (x != g.end()) real.push_back(x);
    if (real.empty()) break;
    nodes.push_back(real[std::uniform_int_distribution<size_t>(0, real.size() - 1)(rng)]);
  }
  return g.depths_of(nodes);
}

void BM_McRealizations(benchmark::State& st) {
  tl::McOptions o;
  o.truths = 1;
  o.realizations = static_cast<int>(st.range(0));
  o.threads = 2;
  const tl::MonteCarloTl mc(mb06(), o);
  const areabench::PathGraph g(mb06());
  std::mt19937_64 rng(3);
  const auto z = random_path(g, rng);
  long long runs = 0;
  for (auto _ : st) {
    const tl::McResult r = mc.posterior(z);
    runs += r.pe_runs;
    benchmark::DoNotOptimize(r.value);
  }
  st.counters["realizations_per_s"] = benchmark::Counter(static_cast<double>(runs), benchmark::Counter::kIsRate);
}

// The PE run of one MC realization: SVP-grid values in, TL/TLr at the TL points out.
void BM_PeRunTl(benchmark::State& st) {
  const tl::PeSetup s = tl::make_pe_setup(mb06());
  areabench::pe::Solver solver(s.problem);
  areabench::pe::Result r;
  const auto& g = std::get<areabench::pe::SoundSpeedGrid>(s.problem.environment.water_field);
  const std::vector<double> c = g.c_mps;
  tl::TlField f;
  tl::solve_tl(solver, s, c, r, f);  // warm-up
  const AllocProbe probe;
  for (auto _ : st) {
    tl::solve_tl(solver, s, c, r, f);
    benchmark::DoNotOptimize(f.tlr_db.data());
  }
  probe.report(st, 1.0);
  st.counters["tl_points"] = s.grid.size();
}

// posterior_given_data as the yoyo MC evaluator calls it (1 thread per call, R realizations) and,
// with the second argument 2, on 2 threads per call (the routing trainer with threads = 2).
void BM_McRealization(benchmark::State& st) {
  tl::McOptions o;
  o.truths = 1;
  o.realizations = static_cast<int>(st.range(0));
  o.threads = static_cast<int>(st.range(1));
  const tl::MonteCarloTl mc(mb06(), o);
  const areabench::PathGraph g(mb06());
  std::mt19937_64 rng(3);
  const auto z = random_path(g, rng);
  const tl::McPrepared prep = mc.prepare(&z, 1, o.unresolved);
  std::uint64_t seed = 1;
  benchmark::DoNotOptimize(mc.posterior_given_data(prep.data, prep.data_values[0], o.realizations, seed).value);
  const AllocProbe probe;
  for (auto _ : st)
    benchmark::DoNotOptimize(mc.posterior_given_data(prep.data, prep.data_values[0], o.realizations, ++seed).value);
  probe.report(st, o.realizations);
  st.counters["data_nodes"] = static_cast<double>(prep.data.size());
}

void BM_LinearTlEvaluate(benchmark::State& st) {
  tl::LinearTlObjective obj(mb06(), tl::JacobianOptions{});
  const areabench::PathGraph g(mb06());
  std::mt19937_64 rng(3);
  areabench::Solution s;
  s.depths_m = random_path(g, rng);
  for (auto _ : st) benchmark::DoNotOptimize(obj.evaluate(s));
}

// Peak resident memory since the last reset (Linux VmHWM, reset by writing 5 to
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
  return kb / 1024.0;
}

void BM_LinearTlStore(benchmark::State& st) {
  const char* env = std::getenv("AREABENCH_BENCH_TL_INSTANCE");
  const Instance inst = env && *env ? areabench::load_instance(env) : mb06();
  const tl::PeSetup s = tl::make_pe_setup(inst);
  const areabench::oa::OaModel M(inst);
  const areabench::PathGraph g(inst);
  areabench::Solution sol;
  sol.depths_m = areabench::solvers::yoyo_path(g);
  for (auto _ : st) {
    double value[2] = {0, 0};
    for (int k = 0; k < 2; ++k) {
      const std::string name = k == 0 ? "dense" : "gram";
      tl::JacobianOptions o;
      o.use_cache = false;
      o.threads = 1;
      o.store = k == 0 ? tl::Store::Dense : tl::Store::Gram;
      st.counters[name + "_estimate_MB"] =
          (k == 0 ? tl::dense_memory_bytes(s, M) : tl::gram_memory_bytes(s, M, o.field)) / 1048576.0;
      reset_peak_rss();
      const double m0 = rss_mb("VmRSS:"), c0 = process_cpu_s();
      tl::LinearTlObjective obj(inst, o);
      st.counters[name + "_setup_cpu_s"] = process_cpu_s() - c0;
      st.counters[name + "_setup_MB"] = rss_mb("VmHWM:") - m0;
      (void)obj.evaluate(sol);  // warm-up: per-thread buffers
      const int reps = 3;
      const double e0 = process_cpu_s();
      for (int r = 0; r < reps; ++r) value[k] = obj.evaluate(sol);
      st.counters[name + "_eval_ms"] = 1e3 * (process_cpu_s() - e0) / reps;
      st.counters[name + "_B_rows"] = static_cast<double>(obj.weight_factor().rows());
    }
    st.counters["rel_diff"] = std::abs(value[1] - value[0]) / value[0];
    st.counters["value"] = value[0];
  }
  st.counters["tl_points"] = s.grid.size();
  st.counters["svp_points"] = M.size();
  st.counters["data"] = static_cast<double>(areabench::oa::project_path(inst, M.grid(), sol.depths_m).size());
}

BENCHMARK(BM_PeSolve)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Jacobian, tangent, tl::Method::Tangent)->Arg(1)->Arg(2)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_Jacobian, central_differences, tl::Method::CentralDifference)->Arg(1)->Arg(2)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);
BENCHMARK(BM_McRealizations)->Arg(40)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);
BENCHMARK(BM_LinearTlEvaluate)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LinearTlStore)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);
BENCHMARK(BM_PeRunTl)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_McRealization)->Args({2, 1})->Args({8, 1})->Args({8, 2})->UseRealTime()->Unit(benchmark::kMillisecond);


double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void study(bool quick) {
  const Instance& inst = mb06();
  const int R_prior = quick ? 100 : 400, R_conv = quick ? 100 : 400, paths = 24;
  const int T = quick ? 2 : 4, R_path = quick ? 20 : 50;
  std::printf("== tl study on %s (%s) ==\n", inst.name.c_str(), quick ? "quick" : "full");
  tl::JacobianOptions o;
  o.field = tl::Field::Tl;
  tl::LinearTlObjective lin_tl(inst, o);
  o.field = tl::Field::Tlr;
  tl::LinearTlObjective lin_tlr(inst, o);
  const Eigen::VectorXd& w = lin_tlr.setup().grid.weights;

  // 1. A-priori: linear vs MC, TL vs TLr.
  tl::McOptions mo;
  const tl::MonteCarloTl mc(inst, mo);
  double t0 = now_s();
  Eigen::VectorXd mc_tl, mc_tlr;
  const tl::McResult prior = mc.prior(R_prior, tl::Field::Tlr, true, &mc_tl, &mc_tlr);  // samples: TLr
  const double mtl = w.dot(mc_tl), mtlr = w.dot(mc_tlr);
  std::printf("\n1. a-priori tr(W var) (%s), %d MC realizations (%.1f s)\n", lin_tlr.unit().c_str(), R_prior, now_s() - t0);
  std::printf("   %-5s %14s %14s %10s\n", "field", "linear", "MC", "rel.err");
  std::printf("   %-5s %14.6g %14.6g %9.1f%%\n", "TL", lin_tl.prior_total(), mtl, 100 * (lin_tl.prior_total() - mtl) / mtl);
  std::printf("   %-5s %14.6g %14.6g %9.1f%%\n", "TLr", lin_tlr.prior_total(), mtlr,
              100 * (lin_tlr.prior_total() - mtlr) / mtlr);

  std::printf("   a-priori TLr convergence (jackknife standard error):\n   %12s %14s %14s %8s\n", "realizations",
              "estimate", "std.error", "rel.SE");
  for (int R : {10, 20, 50, 100, 200, 400}) {
    if (R > R_prior) break;
    const tl::McEstimate e = tl::mc_estimate(prior, w, R);
    std::printf("   %12d %14.6g %14.6g %7.1f%%\n", R, e.value, e.std_error, 100 * e.std_error / e.value);
  }

  // 2. Convergence of the posterior MC estimate for one path (T truths, R realizations each).
  const areabench::PathGraph g(inst);
  std::mt19937_64 rng(11);
  const auto z0 = random_path(g, rng);
  tl::McOptions c1;
  c1.truths = T;
  c1.realizations = R_conv;
  const tl::MonteCarloTl mcc(inst, c1);
  t0 = now_s();
  const tl::McResult conv = mcc.posterior(z0, tl::Field::Tlr, true);
  areabench::Solution s0;
  s0.depths_m = z0;
  std::printf("\n2. MC posterior TLr convergence, one path, %d truths (%.1f s, %lld PE runs); linear posterior %.6g\n", T,
              now_s() - t0, conv.pe_runs, lin_tlr.details(s0)[2].value);
  std::printf("   %12s %14s %14s %8s\n", "realizations", "estimate", "std.error", "rel.SE");
  for (int R : {5, 10, 20, 50, 100, 200, 400}) {
    if (R > R_conv) break;
    const tl::McEstimate e = tl::mc_estimate(conv, w, R);
    std::printf("   %12d %14.6g %14.6g %7.1f%%\n", R, e.value, e.std_error, 100 * e.std_error / e.value);
  }

  // 3. Spearman over random paths, common random numbers.
  tl::McOptions pm;
  pm.truths = T;
  pm.realizations = R_path;
  const tl::MonteCarloTl mcp(inst, pm);
  std::vector<double> lin, mcv;
  t0 = now_s();
  std::printf("\n3. %d random paths: linear posterior vs MC posterior (T = %d, R = %d)\n", paths, T, R_path);
  for (int p = 0; p < paths; ++p) {
    areabench::Solution s;
    s.depths_m = random_path(g, rng);
    const double l = lin_tlr.details(s)[2].value;
    const tl::McResult r = mcp.posterior(s.depths_m);
    lin.push_back(l);
    mcv.push_back(r.value);
    std::printf("   path %2d: linear %12.6g  MC %12.6g ± %.3g\n", p, l, r.value, r.std_error);
  }
  std::printf("   Spearman(linear, MC) = %.3f over %d paths (%.1f s)\n", areabench::spearman_rank_correlation(lin, mcv), paths, now_s() - t0);
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--tl_study", 10) == 0) {
      study(std::strcmp(argv[i], "--tl_study=quick") == 0);
      return 0;
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
