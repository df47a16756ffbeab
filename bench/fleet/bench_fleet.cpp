// Fleet speed and memory (issue 24). BM_SingleLookback: one 1-step look-back on mb06-b5 (the
// reference, same run). BM_FleetCoordinateDescent/K: coordinate_descent:n=1 on K copies of
// mb06-b5 0.5 Ly apart (Ly = 1 km), counters rounds and ratio_to_single (its wall time over the
// reference's). BM_FleetEvaluationMemory/K: bytes of one whole evaluation (dense Cov(d', d')
// factor and whitened rows, 8(m² + m n)) and of the incremental stack holding all K paths.
//   build/bench/fleet/bench_fleet --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <string>

#include "areabench/problems/fleet.hpp"
#include "areabench/registry.hpp"

namespace areabench {
namespace {

using json = nlohmann::json;
const std::string kMb06 = std::string(AREABENCH_INSTANCES) + "/mb06-b5.json";

Instance fleet_of(int K) {
  json f = {{"name", "mb06-x" + std::to_string(K)}, {"fleet", {{"Ly_m", 1000}, {"sections", json::array()}, {"vehicles", json::array()}}}};
  for (int k = 0; k < K; ++k) {
    f["fleet"]["sections"].push_back({{"y_m", 500.0 * k}, {"instance", kMb06}});
    f["fleet"]["vehicles"].push_back({{"section", k}});
  }
  return parse_instance(f.dump(), "bench-fleet.json");
}

double g_single_s = 0;  // wall time of the reference in this run

void BM_SingleLookback(benchmark::State& state) {
  const Instance inst = load_instance(kMb06);
  auto p = make_problem("svp_path", inst);
  auto s = make_solver("lookback:n=1");
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const SolveSummary r = s->solve(*p, SolveOptions{});
    g_single_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (r.status != SolveStatus::Feasible) state.SkipWithError(r.message.c_str());
  }
  state.counters["wall_s"] = g_single_s;
}
BENCHMARK(BM_SingleLookback)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

void BM_FleetCoordinateDescent(benchmark::State& state) {
  const int K = static_cast<int>(state.range(0));
  const Instance inst = fleet_of(K);
  auto p = make_problem("fleet_svp", inst);
  auto s = make_solver("coordinate_descent:n=1");
  SolveSummary r;
  double wall = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    r = s->solve(*p, SolveOptions{});
    wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (r.status != SolveStatus::Feasible) state.SkipWithError(r.message.c_str());
  }
  state.counters["K"] = K;
  state.counters["rounds"] = r.stats["rounds"];
  state.counters["value"] = p->report(r.solution).front().value;
  state.counters["start_value"] = r.stats["start_reduction_m2_s2_m2"];
  state.counters["ratio_to_single"] = g_single_s > 0 ? wall / g_single_s : 0;
}
BENCHMARK(BM_FleetCoordinateDescent)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

void BM_FleetEvaluationMemory(benchmark::State& state) {
  const int K = static_cast<int>(state.range(0));
  const Instance inst = fleet_of(K);
  const fleet::FleetModel m(inst);
  std::vector<std::vector<double>> paths;
  for (int k = 0; k < K; ++k) {
    std::vector<double> z{m.graph(k).start_depth()};
    for (int j = 1; j <= m.graph(k).stages(); ++j) z.push_back(j % 2 ? 80.0 : 5.0);  // the yoyo on the graph levels
    paths.push_back(z);
  }
  const fleet::FleetData d = m.project_all(paths);
  double v = 0;
  for (auto _ : state) v = m.reduction(d);
  fleet::FleetIncremental st(m);
  for (int k = 0; k < K; ++k) {
    fleet::FleetData b;
    m.project_path(k, paths[k], b);
    st.push(b);
  }
  const double md = static_cast<double>(d.size()), n = m.size();
  state.counters["K"] = K;
  state.counters["data"] = md;
  state.counters["svp_points"] = n;
  state.counters["dense_eval_bytes"] = 8 * (md * md + md * n);
  state.counters["stack_bytes"] = st.bytes();
  state.counters["value"] = v;
}
BENCHMARK(BM_FleetEvaluationMemory)->Arg(1)->Arg(2)->Arg(3)->Arg(4)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace areabench

BENCHMARK_MAIN();
