// n-step look-back on the augmented graph (thesis Ch. 7.3.2, Fig. 7-11 and 7-13).
//
// A state at layer k carries the waypoints v_max(0,k-n) .. v_k (the last n segments). The arc
// from that state to the one ending in v_{k+1} has the length R' = marginal reduction of segment
// (v_k, v_{k+1}) given the n segments before it (R'_{k,k+1} ≈ R_{k-n..k+1} - R_{k-n..k}), so the
// objective becomes additive and the best augmented path is a shortest path. n = 0 scores
// isolated segments; with n >= N-1 every arc sees the whole history, the sum of arc lengths is
// the exact objective and the result equals exhaustive search.
//
// Arc costs: one depth-first search per window root (layer t, node u, first successor), pushing
// segments into the objective's incremental evaluator (block Cholesky), so windows sharing a
// prefix share its factorization; roots are handed out to the threads of parallel.hpp's pool. For the SVP-variance
// objective a precomputed-block kernel (objectives/oa lookback_kernel) replaces the generic
// evaluator; it gives the same increments to ~1e-10 relative (fast=false selects the generic one).
//
// The segment blocks of the fast kernel are built on the pool too (SegmentBlockSet::add_all; one
// block per segment, independent of the others, so the set is bit-identical to a serial build;
// parallel_blocks=false builds them serially, the baseline of bench_lookback
// BM_LookbackParallelBlocks).
//
// No pruning of windows (issue 13 asked for an exact one). A window's arc length is the child's
// marginal reduction given the n history segments; skipping it needs a bound on that marginal,
// cheaper than the marginal itself, that proves the arc cannot be the best into its to-state (the
// DP's max over the oldest waypoint). Monotonicity in the data counts (solvers/bnb/bnb.cpp) bounds
// the reduction of a data set, not a marginal: R(H ∪ c) − R(H) <= R(H ∪ c ∪ E) − R(H) for any
// extra data E (e.g. every competing oldest segment), which needs a factorization larger than
// the window's own, so it cannot save work. The cheap bound, "a longer history never raises a marginal" (the value with n − 1
// segments, shared by the window's middle segments, bounding the one with n), is submodularity,
// which Gaussian conditioning does not have (data explain each other away), and it is false
// here: bench_lookback BM_LookbackMarginalBound/2 finds 2359 of the 46656 (history, child) pairs
// of mb06-b5 (5.1 %) whose 2-segment marginal exceeds the 1-segment one, by up to 12.3 %
// (n = 1 against n = 0: none of 5913). A pruning on it would change paths; none is done.
//
// Round trip (round_trip=true, end of Ch. 7.3.2): outbound look-back; then the return leg from the
// turn point back to the start, its arcs scored with the outbound data already in the evaluator
// (the outbound posterior is the prior); then the outbound leg again with the return leg as prior,
// constrained to the same turn point; repeat until the outbound leg stops changing.
#include "areabench/solvers/lookback.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <limits>
#include <memory>
#include <stdexcept>
#include <unordered_map>

// g++ 12 reports a false -Wmaybe-uninitialized inside Boost's edge iterator (boost::optional)
// when Bellman-Ford is inlined; silenced for the Boost headers only.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/bellman_ford_shortest_paths.hpp>
#include <boost/graph/dag_shortest_paths.hpp>
#include <boost/graph/dijkstra_shortest_paths.hpp>
#pragma GCC diagnostic pop

#include "areabench/graph.hpp"
#include "areabench/oa/lookback_kernel.hpp"
#include "areabench/oa/svp_variance.hpp"
#include "areabench/parallel.hpp"
#include "areabench/registry.hpp"
#include "areabench/solvers/path_solver.hpp"

