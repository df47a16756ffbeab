// On-board routing speed (issue 10 targets: one decision <= 10 us, policy load <= 5 ms). The
// policy has the size of the mb06-b5 one (10 stages, 6 candidates = base + 5 branches at
// waypoints 1, 3, 5, 7, 9, T_train = 100, g = 4, features of every flown segment, so the last
// node has 9 x 4 = 36 dimensions); its numbers are random, the sizes are what the timing sees.
//   build/bench/routing/bench_route --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "areabench/routing/policy.hpp"

namespace areabench::routing {
namespace {

Policy sized_policy(Rule rule) {
  Policy p;
  p.rule = rule;
  p.groups = 4;
  p.h = 0.002;
  p.stage_spacing_m = 1000;
  p.sample_spacing_m = 1.54;
  p.depth_tolerance_m = 2;
  const std::vector<double> base{5, 80, 5, 80, 5, 80, 5, 80, 5, 80, 5};
  p.candidates.push_back(base);
  for (int s : {1, 3, 5, 7, 9}) {
    auto z = base;
    for (int j = s + 1; j <= std::min(10, s + 2); ++j) z[j] += z[j] > 40 ? -9.375 : 9.375;
    p.candidates.push_back(z);
  }
  p.nodes = tree_nodes(p.candidates, 0);
  std::mt19937_64 rng(1);
  std::normal_distribution<double> n(0, 1);
  for (auto& nd : p.nodes) {
    nd.train_count = 100;
    nd.feature_mean.assign(nd.stage * p.groups, 1500.0);
    nd.feature_sd.assign(nd.stage * p.groups, 1.0);
    for (int i = 0; i < 100 * nd.dims(); ++i) nd.train_x.push_back(n(rng));
    for (int i = 0; i < 100 * nd.child_count(); ++i) nd.train_q.push_back(300 + n(rng));
    nd.q_scale = 300;
    nd.L = nd.dims();
    nd.k = 5;
  }
  return p;
}

// The samples of the base path up to waypoint `stage` (1.54 m spacing, sample clock per segment).
std::vector<CtdSample> samples_to(const Policy& p, int stage) {
  std::vector<CtdSample> s;
  std::mt19937_64 rng(2);
  std::normal_distribution<double> n(1500, 1);
  const auto& z = p.candidates[0];
  for (int k = 1; k <= stage; ++k) {
    const double dz = z[k] - z[k - 1], L = std::hypot(1000.0, dz);
    for (double a = 0; a < L; a += 1.54) s.push_back({(k - 1) * 1000 + a / L * 1000, z[k - 1] + a / L * dz, n(rng)});
  }
  return s;
}

void BM_RouteDecision(benchmark::State& state) {
  const Policy p = sized_policy(state.range(1) == 0 ? Rule::KernelQ : Rule::Knn);
  const auto s = samples_to(p, static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(route(p, s));
  state.counters["samples"] = static_cast<double>(s.size());
  state.counters["dims"] = static_cast<double>(state.range(0) * p.groups);
}
// At waypoint 9 (the last decision node, 36 features, every earlier decision re-derived).
BENCHMARK(BM_RouteDecision)->Args({1, 0})->Args({9, 0})->Args({9, 1})->Unit(benchmark::kMicrosecond);

// One node's decision alone (features already computed, as an incremental vehicle would hold them).
void BM_NodeDecide(benchmark::State& state) {
  const Policy p = sized_policy(Rule::KernelQ);
  const DecisionNode& n = p.nodes.back();
  std::vector<double> x(n.dims(), 1500.0), scratch(n.dims() + n.train_count + 1);
  for (auto _ : state) benchmark::DoNotOptimize(decide(p, n, x.data(), scratch.data()));
}
BENCHMARK(BM_NodeDecide)->Unit(benchmark::kMicrosecond);

void BM_PolicyLoad(benchmark::State& state) {
  const auto path = std::filesystem::temp_directory_path() / "areabench_bench_policy.json";
  {
    std::ofstream f(path);
    f << policy_to_json(sized_policy(Rule::KernelQ));
  }
  for (auto _ : state) benchmark::DoNotOptimize(load_policy(path.string()));
  state.counters["bytes"] = static_cast<double>(std::filesystem::file_size(path));
  std::filesystem::remove(path);
}
BENCHMARK(BM_PolicyLoad)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace areabench::routing
BENCHMARK_MAIN();
