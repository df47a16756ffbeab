// Scaling curves of the objectives and of the look-back over long sections (issue 13). Each
// benchmark runs its family of sizes itself, single-threaded, timed by the thread's CPU time, and
// reports the measured points (t_<size>_s), the least-squares slope of log(cost) against log(size)
// (fitted_exponent_time, and fitted_exponent_<count> for a count of work), the exponent the code's
// algorithm predicts (expected_exponent, derivation beside each benchmark and in bench/README.md)
// and the cost of the largest point relative to the smallest, measured in the same run
// (time_ratio_last_vs_first).
//   build/bench/scaling/bench_scaling --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "areabench/bench/long_section.hpp"
#include "areabench/bench/pe_shelf.hpp"
#include "areabench/bench/scaling.hpp"
#include "areabench/graph.hpp"
#include "areabench/instance.hpp"
#include "areabench/limits.hpp"
#include "areabench/oa/svp_variance.hpp"
#include "areabench/pe/solver.hpp"
#include "areabench/problem.hpp"
#include "areabench/problems/yoyo_params.hpp"
#include "areabench/registry.hpp"
#include "areabench/solvers/baselines.hpp"

namespace areabench {
namespace {

using bench::cpu_per_call;
using bench::loglog_slope;
using bench::report_fit;
using bench::ScalingPoint;
using bench::thread_cpu_s;

Instance load(const std::string& name) { return load_instance(std::string(AREABENCH_INSTANCES) + "/" + name + ".json"); }

Instance long_section(int stages) { return bench::long_section(stages, AREABENCH_INSTANCES); }

// ---- OA evaluation (objectives/oa/src/oa.cpp, OaModel::trace_reduction) ----------------------
// One evaluation with m data nodes and n active SVP points: Cov(d',d') assembly (m²/2 entries),
// its Cholesky (m³/3 flops), the cross-covariance rows H = (G diag √w)ᵀ (m·n entries) and the
// triangular solve L⁻¹H with ||·||²_F (m²·n flops). Cost model C(m, n) = m³/3 + m²·n; its
// log-log slope over the measured (m, n) points is the expected exponent (between 2 and 3 in m
// at fixed n, below 1 in n at fixed m because of the fixed m³/3, 3 when m and n both grow with
// the section length).
double oa_flops(double m, double n) { return m * m * m / 3 + m * m * n; }

struct OaPoint {
  double m, n, cpu_s;
};

// Thread CPU seconds of one trace_reduction of the yoyo path's data (the uncached kernel, the
// same call SvpVarianceObjective::reduction(depths) makes).
OaPoint time_oa(const Instance& inst) {
  oa::OaModel M(inst);
  M.set_options({oa::OaMethod::Dense, 1e-10});  // the dense cost model above
  const oa::DataSet d = oa::project_path(inst, M.grid(), solvers::yoyo_path(PathGraph(inst)));
  const Eigen::VectorXd b = M.weights().cwiseSqrt();
  const Eigen::MatrixXd none;
  const double t = cpu_per_call([&] { benchmark::DoNotOptimize(M.trace_reduction(d, b, none)); });
  return {static_cast<double>(d.size()), static_cast<double>(M.size()), t};
}

// Reports the points against `size` (0: m, 1: n) with the cost model's slope as expected.
void report_oa(benchmark::State& state, const std::vector<OaPoint>& pts, int size) {
  std::vector<ScalingPoint> sp;
  std::vector<double> x, c;
  for (const OaPoint& p : pts) {
    const double s = size == 0 ? p.m : p.n;
    sp.push_back({s, p.cpu_s, oa_flops(p.m, p.n)});
    x.push_back(s), c.push_back(oa_flops(p.m, p.n));
  }
  report_fit(state, sp, loglog_slope(x, c), "");
  state.counters["m_first"] = pts.front().m, state.counters["m_last"] = pts.back().m;
  state.counters["n_first"] = pts.front().n, state.counters["n_last"] = pts.back().n;
  // Flop rate of the cost model at the ends: small factorizations run slower per flop, which
  // lowers the fitted exponent below the model's.
  state.counters["gflops_first"] = 1e-9 * oa_flops(pts.front().m, pts.front().n) / pts.front().cpu_s;
  state.counters["gflops_last"] = 1e-9 * oa_flops(pts.back().m, pts.back().n) / pts.back().cpu_s;
}

// Against m, the data nodes: mb06-b5's OA grid (125 m x 2.34 m) scaled by 2, √2, 1, 1/√2, 1/2
// per axis; the yoyo path then hits more distinct nodes, n (SVP points) stays 331.
void BM_ScalingOaDataNodes(benchmark::State& state) {
  std::vector<OaPoint> pts;
  for (auto _ : state) {
    pts.clear();
    for (double f : {2.0, std::sqrt(2.0), 1.0, std::sqrt(0.5), 0.5}) {
      Instance inst = load("mb06-b5");
      inst.oa.range_step_m *= f;
      inst.oa.depth_step_m *= f;
      pts.push_back(time_oa(inst));
    }
  }
  report_oa(state, pts, 0);
}
BENCHMARK(BM_ScalingOaDataNodes)->Unit(benchmark::kMillisecond)->Iterations(1);

// Against n, the SVP points where the posterior variance is summed: mb06-b5's SVP grid (1 km x
// 5 m, 11 x 32) refined k = 1..4 times per axis (the prior resampled bilinearly), same path and
// OA grid, so m stays 383.
void BM_ScalingOaSvpPoints(benchmark::State& state) {
  std::vector<OaPoint> pts;
  for (auto _ : state) {
    pts.clear();
    for (int k = 1; k <= 4; ++k) {
      Instance inst = load("mb06-b5");
      for (Field2D* f : {&inst.svp.mean_m_s, &inst.svp.sigma_m_s}) {
        const Field2D b = *f;
        Axis r, z;
        for (int i = 0; i < (b.r.size() - 1) * k + 1; ++i) r.x.push_back(b.r.x[0] + i * (b.r.x[1] - b.r.x[0]) / k);
        for (int j = 0; j < (b.z.size() - 1) * k + 1; ++j) z.x.push_back(b.z.x[0] + j * (b.z.x[1] - b.z.x[0]) / k);
        f->r = r, f->z = z;
        f->v.resize(r.size(), z.size());
        for (int i = 0; i < r.size(); ++i)
          for (int j = 0; j < z.size(); ++j) f->v(i, j) = b.at(r.x[i], z.x[j]);
      }
      pts.push_back(time_oa(inst));
    }
  }
  report_oa(state, pts, 1);
}
BENCHMARK(BM_ScalingOaSvpPoints)->Unit(benchmark::kMillisecond)->Iterations(1);

// Against the section length N (stages of 1 km, long_section): m and n both grow as N, so the
// cost model grows as N³ (the size reported is N).
void BM_ScalingOaStages(benchmark::State& state) {
  std::vector<OaPoint> pts;
  std::vector<double> N = {5, 10, 20, 30, 50};
  for (auto _ : state) {
    pts.clear();
    for (double s : N) pts.push_back(time_oa(long_section(static_cast<int>(s))));
  }
  std::vector<ScalingPoint> sp;
  std::vector<double> c;
  for (size_t i = 0; i < pts.size(); ++i) {
    sp.push_back({N[i], pts[i].cpu_s, oa_flops(pts[i].m, pts[i].n)});
    c.push_back(oa_flops(pts[i].m, pts[i].n));
  }
  report_fit(state, sp, loglog_slope(N, c), "");
  state.counters["m_first"] = pts.front().m, state.counters["m_last"] = pts.back().m;
  state.counters["n_first"] = pts.front().n, state.counters["n_last"] = pts.back().n;
}
BENCHMARK(BM_ScalingOaStages)->Unit(benchmark::kMillisecond)->Iterations(1);

// ---- Banded OA against the dense reference over the section length (issue 25) ---------------
// One SVP-variance evaluation of the yoyo path on mb06-b5 mirrored to 10, 25, 50, 100, 200 km,
// by the banded method (objectives/oa/src/banded_oa.cpp) and the dense one in the same run.
// Banded cost: band Cholesky m·W² (W the band rows, fixed by Lr, the OA grid and the path once
// the section is longer than the cut ~9 Lr) plus the column-block solves (n·W·rows per block):
// expected exponent 1 in the length. Memory: the factor panels m·W, the window W², the solve
// buffers (BandedOaStats::bytes) against the dense path's Cov(d',d') and Cov(c1,d')ᵀ (8·(m² + m·n)
// bytes, its workspace). Dense is timed up to AREABENCH_BENCH_DENSE_KM (default 200) km.
void BM_OaBandedVsDenseLength(benchmark::State& state) {
  const std::vector<int> km = {10, 25, 50, 100, 200};
  double dense_max_km = 200;
  if (const char* e = std::getenv("AREABENCH_BENCH_DENSE_KM")) dense_max_km = std::atof(e);
  std::vector<double> x, tb, mb, td, md;
  for (auto _ : state) {
    x.clear(), tb.clear(), mb.clear(), td.clear(), md.clear();
    for (int L : km) {
      const Instance inst = long_section(L);
      oa::OaModel B(inst), D(inst);
      B.set_options({oa::OaMethod::Banded, 1e-10});
      D.set_options({oa::OaMethod::Dense, 1e-10});
      const oa::DataSet d = oa::project_path(inst, B.grid(), solvers::yoyo_path(PathGraph(inst)));
      const Eigen::VectorXd b = B.weights().cwiseSqrt();
      const Eigen::MatrixXd none;
      oa::BandedOaStats st;
      const double fb = B.banded_reduction(d, b, nullptr, &st);
      const double t_b = cpu_per_call([&] { benchmark::DoNotOptimize(B.trace_reduction(d, b, none)); }, 0.3);
      x.push_back(L), tb.push_back(t_b), mb.push_back(st.bytes);
      const std::string k = std::to_string(L);
      state.counters["t_banded_" + k + "_ms"] = 1e3 * t_b;
      state.counters["mem_banded_" + k + "_MB"] = st.bytes / 1e6;
      state.counters["m_" + k] = static_cast<double>(d.size());
      state.counters["band_" + k] = st.band_rows;
      state.counters["rows_per_column_block_" + k] = st.rows_solved / std::ceil(st.columns / 64.0);
      if (L <= dense_max_km) {
        double fd = 0;
        const double t_d = cpu_per_call([&] { fd = D.trace_reduction(d, b, none); }, 0.3);
        const double mem_d = 8.0 * (static_cast<double>(d.size()) * d.size() + static_cast<double>(d.size()) * D.size());
        td.push_back(t_d), md.push_back(mem_d);
        state.counters["time_ratio_dense_over_banded_" + k] = t_d / t_b;
        state.counters["mem_ratio_dense_over_banded_" + k] = mem_d / st.bytes;
        state.counters["rel_diff_" + k] = std::abs(fb - fd) / fd;
      }
    }
  }
  state.counters["fitted_exponent_time"] = loglog_slope(x, tb);
  state.counters["fitted_exponent_memory"] = loglog_slope(x, mb);
  state.counters["expected_exponent"] = 1;
  if (td.size() >= 2) {
    const std::vector<double> xd(x.begin(), x.begin() + static_cast<long>(td.size()));
    state.counters["dense_fitted_exponent_time"] = loglog_slope(xd, td);
    state.counters["dense_fitted_exponent_memory"] = loglog_slope(xd, md);
  }
}
BENCHMARK(BM_OaBandedVsDenseLength)->Unit(benchmark::kMillisecond)->Iterations(1);

// One banded OA evaluation of the yoyo path on the instance file AREABENCH_BENCH_OA_INSTANCE
// (e.g. the Gulf Stream import, bench/README.md), and the dense one when its workspace
// 8·(m² + m·n) is below AREABENCH_MAX_MEMORY_MB (default 2048). Skipped when the variable is unset.
void BM_OaInstanceFile(benchmark::State& state) {
  const char* file = std::getenv("AREABENCH_BENCH_OA_INSTANCE");
  if (!file || !*file) {
    state.SkipWithError("set AREABENCH_BENCH_OA_INSTANCE to an instance file");
    return;
  }
  const Instance inst = load_instance(file);
  oa::OaModel B(inst), D(inst);
  B.set_options({oa::OaMethod::Banded, 1e-10});
  D.set_options({oa::OaMethod::Dense, 1e-10});
  const oa::DataSet d = oa::project_path(inst, B.grid(), solvers::yoyo_path(PathGraph(inst)));
  const Eigen::VectorXd b = B.weights().cwiseSqrt();
  const Eigen::MatrixXd none;
  oa::BandedOaStats st;
  double fb = 0;
  for (auto _ : state) fb = B.banded_reduction(d, b, nullptr, &st);
  const double t_b = cpu_per_call([&] { benchmark::DoNotOptimize(B.trace_reduction(d, b, none)); }, 0.5);
  state.counters["m"] = static_cast<double>(d.size());
  state.counters["n"] = B.size();
  state.counters["band"] = st.band_rows;
  state.counters["t_banded_ms"] = 1e3 * t_b;
  state.counters["mem_banded_MB"] = st.bytes / 1e6;
  state.counters["error_bound"] = st.error_bound;
  state.counters["reduction"] = fb;
  const double mem_d = 8.0 * (static_cast<double>(d.size()) * d.size() + static_cast<double>(d.size()) * D.size());
  state.counters["mem_dense_MB"] = mem_d / 1e6;
  if (mem_d / 1e6 <= limits().max_memory_mb) {
    double fd = 0;
    const double t0 = thread_cpu_s();
    fd = D.trace_reduction(d, b, none);
    state.counters["t_dense_ms"] = 1e3 * (thread_cpu_s() - t0);
    state.counters["rel_diff"] = std::abs(fb - fd) / fd;
  }
}
BENCHMARK(BM_OaInstanceFile)->Unit(benchmark::kMillisecond)->Iterations(1);

// ---- Look-back over long sections (solvers/lookback) ------------------------------------------
// Thesis Eq. 5.2-5.3: O(M·N·l^(n+1)) windows, each an incremental push whose cost is set by the
// data within the correlation footprint of the window (constant once N·Δr exceeds it), so the
// cost grows as N^1 for long sections (bench_lookback's BM_ScalingLookbackStages, N = 4..10,
// is still inside the footprint). predicted_t_50_s = t_10_s · 5 (expected exponent 1);
// marginal_s_per_stage: the least-squares slope of t against N, the cost of each added stage.
// The first n stages have fewer windows (one start node) and the windows near the two ends see
// a truncated footprint, so t ≈ a·N − b with b > 0 and the log-log slope over N = 10..50 is
// somewhat above 1 although the growth is linear.
void BM_ScalingLookbackLongStages(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const std::vector<int> N = n == 1 ? std::vector<int>{10, 20, 30, 40, 50} : std::vector<int>{10, 20, 30, 50};
  std::vector<ScalingPoint> pts;
  for (auto _ : state) {
    pts.clear();
    for (int s : N) {
      const Instance inst = long_section(s);
      auto p = make_problem("svp_path", inst);
      auto solver = make_solver("lookback:threads=1,n=" + std::to_string(n));
      const double t0 = thread_cpu_s();
      const SolveSummary r = solver->solve(*p, SolveOptions{});
      const double t = thread_cpu_s() - t0;
      if (r.status != SolveStatus::Feasible && r.status != SolveStatus::Optimal) {
        state.SkipWithError(("solver failed: " + r.message).c_str());
        return;
      }
      pts.push_back({static_cast<double>(s), t, r.stats.count("arc_costs") ? r.stats.at("arc_costs") : 0.0});
    }
  }
  report_fit(state, pts, 1, "arcs");
  state.counters["predicted_t_50_s"] = pts.front().cpu_s * 50.0 / pts.front().size;
  // Least-squares slope of t against N (linear axes): the CPU seconds each added stage costs.
  double mx = 0, mt = 0, sxx = 0, sxt = 0;
  for (const ScalingPoint& q : pts) mx += q.size / pts.size(), mt += q.cpu_s / pts.size();
  for (const ScalingPoint& q : pts) sxx += (q.size - mx) * (q.size - mx), sxt += (q.size - mx) * (q.cpu_s - mt);
  state.counters["marginal_s_per_stage"] = sxt / sxx;
  state.counters["arcs_first"] = pts.front().count, state.counters["arcs_last"] = pts.back().count;
}
BENCHMARK(BM_ScalingLookbackLongStages)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(1);

// ---- PE march (objectives/pe, split-step Padé, RAM 1.5) ---------------------------------------
// Each range step solves np (Padé terms) tridiagonal systems of the n depth points (Thomas
// algorithm, O(n) each) after an O(changed points) update of the coefficients; the self-starter
// is a fixed number of such solves. Cost O(steps · n · np): expected exponent 1 against the
// range steps (fixed dz) and 1 against the depth points (fixed range).
// The shelf case of bench_pe (areabench/bench/pe_shelf.hpp) at 100 Hz, dr 20 m.
pe::Problem pe_problem(double max_range_m, double dz_m) { return bench::pe_shelf_problem(100.0, 20.0, dz_m, max_range_m); }

ScalingPoint time_pe(double max_range_m, double dz_m, bool depth_axis) {
  pe::Solver solver(pe_problem(max_range_m, dz_m));
  const pe::OutputRequest req;  // tl.line at 50 m
  pe::Result res;
  const double t = cpu_per_call([&] {
    solver.run(req, res);
    benchmark::DoNotOptimize(res.line_tl_db.data());
  });
  const double steps = solver.grid().n_steps, points = solver.grid().n;
  return {depth_axis ? points : steps, t, steps * points};
}

// Against the range steps: 100 Hz, dr 20 m, dz 0.5 m (2402 points), 3, 6, 12, 24 km.
void BM_ScalingPeRangeSteps(benchmark::State& state) {
  std::vector<ScalingPoint> pts;
  for (auto _ : state) {
    pts.clear();
    for (double R : {3000.0, 6000.0, 12000.0, 24000.0}) pts.push_back(time_pe(R, 0.5, false));
  }
  report_fit(state, pts, 1, "cells");
}
BENCHMARK(BM_ScalingPeRangeSteps)->Unit(benchmark::kMillisecond)->Iterations(1);

// Against the depth points: 6 km (300 steps), dz 1, 0.5, 0.25, 0.125 m on the 1200 m grid.
void BM_ScalingPeDepthPoints(benchmark::State& state) {
  std::vector<ScalingPoint> pts;
  for (auto _ : state) {
    pts.clear();
    for (double dz : {1.0, 0.5, 0.25, 0.125}) pts.push_back(time_pe(6000.0, dz, true));
  }
  report_fit(state, pts, 1, "cells");
}
BENCHMARK(BM_ScalingPeDepthPoints)->Unit(benchmark::kMillisecond)->Iterations(1);

// ---- yoyo_params objective (objectives/yoyo, thesis Eq. 6.8-6.10) -----------------------------
// f(p, γ) is a mean over T truths; per truth: fly the adaptive yoyo (samples ∝ section length),
// project the track, then linear: one trace reduction with the dense TL weight (A fixed, from the
// disk cache); mc: R PE runs of posterior realizations (tl::MonteCarloTl) plus the gain of the
// data. Cost T·(fly + gain + R·PE): expected exponent 1 in T, and 1 in R asymptotically (the
// fixed per-truth part lowers the slope at small R). The count is PE runs (mc) or truths.
// One score(20, 0.5) per point on a fresh problem (the memo tables are empty), threads=1 so the
// truths run on the calling thread; the problem's construction (A, truths' prior) is not timed.
ScalingPoint time_yoyo(const Instance& inst, const std::string& spec, double size) {
  auto problem = make_problem(spec + ",threads=1", inst);
  const auto& yp = dynamic_cast<const YoyoParamsProblem&>(*problem).yoyo_objective();
  const double t0 = thread_cpu_s();
  const yoyo::YoyoScore s = yp.score(20, 0.5);
  const double t = thread_cpu_s() - t0;
  return {size, t, s.pe_runs > 0 ? static_cast<double>(s.pe_runs) : static_cast<double>(s.truths)};
}

// Linear evaluator against T = 4, 8, 16, 32 truths (mb06-b5).
void BM_ScalingYoyoLinearTruths(benchmark::State& state) {
  static const Instance inst = load("mb06-b5");
  time_yoyo(inst, "yoyo_params:evaluator=linear,truths=2", 2);  // A into the disk cache, untimed
  std::vector<ScalingPoint> pts;
  for (auto _ : state) {
    pts.clear();
    for (int T : {4, 8, 16, 32}) pts.push_back(time_yoyo(inst, "yoyo_params:evaluator=linear,truths=" + std::to_string(T), T));
  }
  report_fit(state, pts, 1, "truths");
}
BENCHMARK(BM_ScalingYoyoLinearTruths)->Unit(benchmark::kMillisecond)->Iterations(1);

// MC evaluator against T = 1, 2, 4, 8 truths at R = 2 realizations.
void BM_ScalingYoyoMcTruths(benchmark::State& state) {
  static const Instance inst = load("mb06-b5");
  std::vector<ScalingPoint> pts;
  for (auto _ : state) {
    pts.clear();
    for (int T : {1, 2, 4, 8})
      pts.push_back(time_yoyo(inst, "yoyo_params:evaluator=mc,realizations=2,truths=" + std::to_string(T), T));
  }
  report_fit(state, pts, 1, "pe_runs");
}
BENCHMARK(BM_ScalingYoyoMcTruths)->Unit(benchmark::kMillisecond)->Iterations(1);

// MC evaluator against R = 2, 4, 8, 16 realizations for T = 1 truth.
void BM_ScalingYoyoMcRealizations(benchmark::State& state) {
  static const Instance inst = load("mb06-b5");
  std::vector<ScalingPoint> pts;
  for (auto _ : state) {
    pts.clear();
    for (int R : {2, 4, 8, 16})
      pts.push_back(time_yoyo(inst, "yoyo_params:evaluator=mc,truths=1,realizations=" + std::to_string(R), R));
  }
  report_fit(state, pts, 1, "pe_runs");
}
BENCHMARK(BM_ScalingYoyoMcRealizations)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace areabench

BENCHMARK_MAIN();