namespace areabench::solvers {
namespace {

struct Seg {
  double r0, z0, r1, z1;  // metres
};

// A layered DAG over the graph's nodes: layer t is stage t outbound, stage N - t on the return.
struct Layers {
  int N = 0;
  int source = 0;
  std::vector<double> range_m;          // per layer
  std::vector<double> depth_m;          // per graph node
  std::vector<int> layer;               // per graph node; -1: not on any source-to-end path
  std::vector<std::vector<int>> succ;   // per graph node: next-layer nodes on source-to-end paths
  std::vector<char> end_ok;             // per graph node: may be the last waypoint (layer N)
};

// Keeps only nodes on some source-to-allowed-end path.
void prune(Layers& L) {
  const int nn = static_cast<int>(L.layer.size());
  std::vector<char> fwd(nn, 0), bwd(nn, 0);
  std::vector<std::vector<int>> by_layer(L.N + 1);
  for (int v = 0; v < nn; ++v)
    if (L.layer[v] >= 0) by_layer[L.layer[v]].push_back(v);
  fwd[L.source] = 1;
  for (int t = 0; t < L.N; ++t)
    for (int u : by_layer[t])
      if (fwd[u])
        for (int v : L.succ[u]) fwd[v] = 1;
  for (int v : by_layer[L.N]) bwd[v] = L.end_ok[v];
  for (int t = L.N - 1; t >= 0; --t)
    for (int u : by_layer[t])
      for (int v : L.succ[u])
        if (bwd[v]) bwd[u] = 1;
  for (int v = 0; v < nn; ++v) {
    if (!(fwd[v] && bwd[v])) {
      L.layer[v] = -1;
      L.succ[v].clear();
      continue;
    }
    auto& s = L.succ[v];
    s.erase(std::remove_if(s.begin(), s.end(), [&](int w) { return !(fwd[w] && bwd[w]); }), s.end());
  }
  if (L.layer[L.source] < 0) throw std::runtime_error("look-back: no feasible path from the source to an allowed end");
}

// Outbound: stage k = layer k; end_node >= 0 restricts the last waypoint.
Layers forward_layers(const PathGraph& g, int end_node) {
  Layers L;
  L.N = g.stages();
  L.source = g.start();
  const int nn = g.node_count();
  L.depth_m.resize(nn);
  L.layer.assign(nn, -1);
  L.succ.assign(nn, {});
  L.end_ok.assign(nn, 0);
  for (int t = 0; t <= L.N; ++t) L.range_m.push_back(g.stage_range(t));
  for (int v = 0; v < nn; ++v) {
    if (v == g.end()) continue;
    L.depth_m[v] = g.nodes()[v].depth_m;
    L.layer[v] = g.nodes()[v].stage;
    for (int w : g.successors(v))
      if (w != g.end()) L.succ[v].push_back(w);
    L.end_ok[v] = L.layer[v] == L.N && (end_node < 0 || v == end_node);
  }
  prune(L);
  return L;
}

// Return leg: from the turn node at stage N (layer 0) back to the start node (layer N).
Layers return_layers(const PathGraph& g, int turn) {
  Layers L;
  L.N = g.stages();
  L.source = turn;
  const int nn = g.node_count();
  L.depth_m.resize(nn);
  L.layer.assign(nn, -1);
  L.succ.assign(nn, {});
  L.end_ok.assign(nn, 0);
  for (int t = 0; t <= L.N; ++t) L.range_m.push_back(g.stage_range(L.N - t));
  for (int v = 0; v < nn; ++v) {
    if (v == g.end()) continue;
    L.depth_m[v] = g.nodes()[v].depth_m;
    L.layer[v] = L.N - g.nodes()[v].stage;
    for (int w : g.successors(v))
      if (w != g.end()) L.succ[w].push_back(v);  // reversed arc w -> v
  }
  L.end_ok[g.start()] = 1;
  prune(L);
  return L;
}

std::vector<Seg> segments_of(const Layers& L, const std::vector<int>& nodes) {
  std::vector<Seg> s;
  for (size_t t = 0; t + 1 < nodes.size(); ++t)
    s.push_back({L.range_m[t], L.depth_m[nodes[t]], L.range_m[t + 1], L.depth_m[nodes[t + 1]]});
  return s;
}

// Push/pop of segments by id, generic (Objective::incremental) or SVP fast kernel. The leaf step
// is batched: begin_children fixes the children (the arcs out of the window's last node), the
// history is then pushed below them, and leaf_gains gives each child's increment on the current
// stack (the stack is left unchanged).
class WindowEval {
 public:
  virtual ~WindowEval() = default;
  virtual double push(int seg) = 0;
  virtual void pop() = 0;
  // [col_lo, col_hi): the SVP columns the history pushed after this call may touch (fast kernel).
  virtual void begin_children(const int* segs, int count, int /*col_lo*/, int /*col_hi*/) {
    kids_.assign(segs, segs + count);
  }
  virtual void leaf_gains(double* gains) {
    for (size_t i = 0; i < kids_.size(); ++i) {
      gains[i] = push(kids_[i]);
      pop();
    }
  }
  virtual void end_children() {}

