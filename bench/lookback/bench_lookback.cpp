// Look-back and exhaustive-search speed. Counters: arc costs per second (window pushes scored
// as arc lengths), arc-cost and shortest-path seconds, augmented-graph arcs and states; paths per
// second for exhaustive search. Wall time (UseRealTime): the look-back uses every core.
//   build-s1/bench/lookback/bench_lookback --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <vector>
#include <string>

#include "areabench/bench/scaling.hpp"
#include "areabench/graph.hpp"
#include "areabench/instance.hpp"
#include "areabench/oa/lookback_kernel.hpp"
#include "areabench/oa/svp_variance.hpp"
#include "areabench/problem.hpp"
#include "areabench/registry.hpp"

namespace areabench {
namespace {

Instance load(const std::string& name) { return load_instance(std::string(AREABENCH_INSTANCES) + "/" + name + ".json"); }

void run_solver(benchmark::State& state, const Instance& inst, const std::string& spec) {
  auto p = make_problem("svp_path", inst);
  auto solver = make_solver(spec);
  SolveSummary s;
  for (auto _ : state) {
    s = solver->solve(*p, SolveOptions{});
    if (s.status != SolveStatus::Feasible && s.status != SolveStatus::Optimal) {
      state.SkipWithError(("solver failed: " + s.message).c_str());
      return;
    }
  }
  for (const char* k : {"arc_cost_s", "shortest_path_s", "arc_costs", "arc_costs_per_s", "arcs", "states", "paths_per_s",
                        "paths_evaluated"})
    if (s.stats.count(k)) state.counters[k] = s.stats.at(k);
  state.counters["value"] = p->report(s.solution).front().value;
  state.counters["levels"] = static_cast<double>(std::floor((inst.auv.depth_max_m - inst.auv.depth_min_m) /
                                                            inst.graph.level_spacing_m + 1e-9) + 1);
}

// 1-, 2-, 3-step on mb06-b5 (9 levels, every level reachable in one stage).
void BM_LookbackMb06(benchmark::State& state) {
  static const Instance inst = load("mb06-b5");
  run_solver(state, inst, "lookback:n=" + std::to_string(state.range(0)));
}
BENCHMARK(BM_LookbackMb06)->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

// Single-threaded reference for the same (arc-cost rate per core).
void BM_LookbackMb06OneThread(benchmark::State& state) {
  static const Instance inst = load("mb06-b5");
  run_solver(state, inst, "lookback:threads=1,n=" + std::to_string(state.range(0)));
}
BENCHMARK(BM_LookbackMb06OneThread)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

// Generic evaluator (Objective::incremental) instead of the SVP fast kernel.
void BM_LookbackMb06Generic(benchmark::State& state) {
  static const Instance inst = load("mb06-b5");
  run_solver(state, inst, "lookback:fast=false,n=" + std::to_string(state.range(0)));
}
BENCHMARK(BM_LookbackMb06Generic)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

// Growth with the number of depth levels L (all reachable per stage): VR = 75 m / (L - 1).
void BM_LookbackLevels(benchmark::State& state) {
  Instance inst = load("mb06-b5");
  const int L = static_cast<int>(state.range(1));
  inst.graph.level_spacing_m = (inst.auv.depth_max_m - inst.auv.depth_min_m) / (L - 1);
  run_solver(state, inst, "lookback:n=" + std::to_string(state.range(0)));
}
BENCHMARK(BM_LookbackLevels)
    ->ArgsProduct({{1}, {5, 7, 9, 13, 17}})
    ->ArgsProduct({{2}, {5, 7, 9, 13}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

// Growth with the pitch limit (levels reachable per stage, l): 9 levels, max pitch 0.6, 1.1, 4.3 deg
// (3, 5 and all 9 levels reachable from a mid-water node).
void BM_LookbackPitch(benchmark::State& state) {
  Instance inst = load("mb06-b5");
  inst.auv.max_pitch_deg = state.range(1) / 10.0;
  run_solver(state, inst, "lookback:n=" + std::to_string(state.range(0)));
}
BENCHMARK(BM_LookbackPitch)
    ->ArgsProduct({{2, 3}, {6, 11, 43}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

// Scaling curves with fitted exponents (thesis Eq. 5.2-5.3: look-back costs O(M·N·l^(n+1)), M
// levels, N stages, l levels reachable per stage). Each benchmark runs the whole family itself,
// single-threaded, timed by thread CPU time (robust to other load on the machine), and reports the
// least-squares slope of log(cost) against log(size) beside the expected exponent, for CPU time
// and for arc costs (the count of window evaluations). t_<size>_s are the measured points
// (helpers: bench/common/include/areabench/bench/scaling.hpp).
using bench::report_fit;
using bench::thread_cpu_s;
using Point = bench::ScalingPoint;  // size, CPU s, arc costs

double time_lookback_spec(const Instance& inst, const std::string& spec) {
  auto p = make_problem("svp_path", inst);
  auto solver = make_solver(spec);
  const double t0 = thread_cpu_s();
  solver->solve(*p, SolveOptions{});
  return thread_cpu_s() - t0;
}

Point time_lookback(const Instance& inst, int n, double size) {
  auto p = make_problem("svp_path", inst);
  auto solver = make_solver("lookback:threads=1,n=" + std::to_string(n));
  const double t0 = thread_cpu_s();
  const SolveSummary s = solver->solve(*p, SolveOptions{});
  return {size, thread_cpu_s() - t0, s.stats.count("arc_costs") ? s.stats.at("arc_costs") : 0.0};
}

// Against M = levels, all reachable in one stage (l = M): expected exponent n + 2.
void BM_ScalingLookbackLevels(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  std::vector<Point> pts;
  for (auto _ : state) {
    pts.clear();
    for (int L : {5, 7, 9, 13}) {
      Instance inst = load("mb06-b5");
      inst.graph.level_spacing_m = (inst.auv.depth_max_m - inst.auv.depth_min_m) / (L - 1);
      pts.push_back(time_lookback(inst, n, L));
    }
  }
  report_fit(state, pts, n + 2);
}
BENCHMARK(BM_ScalingLookbackLevels)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(1);

// Against N = stages (section length at 1 km per stage, same levels): expected exponent 1.
void BM_ScalingLookbackStages(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  std::vector<Point> pts;
  for (auto _ : state) {
    pts.clear();
    for (int N : {4, 6, 8, 10}) {
      Instance inst = load("mb06-b5");
      inst.section.max_range_m = 1000.0 * N;
      pts.push_back(time_lookback(inst, n, N));
    }
  }
  report_fit(state, pts, 1);
}
BENCHMARK(BM_ScalingLookbackStages)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(1);

// Against the look-back depth n on mb06-b5 (9 levels, l = 9): arc costs grow as 9^(n+1), reported
// as the ratio per step of n (expected 9).
void BM_ScalingLookbackDepth(benchmark::State& state) {
  std::vector<Point> pts;
  const Instance inst = load("mb06-b5");
  for (auto _ : state) {
    pts.clear();
    for (int n : {0, 1, 2}) pts.push_back(time_lookback(inst, n, n + 1));
  }
  for (const Point& q : pts) state.counters["t_n" + std::to_string(static_cast<int>(q.size) - 1) + "_s"] = q.cpu_s;
  state.counters["time_ratio_per_n"] = std::sqrt(pts[2].cpu_s / pts[0].cpu_s);
  state.counters["arcs_ratio_per_n"] = std::sqrt(pts[2].count / pts[0].count);
  state.counters["expected_ratio_per_n"] = 9;
}
BENCHMARK(BM_ScalingLookbackDepth)->Unit(benchmark::kMillisecond)->Iterations(1);

// Round trip on the Lr = 400 m twin (Fig. 9-16): outbound and return legs iterated.
void BM_LookbackRoundTripLr400(benchmark::State& state) {
  static const Instance inst = load("mb06-b5-lr400");
  run_solver(state, inst, "lookback:round_trip=true,n=" + std::to_string(state.range(0)));
}
BENCHMARK(BM_LookbackRoundTripLr400)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

// Fast kernel against the generic evaluator (Objective::incremental) in the same run, one thread,
// thread CPU time: speedup_vs_generic.
void BM_LookbackFastVsGeneric(benchmark::State& state) {
  static const Instance inst = load("mb06-b5");
  const int n = static_cast<int>(state.range(0));
  double fast = 0, generic = 0;
  for (auto _ : state) {
    fast = time_lookback_spec(inst, "lookback:threads=1,n=" + std::to_string(n));
    generic = time_lookback_spec(inst, "lookback:threads=1,fast=false,n=" + std::to_string(n));
  }
  state.counters["fast_cpu_s"] = fast;
  state.counters["generic_cpu_s"] = generic;
  state.counters["speedup_vs_generic"] = generic / fast;
}
BENCHMARK(BM_LookbackFastVsGeneric)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(1);

// Segment blocks built on the pool against the serial build (parallel_blocks=false, the code
// before issue 13's change), in the same run, default threads, wall time: speedup_vs_serial_blocks
// (> 1 on 2 idle cores; about 1 on one core or a saturated machine: the blocks are 5-10 % of a
// one-thread n=2 run, less at n=3). Same path and value (tests: LookbackThreads, AddAllMatchesAdd).
void BM_LookbackParallelBlocks(benchmark::State& state) {
  static const Instance inst = load("mb06-b5");
  const std::string n = std::to_string(state.range(0));
  double par = 0, ser = 0, blocks_par = 0, blocks_ser = 0;
  auto wall = [&](const std::string& spec, double& blocks_s) {
    auto p = make_problem("svp_path", inst);
    auto solver = make_solver(spec);
    const auto t0 = std::chrono::steady_clock::now();
    const SolveSummary s = solver->solve(*p, SolveOptions{});
    blocks_s = s.stats.count("blocks_s") ? s.stats.at("blocks_s") : 0.0;
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  wall("lookback:n=" + n, blocks_par);  // warm-up: the first run pays the page faults of the heap
  for (auto _ : state) {
    ser = wall("lookback:parallel_blocks=false,n=" + n, blocks_ser);
    par = wall("lookback:n=" + n, blocks_par);
  }
  state.counters["wall_s"] = par;
  state.counters["serial_blocks_wall_s"] = ser;
  state.counters["blocks_s"] = blocks_par;
  state.counters["serial_blocks_s"] = blocks_ser;
  state.counters["speedup_vs_serial_blocks"] = ser / par;
}
BENCHMARK(BM_LookbackParallelBlocks)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

// Why the look-back has no exact window pruning (issue 13). Pruning a window (a history of n arcs
// ending at u, plus one child arc out of u) needs an upper bound on its arc length — the child's
// marginal reduction given the n history segments — that is cheaper than the length itself and
// close enough to prune. The cheap candidate is diminishing returns: "a longer history never
// raises a segment's marginal", gain(c | h_n..h_1) <= gain(c | h_{n-1}..h_1), with the shorter
// history's value already known from the shared middle segments. That is submodularity of the
// variance reduction, which Gaussian conditioning does not give (data can explain each other
// away); monotonicity (bnb.cpp header) only bounds the reduction of a data SET, not a marginal.
// This benchmark counts, on mb06-b5, every (history, child) pair with history length n = 1, 2 and
// the pairs where the longer history gives the larger marginal (relative excess > 1e-9, above
// rounding): `violations` > 0 means the bound is false here and a pruning built on it would not
// be exact. `max_excess_rel` is the largest excess relative to the shorter-history marginal.
void BM_LookbackMarginalBound(benchmark::State& state) {
  static const Instance inst = load("mb06-b5");
  const int n = static_cast<int>(state.range(0));
  auto prob = make_problem("svp_path", inst);
  auto* pp = dynamic_cast<PathProblem*>(prob.get());
  auto* svp = dynamic_cast<oa::SvpVarianceObjective*>(&prob->objective());
  if (!pp || !svp) {
    state.SkipWithError("svp_path is not an SVP-variance path problem");
    return;
  }
  const PathGraph& g = pp->graph();
  oa::SegmentBlockSet set(svp->model(), svp->model().weights().cwiseSqrt());
  const int nn = g.node_count();
  std::vector<std::vector<std::pair<int, int>>> succ(nn), pred(nn);  // (node, block id)
  for (int u = 0; u < nn; ++u) {
    if (u == g.end()) continue;
    for (int v : g.successors(u)) {
      if (v == g.end()) continue;
      const double r0 = g.stage_range(g.nodes()[u].stage), r1 = g.stage_range(g.nodes()[v].stage);
      const int id = set.add(r0, g.nodes()[u].depth_m, r1, g.nodes()[v].depth_m, r1 >= inst.section.max_range_m - 1e-9);
      succ[u].push_back({v, id});
      pred[v].push_back({u, id});
    }
  }
  oa::BlockWindow w(set);
  long long pairs = 0, violations = 0;
  double max_excess = 0;
  for (auto _ : state) {
    pairs = violations = 0;
    max_excess = 0;
    // hist: block ids of the history walking back from the window's end node u, newest first;
    // the marginal of each child arc out of u given the n newest against the n - 1 newest.
    std::vector<int> hist;
    for (int u = 0; u < nn; ++u)
      if (u != g.end() && !succ[u].empty()) {
        auto walk = [&](auto&& self, int x, int depth) -> void {
          if (depth == n) {
            for (const auto& [v, child] : succ[u]) {
              (void)v;
              for (int i = n - 2; i >= 0; --i) w.push(hist[i]);
              const double shorter = w.push(child);
              w.clear();
              for (int i = n - 1; i >= 0; --i) w.push(hist[i]);
              const double longer = w.push(child);
              w.clear();
              ++pairs;
              const double excess = (longer - shorter) / std::max(std::abs(shorter), 1e-300);
              if (excess > 1e-9) ++violations;
              max_excess = std::max(max_excess, excess);
            }
            return;
          }
          for (const auto& [p, seg] : pred[x]) {
            hist.push_back(seg);
            self(self, p, depth + 1);
            hist.pop_back();
          }
        };
        walk(walk, u, 0);
      }
  }
  state.counters["pairs"] = static_cast<double>(pairs);
  state.counters["violations"] = static_cast<double>(violations);
  state.counters["violation_share"] = pairs > 0 ? static_cast<double>(violations) / static_cast<double>(pairs) : 0.0;
  state.counters["max_excess_rel"] = max_excess;
}
BENCHMARK(BM_LookbackMarginalBound)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(1);

// Exhaustive search on small.json (4183 paths): paths per second.
void BM_ExhaustiveSmall(benchmark::State& state) {
  static const Instance inst = load("small");
  run_solver(state, inst, "exhaustive");
}
BENCHMARK(BM_ExhaustiveSmall)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

// How far past its wall-time budget a look-back stops (the clock is polled between windows):
// lookback:n=4 on mb06-b5 would run for minutes; budget state.range(0) ms. Counter overshoot_s =
// wall - budget (the conformance suite asserts only that it stops; the size of the overshoot is a
// speed figure and lives here).
void BM_LookbackClockStop(benchmark::State& state) {
  static const Instance inst = load("mb06-b5");
  auto p = make_problem("svp_path", inst);
  auto solver = make_solver("lookback:n=4,max_windows=1e9");
  SolveOptions so;
  so.budget.time_limit_s = static_cast<double>(state.range(0)) / 1000;
  SolveSummary s;
  for (auto _ : state) s = solver->solve(*p, so);
  if (s.status != SolveStatus::Timeout) state.SkipWithError(("expected a timeout: " + s.message).c_str());
  state.counters["budget_s"] = so.budget.time_limit_s;
  state.counters["overshoot_s"] = s.wall_s - so.budget.time_limit_s;
}
BENCHMARK(BM_LookbackClockStop)->Arg(200)->Arg(1000)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

}  // namespace
}  // namespace areabench

BENCHMARK_MAIN();
