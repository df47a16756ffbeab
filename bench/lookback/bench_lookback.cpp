// Look-back and exhaustive-search speed. Counters: arc costs per second (window pushes scored
// as arc lengths), arc-cost and shortest-path seconds, augmented-graph arcs and states; paths per
// second for exhaustive search. Wall time (UseRealTime): the look-back uses every core.
//   build-s1/bench/lookback/bench_lookback --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>

#include "areabench/instance.hpp"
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

// Exhaustive search on small.json (4183 paths): paths per second.
void BM_ExhaustiveSmall(benchmark::State& state) {
  static const Instance inst = load("small");
  run_solver(state, inst, "exhaustive");
}
BENCHMARK(BM_ExhaustiveSmall)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace
}  // namespace areabench

BENCHMARK_MAIN();