 private:
  std::vector<int> kids_;
};

class GenericEval : public WindowEval {
 public:
  GenericEval(Objective& obj, const std::vector<Seg>& segs) : ev_(obj.incremental()), segs_(segs) {
    if (!ev_) throw std::runtime_error("look-back needs an objective with an incremental evaluator");
  }
  double push(int s) override {
    const Seg& g = segs_[s];
    return ev_->push(g.r0, g.z0, g.r1, g.z1);
  }
  void pop() override { ev_->pop(); }

 private:
  std::unique_ptr<IncrementalPathEvaluator> ev_;
  const std::vector<Seg>& segs_;
};

// Counts like OaPathEvaluator: one segment evaluation per push, one evaluation when a push ends
// at the maximum range.
class FastEval : public WindowEval {
 public:
  FastEval(Objective& obj, const oa::SegmentBlockSet& set, const std::vector<char>& ends_path)
      : obj_(obj), w_(set), ends_path_(ends_path) {}
  double push(int s) override {
    obj_.count_segment();
    if (ends_path_[s]) obj_.count_evaluation();
    return w_.push(s);
  }
  void pop() override { w_.pop(); }
  void begin_children(const int* segs, int count, int col_lo, int col_hi) override {
    kids_.assign(segs, segs + count);
    w_.begin_children(segs, count, col_lo, col_hi);
  }
  void leaf_gains(double* gains) override {
    obj_.count_segment(static_cast<long long>(kids_.size()));
    for (int s : kids_)
      if (ends_path_[s]) obj_.count_evaluation();
    w_.leaf_gains(gains);
  }
  void end_children() override { w_.end_children(); }

