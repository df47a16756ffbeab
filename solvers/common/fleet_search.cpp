// The fleet DFS of fleet_exhaustive and fleet_bnb (see fleet_solver.hpp).
#include <algorithm>
#include <map>
#include <numeric>

#include "areabench/solvers/fleet_solver.hpp"

namespace areabench::solvers {

namespace {

using fleet::FleetData;

// dom[k][j]: dominating data of vehicle k's stages j..N_k-1 and of every later vehicle.
std::vector<std::vector<FleetData>> dominating(const fleet::FleetModel& m) {
  const int K = m.vehicles();
  // Per vehicle and stage: the largest count per node over the stage's arcs.
  std::vector<std::vector<std::map<std::pair<int, int>, double>>> stage(K);
  for (int k = 0; k < K; ++k) {
    const PathGraph& g = m.graph(k);
    stage[k].resize(g.stages());
    for (int j = 0; j < g.stages(); ++j)
      for (int u : g.stage_nodes(j))
        for (int v : g.successors(u)) {
          if (v == g.end()) continue;
          FleetData d;
          m.project_segment(k, j, g.nodes()[u].depth_m, g.nodes()[v].depth_m, d);
          for (const auto& x : d) {
            double& c = stage[k][j][{x.section, x.node}];
            c = std::max(c, x.count);
          }
        }
  }
  std::vector<std::vector<FleetData>> dom(K);
  std::map<std::pair<int, int>, double> acc;  // every later vehicle, then this one's later stages
  for (int k = K - 1; k >= 0; --k) {
    const int N = m.graph(k).stages();
    dom[k].resize(N + 1);
    for (int j = N; j >= 0; --j) {
      if (j < N)
        for (const auto& [key, c] : stage[k][j]) acc[key] += c;
      for (const auto& [key, c] : acc) dom[k][j].push_back({key.first, key.second, c});
    }
  }
  return dom;
}

struct Search {
  SolveContext& ctx;
  const fleet::FleetModel& m;
  bool use_bound;
  double max_nodes;
  fleet::FleetIncremental st;
  std::vector<std::vector<FleetData>> dom;
  FleetPaths paths;
  FleetSearchStats stats;
  bool stop = false;

  Search(SolveContext& c, const fleet::FleetModel& model, bool b, double mx) : ctx(c), m(model), use_bound(b), max_nodes(mx), st(model) {
    if (use_bound) dom = dominating(m);
    for (int k = 0; k < m.vehicles(); ++k) paths.emplace_back(1, m.graph(k).start_depth());
  }

  // The bound with vehicle k done up to stage j (k == K: everything decided).
  double bound(int k, int j) {
    if (k >= m.vehicles()) return st.value();
    ++stats.bounds;
    const double base = st.value();
    const double gain = st.push(dom[k][j]);
    st.pop();
    return base + gain;
  }

  bool prune(double b) const { return ctx.has_incumbent() && !(b > ctx.best_value() * (1 + 1e-12)); }

  void leaf() {
    ++stats.leaves;
    ctx.problem().objective().count_evaluation();
    const double v = st.value();
    if (!ctx.has_incumbent() || ctx.better(v, ctx.best_value())) ctx.offer(fleet_solution(paths), v);
  }

  // Vehicle k at graph node u of stage j.
  void visit(int k, int u, int j) {
    if (stop) return;
    if (k == m.vehicles()) return leaf();
    const PathGraph& g = m.graph(k);
    if (j == g.stages()) return visit(k + 1, m.vehicles() > k + 1 ? m.graph(k + 1).start() : 0, 0);
    std::vector<std::pair<double, int>> kids;
    for (int v : g.successors(u)) {
      if (v == g.end()) continue;
      kids.emplace_back(0.0, v);
    }
    if (use_bound) {
      for (auto& [b, v] : kids) {
        push(k, j, u, v);
        b = bound(k, j + 1);
        st.pop();
        ctx.problem().objective().count_segment();
      }
      std::stable_sort(kids.begin(), kids.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    }
    for (const auto& [b, v] : kids) {
      if (stop) return;
      if (use_bound && prune(b)) {
        ++stats.pruned;
        continue;
      }
      push(k, j, u, v);
      paths[k].push_back(g.nodes()[v].depth_m);
      visit(k, v, j + 1);
      paths[k].pop_back();
      st.pop();
    }
  }

  void push(int k, int j, int u, int v) {
    const PathGraph& g = m.graph(k);
    FleetData d;
    m.project_segment(k, j, g.nodes()[u].depth_m, g.nodes()[v].depth_m, d);
    st.push(d);
    ctx.problem().objective().count_segment();
    if ((++stats.nodes & 63) == 0 && ctx.out_of_budget()) stop = true;
    if (static_cast<double>(stats.nodes) >= max_nodes) stop = true;
  }
};

}  // namespace

FleetSearchStats fleet_search(SolveContext& ctx, const fleet::FleetModel& m, bool bound, double max_nodes) {
  Search s(ctx, m, bound, max_nodes);
  if (bound) s.stats.root_bound = s.bound(0, 0);
  s.visit(0, m.graph(0).start(), 0);
  s.stats.complete = !s.stop;
  return s.stats;
}

}  // namespace areabench::solvers
