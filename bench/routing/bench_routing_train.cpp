// Offline training speed of adaptive routing (issue 10 target: mb06-b5, 6 candidates, 100
// training truths, 20 realizations each, <= 5 min on 2 cores). Times the training simulation
// (every truth flown on every candidate, MC posterior per truth and candidate: 12000 PE runs)
// and the Q / feature / leave-one-out step separately; the base path (2-step look-back) and
// the branches are built before the timer. BM_TerminalCost*: the cost of one (truth, candidate)
// terminal cost, mc_tl (20 realizations) against relin_tl (one tangent Jacobian at c(+)), on 2
// truths x the default tree.
//   nice build/bench/routing/bench_routing_train --benchmark_counters_tabular=true
//   nice build/bench/routing/bench_routing_train --benchmark_filter=TerminalCost
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <ctime>

#include "areabench/instance.hpp"
#include "areabench/problems/adaptive_routing.hpp"
#include "areabench/registry.hpp"
#include "areabench/solvers/routing_train.hpp"

namespace areabench {
namespace {

void train(benchmark::State& state, const std::string& name, int truths, int realizations) {
  const Instance inst = load_instance(std::string(AREABENCH_INSTANCES) + "/" + name + ".json");
  RoutingSimOptions so;
  so.realizations = realizations;
  AdaptiveRoutingProblem p(inst, so, 1);
  solvers::RoutingTrainOptions o;
  o.train_truths = truths;
  SolveOptions sopt;
  SolveContext ctx(p, sopt);
  const auto tree = solvers::build_tree(ctx, p, o);
  RoutingSimulation sim;
  double train_s = 0;
  for (auto _ : state) {
    sim = p.simulate(tree.candidates, o.groups, kTrainTruthBase, truths);
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(solvers::train_policy(sim, tree.candidates, inst, o));
    train_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  state.counters["candidates"] = static_cast<double>(tree.candidates.size());
  state.counters["pe_runs"] = static_cast<double>(sim.pe_runs);
  state.counters["simulate_s"] = sim.seconds;
  state.counters["q_and_loo_s"] = train_s;
  state.counters["pe_runs_per_s"] = sim.pe_runs / std::max(1e-9, sim.seconds);
}

void BM_TrainMb06(benchmark::State& state) { train(state, "mb06-b5", static_cast<int>(state.range(0)), 20); }
BENCHMARK(BM_TrainMb06)->Arg(100)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

void BM_TrainRegimes(benchmark::State& state) { train(state, "thermocline-regimes", static_cast<int>(state.range(0)), 20); }
BENCHMARK(BM_TrainRegimes)->Arg(100)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

// Per (truth, candidate): wall and CPU seconds of the simulation of `truths` truths on the tree.
void terminal_cost(benchmark::State& state, const std::string& name, TerminalCost cost, int truths) {
  const Instance inst = load_instance(std::string(AREABENCH_INSTANCES) + "/" + name + ".json");
  RoutingSimOptions so;
  so.realizations = 20;
  so.terminal_cost = cost;
  AdaptiveRoutingProblem p(inst, so, 1);
  solvers::RoutingTrainOptions o;
  SolveOptions sopt;
  SolveContext ctx(p, sopt);
  const auto tree = solvers::build_tree(ctx, p, o);
  RoutingSimulation sim;
  // Process CPU (all threads) of the simulation alone: the set-up above (look-back base path,
  // the PE / OA models) is outside.
  auto cpu_s = [] {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  };
  double cpu = 0;
  for (auto _ : state) {
    const double c0 = cpu_s();
    sim = p.simulate(tree.candidates, o.groups, kTrainTruthBase, truths);
    cpu = cpu_s() - c0;
  }
  const double pairs = static_cast<double>(truths) * tree.candidates.size();
  state.counters["cpu_s_per_pair"] = cpu / pairs;
  state.counters["candidates"] = static_cast<double>(tree.candidates.size());
  state.counters["pairs"] = pairs;
  state.counters["s_per_pair"] = sim.seconds / pairs;
  state.counters["jacobian_s_per_pair"] = sim.jacobians ? sim.jacobian_seconds / sim.jacobians : 0.0;
  state.counters["pe_runs"] = static_cast<double>(sim.pe_runs);
}

void BM_TerminalCostMb06(benchmark::State& state) {
  terminal_cost(state, "mb06-b5", static_cast<TerminalCost>(state.range(0)), 2);
}
BENCHMARK(BM_TerminalCostMb06)->Arg(0)->Arg(1)->ArgName("relin")->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

void BM_TerminalCostRegimes(benchmark::State& state) {
  terminal_cost(state, "thermocline-regimes", static_cast<TerminalCost>(state.range(0)), 4);
}
BENCHMARK(BM_TerminalCostRegimes)->Arg(0)->Arg(1)->ArgName("relin")->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace
}  // namespace areabench

BENCHMARK_MAIN();