 private:
  Objective& obj_;
  oa::BlockWindow w_;
  const std::vector<char>& ends_path_;
  std::vector<int> kids_;
};

struct Record {
  std::string from, to;  // state keys
  double gain;           // arc length, objective unit, larger is better
};

// Number of DFS windows (and of arc costs) the pass will evaluate.
struct WindowCount {
  double pushes = 0, arcs = 0;
};

WindowCount count_windows(const Layers& L, int n) {
  const int nn = static_cast<int>(L.layer.size());
  const int D = std::min(n + 1, L.N);
  // paths[d][u]: number of d-segment paths starting at u.
  std::vector<std::vector<double>> paths(D + 1, std::vector<double>(nn, 0.0));
  for (int u = 0; u < nn; ++u) paths[0][u] = L.layer[u] >= 0 ? 1.0 : 0.0;
  for (int d = 1; d <= D; ++d)
    for (int u = 0; u < nn; ++u)
      for (int v : L.succ[u]) paths[d][u] += paths[d - 1][v];
  WindowCount c;
  for (int d = 1; d <= D; ++d) {
    c.pushes += paths[d][L.source];
    c.arcs += paths[d][L.source];
  }
  for (int u = 0; u < nn; ++u) {
    const int t = L.layer[u];
    if (t < 1 || t + n + 1 > L.N) continue;
    for (int d = 1; d <= n + 1; ++d) c.pushes += paths[d][u];
    c.arcs += paths[n + 1][u];
  }
  return c;
}

struct PassResult {
  bool complete = false;
  std::vector<int> nodes;  // layer 0 .. N
  double estimate = 0;
  std::map<std::string, double> stats;
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The segments a pass scores: the prior first, then every arc of L (arc_seg[u][i]: the segment of
// u's i-th successor arc); ends_path[s]: segment s reaches the end of the section.
struct SegmentTable {
  std::vector<Seg> segs;
  std::vector<std::vector<int>> arc_seg;
  std::vector<char> ends_path;
};
SegmentTable segment_table(const Layers& L, const std::vector<Seg>& prior, double max_range_m) {
  const int nn = static_cast<int>(L.layer.size());
  SegmentTable T{prior, std::vector<std::vector<int>>(nn), {}};
  for (int u = 0; u < nn; ++u) {
    if (L.layer[u] < 0) continue;
    for (int v : L.succ[u]) {
      T.arc_seg[u].push_back(static_cast<int>(T.segs.size()));
      T.segs.push_back({L.range_m[L.layer[u]], L.depth_m[u], L.range_m[L.layer[v]], L.depth_m[v]});
    }
  }
  T.ends_path.resize(T.segs.size());
  for (size_t s = 0; s < T.segs.size(); ++s) T.ends_path[s] = T.segs[s].r1 >= max_range_m - 1e-9;
  return T;
}

// A state's key: its nodes as 2-byte (4-byte when the graph has more than 65535 nodes) integers.
struct StateKeys {
  bool wide;
  std::string key(const std::vector<int>& win, int lo, int hi) const {  // nodes win[lo..hi]
    std::string k;
    for (int i = lo; i <= hi; ++i) {
      if (wide) {
        const std::uint32_t v = static_cast<std::uint32_t>(win[i]);
        k.append(reinterpret_cast<const char*>(&v), 4);
      } else {
        const std::uint16_t v = static_cast<std::uint16_t>(win[i]);
        k.append(reinterpret_cast<const char*>(&v), 2);
      }
    }
    return k;
  }
  int last(const std::string& s) const {  // the state's last node
    if (wide) {
      std::uint32_t x;
      std::memcpy(&x, s.data() + s.size() - 4, 4);
      return static_cast<int>(x);
    }
    std::uint16_t x;
    std::memcpy(&x, s.data() + s.size() - 2, 2);
    return x;
  }
};

// Work units: one per window end node v (layer k < N). The children (arcs out of v) are fixed
// first, then the history is pushed backwards (the arc into v, the one before, ...) down to layer
// max(0, k - n), so every window through the same middle segments shares their work; at the
// bottom the children's gains are the arc lengths out of that history's state.
struct Unit {
  int k, v;
};
struct WorkUnits {
  std::vector<Unit> units;
  std::vector<std::vector<std::pair<int, int>>> preds;  // per node: (predecessor, segment id)
};
WorkUnits work_units(const Layers& L, const SegmentTable& T) {
  const int nn = static_cast<int>(L.layer.size());
  WorkUnits W{{}, std::vector<std::vector<std::pair<int, int>>>(nn)};
  for (int u = 0; u < nn; ++u) {
    if (L.layer[u] < 0) continue;
    for (size_t i = 0; i < L.succ[u].size(); ++i) W.preds[L.succ[u][i]].push_back({u, T.arc_seg[u][i]});
    if (L.layer[u] < L.N && !L.succ[u].empty()) W.units.push_back({L.layer[u], u});
  }
  return W;
}

// The augmented graph of the records (vertex 0 the source state, the last one an artificial sink
// joined from every layer-N state whose last waypoint is an allowed end) and its shortest path
// under the costs C - gain. Fills res (nodes, estimate, stats); the records are released.
void shortest_path(const Layers& L, const StateKeys& keys, std::vector<std::vector<Record>>& records, long long arc_costs, double sign,
                   const std::string& sp, PassResult& res) {
  const int N = L.N;
  const auto t_sp = std::chrono::steady_clock::now();
  std::unordered_map<std::string, int> id;
  std::vector<int> last_node, state_layer;
  auto state = [&](const std::string& k, int last, int layer) {
    auto [it, fresh] = id.try_emplace(k, static_cast<int>(last_node.size()));
    if (fresh) {
      last_node.push_back(last);
      state_layer.push_back(layer);
    }
    return it->second;
  };
  state(keys.key(std::vector<int>{L.source}, 0, 0), L.source, 0);
  struct Edge {
    int f, t;
    double gain;
  };
  std::vector<Edge> edges;
  edges.reserve(arc_costs + 64);
  double cmax = 0;
  for (auto& unit_records : records) {
    for (const Record& r : unit_records) {
      const int lf = keys.last(r.from), lt = keys.last(r.to);
      const int f = state(r.from, lf, L.layer[lf]), t = state(r.to, lt, L.layer[lt]);
      edges.push_back({f, t, r.gain});
      cmax = std::max(cmax, r.gain);
    }
    std::vector<Record>().swap(unit_records);
  }
  const int states = static_cast<int>(last_node.size());
  const int sink = states;
  for (int s = 0; s < states; ++s)
    if (state_layer[s] == N && L.end_ok[last_node[s]]) edges.push_back({s, sink, 0.0});

  // Costs C - gain with C = max(0, largest gain) >= every gain: non-negative, as Dijkstra needs.
  // Every source-to-sink path has exactly N + 1 arcs, so the shift adds (N + 1)·C to every path
  // alike and the shortest path under C - gain is the path of largest total gain.
  using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS, boost::no_property,
                                      boost::property<boost::edge_weight_t, double>>;
  Graph gr(states + 1);
  for (const Edge& e : edges) boost::add_edge(e.f, e.t, cmax - e.gain, gr);
  std::vector<double> dist(states + 1, std::numeric_limits<double>::infinity());
  std::vector<Graph::vertex_descriptor> pred(states + 1);
  for (int v = 0; v <= states; ++v) pred[v] = v;
  if (sp == "dag") {
    boost::dag_shortest_paths(gr, 0, boost::distance_map(dist.data()).predecessor_map(pred.data()));
  } else if (sp == "dijkstra") {
    boost::dijkstra_shortest_paths(gr, 0, boost::distance_map(dist.data()).predecessor_map(pred.data()));
  } else if (sp == "bellman-ford") {
    dist[0] = 0;
    boost::bellman_ford_shortest_paths(
        gr, states + 1,
        boost::weight_map(boost::get(boost::edge_weight, gr)).distance_map(dist.data()).predecessor_map(pred.data()));
  } else {
    throw std::invalid_argument("lookback: sp must be dag, dijkstra or bellman-ford, got '" + sp + "'");
  }
  if (!std::isfinite(dist[sink])) throw std::runtime_error("look-back: the augmented graph has no source-to-sink path");
  std::vector<int> nodes;
  for (int v = static_cast<int>(pred[sink]); v != 0; v = static_cast<int>(pred[v])) nodes.push_back(last_node[v]);
  nodes.push_back(L.source);
  std::reverse(nodes.begin(), nodes.end());
  if (static_cast<int>(nodes.size()) != N + 1) throw std::logic_error("look-back: path of wrong length");
  res.complete = true;
  res.nodes = std::move(nodes);
  res.estimate = sign * ((N + 1) * cmax - dist[sink]);
  res.stats["shortest_path_s"] = seconds_since(t_sp);
  res.stats["states"] = states + 1;
  res.stats["arcs"] = static_cast<double>(edges.size());
  res.stats["lookback_estimate"] = res.estimate;
}

// One look-back pass on L with `prior` segments pushed below every window.
PassResult run_pass(SolveContext& ctx, PathProblem& p, const Layers& L, const std::vector<Seg>& prior,
                    const LookbackOptions& o) {
  const auto t_arcs = std::chrono::steady_clock::now();
  Objective& obj = p.objective();
  const double sign = obj.sense() == Sense::Maximize ? 1.0 : -1.0;
  const int n = o.n, N = L.N;
  const int nn = static_cast<int>(L.layer.size());
  const SegmentTable T = segment_table(L, prior, p.instance().section.max_range_m);
  const std::vector<std::vector<int>>& arc_seg = T.arc_seg;

  int nthreads = resolve_thread_count(o.threads);
  std::unique_ptr<oa::SegmentBlockSet> blocks;
  auto* svp = dynamic_cast<oa::SvpVarianceObjective*>(&obj);
  const auto t_blocks = std::chrono::steady_clock::now();
  if (o.fast && svp) {
    blocks = std::make_unique<oa::SegmentBlockSet>(svp->model(), svp->model().weights().cwiseSqrt());
    // One block per segment, built on the pool (it was a serial 5-8 % of a one-thread n=2 run and
    // so up to 15 % of the wall time on 2 cores); the blocks are the same as built one by one.
    std::vector<oa::SegmentSpec> specs;
    specs.reserve(T.segs.size());
    for (size_t s = 0; s < T.segs.size(); ++s)
      specs.push_back({T.segs[s].r0, T.segs[s].z0, T.segs[s].r1, T.segs[s].z1, T.ends_path[s] != 0});
    // The block precomputation can take most of a short budget: check it here too.
    if (!blocks->add_all(specs, o.parallel_blocks ? nthreads : 1, [&] { return ctx.out_of_budget(); })) return PassResult{};
  }
  const double blocks_s = seconds_since(t_blocks);

  const WorkUnits W = work_units(L, T);
  const std::vector<Unit>& units = W.units;
  // Column interval touched by the segments leaving each layer (fast kernel).
  std::vector<int> layer_c0(N + 1, std::numeric_limits<int>::max()), layer_c1(N + 1, 0);
  if (blocks)
    for (int u = 0; u < nn; ++u)
      if (L.layer[u] >= 0)
        for (int sid : arc_seg[u]) {
          if (blocks->block_rows(sid) == 0) continue;
          layer_c0[L.layer[u]] = std::min(layer_c0[L.layer[u]], blocks->block_c0(sid));
          layer_c1[L.layer[u]] = std::max(layer_c1[L.layer[u]], blocks->block_c1(sid));
        }
  std::vector<std::vector<Record>> records(units.size());
  const StateKeys keys{nn > 65535};

  std::atomic<bool> stop{false};
  // One evaluator per thread (with the prior pushed), on the shared pool of parallel.hpp; the
  // work units are handed out one at a time.
  struct WorkerState {
    std::unique_ptr<WindowEval> ev;
    std::vector<int> win;
    std::vector<double> leaf;
    long long pushes = 0;
  };
  auto make_state = [&]() {
    WorkerState w;
    if (blocks) w.ev = std::make_unique<FastEval>(obj, *blocks, T.ends_path);
    else w.ev = std::make_unique<GenericEval>(obj, T.segs);
    for (size_t s = 0; s < prior.size(); ++s) w.ev->push(static_cast<int>(s));
    w.win.resize(n + 2);
    return w;
  };
  auto body = [&](WorkerState& ws, int job) {
    if (stop) return;
    WindowEval* ev = ws.ev.get();
    std::vector<int>& hist = ws.win;  // hist[j]: node at layer k - j
    std::vector<double>& leaf = ws.leaf;
    const Unit un = units[job];
    const int k = un.k, h = std::min(n, k);
    auto& out = records[job];
    const int cnt = static_cast<int>(L.succ[un.v].size());
    int lo = std::numeric_limits<int>::max(), hi = 0;
    for (int t = std::max(0, k - n); t < k; ++t) lo = std::min(lo, layer_c0[t]), hi = std::max(hi, layer_c1[t]);
    if (lo > hi) lo = hi = 0;
    ev->begin_children(arc_seg[un.v].data(), cnt, lo, hi);
    leaf.resize(cnt);
    std::vector<int> fwd(h + 2);
    auto back = [&](auto&& self, int j) -> void {
      if (stop) return;
      if (j == h) {
        ev->leaf_gains(leaf.data());
        ws.pushes += cnt;
        if (ctx.out_of_budget()) stop = true;
        for (int i = 0; i <= h; ++i) fwd[i] = hist[h - i];
        // From-state: layers max(0,k-n)..k; to-state: layers max(0,k+1-n)..k+1.
        const int drop = k >= n ? 1 : 0;
        const std::string from = keys.key(fwd, 0, h);
        for (int i = 0; i < cnt; ++i) {
          fwd[h + 1] = L.succ[un.v][i];
          out.push_back({from, keys.key(fwd, drop, h + 1), sign * leaf[i]});
        }
        return;
      }
      for (const auto& [p, seg] : W.preds[hist[j]]) {
        if (stop) return;
        hist[j + 1] = p;
        ev->push(seg);
        self(self, j + 1);
        ev->pop();
      }
    };
    hist[0] = un.v;
    back(back, 0);
    ev->end_children();
  };
  nthreads = std::max(1, std::min<int>(nthreads, static_cast<int>(units.size())));
  parallel_jobs(static_cast<int>(units.size()), nthreads, make_state, body);

  PassResult res;
  long long arc_costs = 0;
  for (const auto& r : records) arc_costs += static_cast<long long>(r.size());
  const double arc_s = seconds_since(t_arcs);
  res.stats["arc_cost_s"] = arc_s;  // includes blocks_s
  res.stats["blocks_s"] = blocks_s;
  res.stats["arc_costs"] = static_cast<double>(arc_costs);
  res.stats["arc_costs_per_s"] = arc_s > 0 ? arc_costs / arc_s : 0.0;
  res.stats["threads"] = nthreads;
  res.stats["fast_kernel"] = blocks ? 1.0 : 0.0;
  if (stop) return res;
  shortest_path(L, keys, records, arc_costs, sign, o.sp, res);
  return res;
}

std::vector<double> depths_of(const Layers& L, const std::vector<int>& nodes) {
  std::vector<double> z;
  for (int v : nodes) z.push_back(L.depth_m[v]);
  return z;
}

void add_stats(std::map<std::string, double>& into, const std::map<std::string, double>& from) {
  for (const auto& [k, v] : from) {
    if (k == "arc_costs_per_s" || k == "threads" || k == "fast_kernel" || k == "lookback_estimate") {
      into[k] = v;
    } else {
      into[k] += v;
    }
  }
}

// Everything a lookback spec sets: the pass options and the round-trip iteration.
struct LookbackConfig : LookbackOptions {
  bool round_trip = false;
  int max_iterations = 10;
};

const ParamSet<LookbackConfig>& lookback_params() {
  static const ParamSet<LookbackConfig> ps = [] {
    ParamSet<LookbackConfig> s("lookback");
    s.add("n", &LookbackConfig::n, "segments of history per state (0: isolated segments; above N-1 it is N-1, exact)")
        .range(0, 1000000);
    s.add("sp", &LookbackConfig::sp, "shortest path: dag (topological, linear) | dijkstra | bellman-ford")
        .choices({"dag", "dijkstra", "bellman-ford"});
    s.add("threads", &LookbackConfig::threads, "arc-cost threads (0: all cores)")
        .range(0, 256)
        .limit_env("AREABENCH_MAX_THREADS");
    s.add("fast", &LookbackConfig::fast, "use the precomputed-block SVP kernel when the objective is svp_variance");
    s.add("parallel_blocks", &LookbackConfig::parallel_blocks,
          "fast kernel: build the segment blocks on the arc-cost threads (false: serially, the baseline of "
          "bench_lookback BM_LookbackParallelBlocks; same result)");
    s.add("max_windows", &LookbackConfig::max_windows, "refuse when the arc costs need more window pushes than this")
        .above(0);
    s.add("round_trip", &LookbackConfig::round_trip, "also plan the return leg (outbound/return iterations, Ch. 7.3.2)");
    s.add("max_iterations", &LookbackConfig::max_iterations, "round trip: at most this many return+outbound passes")
        .range(1, 1000000);
    return s;
  }();
  return ps;
}

void check_options(const LookbackOptions& o) {
  LookbackConfig c;
  static_cast<LookbackOptions&>(c) = o;
  lookback_params().validate(c);
}

}  // namespace

LookbackResult lookback_path(SolveContext& ctx, PathProblem& p, const LookbackOptions& o) {
  check_options(o);
  const Layers L = forward_layers(p.graph(), -1);
  PassResult r = run_pass(ctx, p, L, {}, o);
  LookbackResult out;
  out.complete = r.complete;
  out.estimate = r.estimate;
  out.stats = r.stats;
  if (r.complete) out.depths_m = depths_of(L, r.nodes);
  return out;
}

namespace {

class Lookback : public Solver {
 public:
  explicit Lookback(const LookbackConfig& c) : o_(c), round_trip_(c.round_trip), max_iterations_(c.max_iterations) {}
  std::string name() const override { return "lookback"; }
  bool supports(const Problem& p) const override { return as_path_problem(p) != nullptr; }

