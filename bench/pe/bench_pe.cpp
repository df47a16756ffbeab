// bench_pe: one PE range step and full solves of areabench_pe.
// Environment: areabench/bench/pe_shelf.hpp (RAM-test-like, 1200 m grid), 12 km.
// Cases: 100 Hz, 12 km, dr 20 m, dz 0.5 m (RAM 1.5, single precision -O2: ~0.2 s) and
// 400 Hz, dr 5 m, dz 0.25 m (RAM: ~0.9 s).
#include <benchmark/benchmark.h>

#include <cmath>

#include "areabench/bench/pe_shelf.hpp"
#include "areabench/pe/solver.hpp"
#include "areabench/pe/tangent.hpp"

namespace pe = areabench::pe;

namespace {

pe::Problem make_problem(double f, double dr, double dz, bool field2d) {
  pe::Problem p = areabench::bench::pe_shelf_problem(f, dr, dz, 12000.0);
  if (field2d) {
    // 21 x 41 SVP grid with a range-dependent thermocline, updated at every range step.
    pe::SoundSpeedGrid g;
    for (int i = 0; i <= 20; ++i) g.ranges_m.push_back(600.0 * i);
    for (int j = 0; j <= 40; ++j) g.depths_m.push_back(10.0 * j);
    for (double r : g.ranges_m)
      for (double z : g.depths_m)
        g.c_mps.push_back(1480.0 + 40.0 / (1.0 + std::exp(-(z - 40.0 - r / 1000.0) / 8.0)) + 0.025 * z);
    p.environment.water_field = std::move(g);
  }
  return p;
}

void BM_Step(benchmark::State& st, double f, double dr, double dz, bool field2d) {
  pe::Solver solver(make_problem(f, dr, dz, field2d));
  solver.start();
  for (auto _ : st) {
    if (solver.done()) {
      st.PauseTiming();
      solver.start();
      st.ResumeTiming();
    }
    solver.step();
    benchmark::DoNotOptimize(solver.envelope().data());
  }
  st.counters["points"] = solver.grid().n;
}

void BM_Solve(benchmark::State& st, double f, double dr, double dz, bool field2d) {
  pe::Solver solver(make_problem(f, dr, dz, field2d));
  pe::OutputRequest req;  // tl.line at 50 m, like RAM
  pe::Result res;
  for (auto _ : st) {
    solver.run(req, res);
    benchmark::DoNotOptimize(res.line_tl_db.data());
  }
  st.counters["steps"] = solver.grid().n_steps;
  st.counters["points"] = solver.grid().n;
}

BENCHMARK_CAPTURE(BM_Step, f100_dr20_dz0p5, 100.0, 20.0, 0.5, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Step, f400_dr5_dz0p25, 400.0, 5.0, 0.25, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Step, f100_dr20_dz0p5_field2d, 100.0, 20.0, 0.5, true)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Solve, f100_dr20_dz0p5, 100.0, 20.0, 0.5, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Solve, f400_dr5_dz0p25, 400.0, 5.0, 0.25, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Solve, f100_dr20_dz0p5_field2d, 100.0, 20.0, 0.5, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Solve, f400_dr5_dz0p25_field2d, 400.0, 5.0, 0.25, true)->Unit(benchmark::kMillisecond);

// Thesis-scale A = dTLr/dc (Eq. 5.28-5.30): 100 Hz, 10 km, dr 20 m, dz 0.5 m, 1200 m grid, flat
// 200 m seabed; SVP grid 11 ranges (1 km) x 32 depths (6.25 m, 0..193.75 m) = 352 nodes as MB06;
// TL grid every 192 m from 960 m, 6 depths 15..90 m; alpha = 0.1.
void BM_TangentJacobian(benchmark::State& st) {
  pe::Problem p = make_problem(100.0, 20.0, 0.5, false);
  p.config.max_range_m = 10000.0;
  p.environment.bathymetry = {{0.0, 200.0}};
  pe::SoundSpeedGrid g;
  for (int i = 0; i <= 10; ++i) g.ranges_m.push_back(1000.0 * i);
  for (int j = 0; j < 32; ++j) g.depths_m.push_back(6.25 * j);
  for (double r : g.ranges_m)
    for (double z : g.depths_m)
      g.c_mps.push_back(1480.0 + 40.0 / (1.0 + std::exp(-(z - 40.0 - r / 1000.0) / 8.0)) + 0.025 * z);
  p.environment.water_field = std::move(g);
  pe::OutputRequest req;
  for (double r = 960.0; r <= 10000.0; r += 192.0) req.receiver_ranges_m.push_back(r);
  req.receiver_depths_m = {15.0, 30.0, 45.0, 60.0, 75.0, 90.0};
  req.range_average_alpha = 0.1;
  const int threads = static_cast<int>(st.range(0));
  for (auto _ : st) {
    const pe::TlJacobian j = pe::tl_jacobian(p, req, {threads});
    benchmark::DoNotOptimize(j.d_value_dc.data());
  }
  st.counters["columns"] = 352;
}
BENCHMARK(BM_TangentJacobian)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