  SolveSummary solve(Problem& p, const SolveOptions& so) override {
    PathProblem* pp = as_path_problem(p);
    if (!pp) return unsupported(p, so, "look-back needs a graph-path problem");
    if (const std::string why = no_feasible_path(p); !why.empty()) return SolveContext(p, so).finish(SolveStatus::Error, why);
    const PathGraph& g = pp->graph();
    // n above N-1 gives the same windows as N-1 (a window cannot reach before stage 0).
    run_ = o_;
    run_.n = std::min(o_.n, std::max(g.stages() - 1, 0));
    clamp_note_ = run_.n < o_.n ? "n=" + std::to_string(o_.n) + " clamped to N-1=" + std::to_string(run_.n) + "; " : "";
    const WindowCount wc = count_windows(forward_layers(g, -1), run_.n);
    if (!(wc.pushes <= o_.max_windows))
    {
      char buf[160];
      std::snprintf(buf, sizeof buf, "refused: n=%d needs %.3g window pushes, more than max_windows=%.3g", run_.n, wc.pushes,
                    o_.max_windows);
      return unsupported(p, so, std::string(buf) + " (lower n or raise max_windows)");
    }
    return guarded(p, so, [&](SolveContext& ctx) { return round_trip_ ? solve_round_trip(ctx, *pp) : solve_one_way(ctx, *pp); });
  }

 private:
  SolveSummary solve_one_way(SolveContext& ctx, PathProblem& p) {
    LookbackResult r = lookback_path(ctx, p, run_);
    if (!r.complete) {
      SolveSummary s = ctx.finish(SolveStatus::Timeout, "budget exhausted while computing arc costs");
      s.stats = r.stats;
      return s;
    }
    offer_path(ctx, r.depths_m);
    const bool exact = run_.n >= p.graph().stages() - 1;
    SolveSummary s = ctx.finish(exact ? SolveStatus::Optimal : SolveStatus::Feasible,
                                clamp_note_ + (exact ? "n >= N-1: every arc sees the whole history (exact)"
                                                     : std::to_string(run_.n) + "-step look-back (approximate additive objective)"));
    s.stats = r.stats;
    s.stats["n_used"] = run_.n;
    return s;
  }

  SolveSummary solve_round_trip(SolveContext& ctx, PathProblem& p) {
    const PathGraph& g = p.graph();
    std::map<std::string, double> stats;
    const Layers out0 = forward_layers(g, -1);
    PassResult fwd = run_pass(ctx, p, out0, {}, run_);
    add_stats(stats, fwd.stats);
    auto timeout = [&]() {
      SolveSummary s = ctx.finish(SolveStatus::Timeout, "budget exhausted during the round-trip iterations");
      s.stats = stats;
      return s;
    };
    if (!fwd.complete) return timeout();
    const int turn = fwd.nodes.back();
    const Layers back = return_layers(g, turn), out = forward_layers(g, turn);
    std::vector<int> ret;
    int it = 0;
    bool converged = false;
    while (it < max_iterations_ && !converged) {
      ++it;
      PassResult r = run_pass(ctx, p, back, segments_of(out, fwd.nodes), run_);
      add_stats(stats, r.stats);
      if (!r.complete) return timeout();
      ret = r.nodes;
      PassResult f = run_pass(ctx, p, out, segments_of(back, ret), run_);
      add_stats(stats, f.stats);
      if (!f.complete) return timeout();
      converged = f.nodes == fwd.nodes;
      fwd = std::move(f);
    }
    Solution sol;
    sol.depths_m = depths_of(out, fwd.nodes);
    sol.return_depths_m = depths_of(back, ret);
    // Both legs scored by the shared incremental evaluator: outbound segments, then the return.
    auto ev = p.objective().incremental();
    for (const Seg& s : segments_of(out, fwd.nodes)) ev->push(s.r0, s.z0, s.r1, s.z1);
    const double outbound = ev->value();
    for (const Seg& s : segments_of(back, ret)) ev->push(s.r0, s.z0, s.r1, s.z1);
    stats["round_trip_objective"] = ev->value();
    stats["return_leg_gain"] = ev->value() - outbound;
    stats["round_trip_iterations"] = it;
    stats["round_trip_converged"] = converged ? 1.0 : 0.0;
    stats["n_used"] = run_.n;
    stats["arc_costs_per_s"] = stats["arc_cost_s"] > 0 ? stats["arc_costs"] / stats["arc_cost_s"] : 0.0;
    ctx.offer(sol, p.objective().evaluate(sol));
    SolveSummary s = ctx.finish(SolveStatus::Feasible,
                                clamp_note_ + "round trip: outbound leg in depths_m, return leg in return_depths_m; " +
                                    (converged ? "converged" : "not converged") + " after " + std::to_string(it) +
                                    " iteration(s)");
    s.stats = stats;
    return s;
  }

  LookbackOptions o_;
  LookbackOptions run_;     // o_ with n clamped to N-1 for the problem being solved
  std::string clamp_note_;  // says so in the message when it was
  bool round_trip_ = false;
  int max_iterations_ = 10;
};

}  // namespace

SolverInfo lookback_info() {
  return {"lookback",
          "n-step look-back on the augmented graph (Ch. 7.3.2), Boost.Graph shortest path; n >= N-1 is exact",
          {DecisionSpace::GraphPath},
          lookback_params().specs(),
          [](const Params& p) { return std::make_unique<Lookback>(lookback_params().read(p)); }};
}

}  // namespace areabench::solvers
