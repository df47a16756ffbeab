// Branch and bound over the graph's start-end paths for the SVP-variance objective, with a proven
// upper bound: returns status optimal with a certificate, or the best path and a valid bound on
// the optimum when the budget runs out. Two bounds (parameter `bound`):
//
// Monotonicity (bound=monotone, the depth-first search of run()). A datum at OA node x hit c_x
// times is one observation of c1(x) with noise Rω/c_x (Eq. 5.13, 5.15), i.e. c_x independent
// samples of noise Rω: the information about the field is Σ_x (c_x/Rω) e_x e_xᵀ and the posterior
// covariance (Eq. 5.4) is non-increasing, in the positive-semidefinite order, in every count c_x.
// Hence every UR_ii and Σ_i w_i UR_ii (Eq. 5.19) are non-decreasing in every count. A completion of
// a prefix ending at node u of stage k uses one arc per remaining stage j = k..N-1, so its count at
// x is at most U(x) = Σ_j max over the arcs of stage j that a completion from u can use of that
// arc's count at x. Therefore
//     R(prefix ∪ completion) <= R(prefix ∪ U)   for every completion,
// and a subtree whose bound is not above the incumbent cannot contain a strictly better path. The
// bound is computed as one extra data block on top of the prefix's block-Cholesky factor, only
// where r <= bound_stages stages are left (the block has about r·(OA nodes per stage) data); on
// timeout the root bound R(U of everything) certifies. On mb06-b5 that is 2.07 % above the optimum
// and the search does not get below it in 60 s.
//
// Window bound (bound=window, default; run_window() and bnb_bound.{hpp,cpp}). Split the objective
// by SVP range column c (the SVP points of one range of the SVP grid): R(P) = Σ_c R_c(P), R_c =
// Σ_{i in c} w_i UR_ii. Give column c a window of stages S_c = [kc - before, kc + after) around the
// stage boundary kc nearest its range (clipped to 0..N, at least one segment) and let
// O_c = Σ_{s not in S_c} max over the arcs of stage s of the arc's counts (per OA node). Every path
// P uses one arc per stage, so its counts outside S_c are <= O_c node by node, and by the
// monotonicity above, target by target,
//     R_c(P) <= T_c(P) := R_c(data of P in S_c  ∪  O_c),
// which depends only on the waypoints z_lo..z_hi of the window (lo = first stage of S_c, hi = last
// + 1). Summing, R(P) <= B(P) := Σ_c T_c(z_lo(c)..z_hi(c)) for every path. B is a sum of terms on
// at most L+1 consecutive waypoints (L = longest window), so max over the completions of a prefix
// is a dynamic programme over states = the last L waypoints (the same construction as the
// look-back's augmented graph, Ch. 7.3.2): V_k(state) = max over the next waypoint of (terms whose
// window ends there) + V_{k+1}(next state), V_N = 0. For a prefix z_0..z_k the closed terms (window
// ending at or before k) plus V_k(last L waypoints) is the exact maximum of B over its completions,
// hence a valid bound on R of every completion; the root value V_0 bounds every path.
// T_c is computed exactly by Gaussian conditioning in two steps (the chain rule of the Schur
// complement): condition the window's reachable OA nodes and the column's targets on O_c once per
// column (one Cholesky of Cov(O_c) + noise), then for every window tuple push the tuple's arcs onto
// a small incremental Cholesky of that conditional covariance; T_c = R_c(O_c) + the conditional
// reduction. Data at one node from two blocks (two stages, or a window arc and O_c) are two data of
// noise Rω/c1, Rω/c2: the same information as one of Rω/(c1 + c2), as in the shared objective.
// Tables: Σ_c Π_{j=lo..hi} (nodes of stage j) entries; wider windows are narrowed (longer side
// first) to max_window_tuples. The default 2/2 on mb06-b5: 368955 tuples, about 12.5 s of CPU on 2
// cores, root bound 0.44 % above the optimum (1/1: 1.2 %, 1/2: 0.77 %).
// Search: best first on closed + V over a priority queue of prefixes. V is exact for B, so complete
// paths leave the queue in non-increasing B order, are evaluated by the shared objective (batches
// of 4·threads, in parallel), and the queue's top bounds everything not yet evaluated: it is the
// reported `bound` at a timeout, and the search stops with status optimal when the top (with the
// safety margin) is not above the incumbent.
//
// Numerical safety: every bound is multiplied by (1 + safety) (default 1e-6) before it prunes or
// certifies. The tables and the shared objective compute the same posterior through different
// factorizations; in double precision with Cov(d') condition numbers up to about 1e8 their
// disagreement is below 1e-8 relative (tests/solvers/test_bnb.cpp: a window covering the whole path
// reproduces R to 1e-9), so the margin covers rounding with two orders to spare while costing
// nothing measurable (0.5 % is the target gap).
//
// Not used: the tangent-plane / Frank-Wolfe bound on the flow polytope. R is concave in the
// information J = Σ_x (c_x/Rω) e_x e_xᵀ (matrix inversion is operator convex), so
// R(c) <= R(c0) + ∇R(c0)·(c - c0) is valid and linear in the arc counts; but the maximum of R over
// fractional paths is a weak relaxation here: one datum's reduction saturates in its count
// (c σ²/Rω ≈ 80 samples x 81 at the thermocline of mb06-b5), so a flow that spreads a little of
// the path over every arc collects nearly R(U). Measured on mb06-b5: the uniform flow over all
// 3.5e9 paths (a point of the polytope, arc flow = paths through the arc / all paths) has
// R = 213691 (m/s)²·m², 1.57 % above the optimum 210388, so the relaxation's maximum (and every
// Frank-Wolfe certificate) is at least that far above it — against R(U) = 214753 (2.07 %) and the
// window root bound 211321 (0.44 %). The window bound keeps the path integral where it matters
// (near each column) and relaxes only far away, where the correlation (Lr) is small.
#include <algorithm>
#include <cstdio>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <queue>
#include <string>
#include <vector>

#include "areabench/errors.hpp"
#include "areabench/graph.hpp"
#include "areabench/limits.hpp"
#include "areabench/oa/oa.hpp"
#include "areabench/oa/svp_variance.hpp"
#include "areabench/parallel.hpp"
#include "areabench/params.hpp"
#include "areabench/registry.hpp"
#include "areabench/solvers/bnb_bound.hpp"
#include "areabench/solvers/greedy.hpp"
#include "areabench/solvers/lookback.hpp"
#include "areabench/solvers/path_solver.hpp"

namespace areabench::solvers {
namespace {

// Seconds left of the time budget (infinity without a time limit).
double seconds_left(const SolveContext& ctx) {
  const double t = ctx.options().budget.time_limit_s;
  return std::isfinite(t) ? t - ctx.elapsed_s() : std::numeric_limits<double>::infinity();
}

// A relative gap in messages as a person writes it: "4.14 %".
std::string gap_text(double gap) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g %%", 100 * gap);
  return b;
}

struct BnbOptions {
  std::string bound = "window";
  int window_before = 2;
  int window_after = 2;
  long long max_window_tuples = 4'000'000;
  int bound_stages = 3;
  int init_lookback = 1;
  double rel_tol = 0;
  double safety = 1e-6;
  int threads = 0;
};

const ParamSet<BnbOptions>& bnb_params() {
  static const ParamSet<BnbOptions> ps = [] {
    ParamSet<BnbOptions> s("bnb");
    s.add("bound", &BnbOptions::bound, "window: best-first on the window bound; monotone: depth-first on the monotonicity bound")
        .choices({"window", "monotone"});
    s.add("window_before", &BnbOptions::window_before, "window bound: segments of a column's window before its stage")
        .range(0, 100);
    s.add("window_after", &BnbOptions::window_after, "window bound: segments of a column's window from its stage on")
        .range(0, 100);
    s.add("max_window_tuples", &BnbOptions::max_window_tuples,
          "window bound: narrow the windows until the tables have at most this many entries")
        .range(1, 1'000'000'000'000);
    s.add("bound_stages", &BnbOptions::bound_stages, "monotone bound: compute it at nodes with at most this many stages left")
        .range(1, 100000);
    s.add("init_lookback", &BnbOptions::init_lookback, "n of the look-back run for the first incumbent (-1: none)")
        .range(-1, 100000);
    s.add("rel_tol", &BnbOptions::rel_tol, "prune subtrees whose bound is within this relative tolerance of the incumbent")
        .range(0, 1);
    s.add("safety", &BnbOptions::safety, "relative margin by which every bound (both kinds) is raised before it prunes or certifies (rounding)")
        .range(0, 0.1);
    s.add("threads", &BnbOptions::threads, "threads for the window tables and the leaf evaluations (0: all cores)")
        .range(0, 1024);
    s.check([](const BnbOptions& o) {
      return o.window_before + o.window_after < 1 ? "window_before + window_after must be >= 1" : std::string();
    });
    return s;
  }();
  return ps;
}

class BranchAndBound : public Solver {
 public:
  explicit BranchAndBound(const BnbOptions& o)
      : o_(o), bound_stages_(o.bound_stages), init_n_(o.init_lookback), rel_tol_(o.rel_tol) {}
  std::string name() const override { return "bnb"; }
  bool supports(const Problem& p) const override {
    const PathProblem* pp = as_path_problem(p);
    return pp && dynamic_cast<const oa::SvpVarianceObjective*>(&const_cast<PathProblem*>(pp)->objective());
  }

  SolveSummary solve(Problem& p, const SolveOptions& so) override {
    PathProblem* pp = as_path_problem(p);
    if (!pp) return unsupported(p, so, "branch and bound needs a graph-path problem");
    auto* svp = dynamic_cast<oa::SvpVarianceObjective*>(&pp->objective());
    if (!svp) return unsupported(p, so, "branch and bound's bound is proven for the svp_variance objective only");
    return guarded(p, so, [&](SolveContext& ctx) {
      return o_.bound == "window" ? run_window(ctx, *pp, *svp) : run(ctx, *pp, *svp);
    });
  }

 private:
  SolveSummary run(SolveContext& ctx, PathProblem& p, oa::SvpVarianceObjective& obj) {
    const PathGraph& g = p.graph();
    const oa::OaModel& M = obj.model();
    const int N = g.stages(), nn = g.node_count();
    const double h = M.instance().auv.sample_spacing_m();

    // Live nodes: on some start-end path (the graph keeps only nodes reachable from the start).
    const std::vector<char> reaches = reaches_last_stage(g);
    auto live = [&](int v) { return v != g.end() && reaches[v]; };

    // Samples of every live arc (the last stage's arcs include the final waypoint's sample).
    std::map<std::pair<int, int>, oa::DataSet> arc_data;
    for (int k = 0; k < N; ++k) {
      if (ctx.out_of_budget()) return ctx.finish(SolveStatus::Timeout, "budget exhausted while sampling the graph's arcs");
      for (int u : g.stage_nodes(k))
        if (live(u))
          for (int v : g.successors(u))
            if (live(v)) {
              oa::DataSet d;
              oa::project_segment(M.grid(), g.stage_range(k), g.nodes()[u].depth_m, g.stage_range(k + 1),
                                  g.nodes()[v].depth_m, h, k == N - 1, d);
              arc_data[{u, v}] = std::move(d);
            }
    }

    // Dominating data of every completion from node u at stage k (see the header comment).
    std::vector<double> cnt(M.grid().size(), 0.0), stage_max(M.grid().size(), 0.0);
    auto dominating = [&](int u, int k) {
      std::vector<int> frontier{u}, touched_all;
      for (int j = k; j < N; ++j) {
        std::vector<int> next, touched;
        std::vector<char> seen(nn, 0);
        for (int a : frontier)
          for (int b : g.successors(a)) {
            if (!live(b)) continue;
            for (const oa::Datum& d : arc_data.at({a, b})) {
              if (stage_max[d.node] == 0) touched.push_back(d.node);
              stage_max[d.node] = std::max(stage_max[d.node], d.count);
            }
            if (!seen[b]) seen[b] = 1, next.push_back(b);
          }
        for (int x : touched) {
          if (cnt[x] == 0) touched_all.push_back(x);
          cnt[x] += stage_max[x];
          stage_max[x] = 0;
        }
        frontier = std::move(next);
      }
      oa::DataSet U;
      for (int x : touched_all) {
        U.push_back({x, cnt[x]});
        cnt[x] = 0;
      }
      return U;
    };

    // Initial incumbent: look-back, scored by the shared objective.
    double best = -std::numeric_limits<double>::infinity();
    if (init_n_ >= 0) {
      LookbackOptions lo;
      lo.n = std::min(init_n_, N - 1);
      LookbackResult lr = lookback_path(ctx, p, lo);
      if (lr.complete) best = offer_path(ctx, lr.depths_m);
    }

    oa::IncrementalOa ev(M, M.weights().cwiseSqrt(), Eigen::MatrixXd());
    // R(U of everything) needs one Cholesky of every datum the graph can take; where that does not
    // fit the time left or the memory limit, the banded OA gives it (linear in the section, raised
    // by its stated error), and where even that fails or no time is left, the prior variance Σ w σ²
    // bounds every path instead.
    bool root_prior = false, root_banded = false;
    const double root_bound = [&] {
      const oa::DataSet U = dominating(g.start(), 0);
      const double nu = static_cast<double>(U.size()), ns = M.size();
      const double flops = nu * nu * nu / 3 + nu * nu * ns, bytes = 8.0 * (2 * nu * nu + 2 * nu * ns);
      if (!(bytes <= limits().max_memory_mb * 1024.0 * 1024.0) || flops / kSetupFlopsPerSecond > seconds_left(ctx)) {
        if (seconds_left(ctx) > 0) {
          try {
            oa::BandedOaStats st;
            const double v = M.banded_reduction(U, M.weights().cwiseSqrt(), nullptr, &st);
            obj.count_segment();
            root_banded = true;
            return v * (1.0 + st.error_bound) * (1.0 + o_.safety);
          } catch (const NotPositiveDefinite&) {
          } catch (const std::bad_alloc&) {
          }
        }
        root_prior = true;
        return M.prior_total() * (1.0 + o_.safety);
      }
      ev.push_data(U);
      obj.count_segment();
      const double v = ev.value();
      ev.pop();
      return v * (1.0 + o_.safety);
    }();
    const double value0 = ctx.has_incumbent() ? ctx.best_value() : best;
    best = value0;

    long long nodes = 0, bounds = 0, pruned = 0, leaves = 0;
    bool stop = false;
    std::vector<int> path_nodes(N + 1);
    path_nodes[0] = g.start();
    auto prune_ok = [&](double bound) { return bound * (1.0 + o_.safety) <= best + rel_tol_ * std::abs(best); };

    auto dfs = [&](auto&& self, int u, int k) -> void {
      ++nodes;
      if (ctx.out_of_budget()) stop = true;
      if (stop) return;
      if (k == N) {
        ++leaves;
        obj.count_evaluation();
        if (ev.value() > best) {
          Solution s;
          s.depths_m = g.depths_of(path_nodes);
          best = offer_path(ctx, s.depths_m);
        }
        return;
      }
      if (k > 0 && N - k <= bound_stages_) {
        ev.push_data(dominating(u, k));
        obj.count_segment();
        const double bnd = ev.value();
        ev.pop();
        ++bounds;
        if (prune_ok(bnd)) {
          ++pruned;
          return;
        }
      }
      // Children, best marginal gain first (finds good incumbents early).
      std::vector<std::pair<double, int>> kids;
      for (int v : g.successors(u)) {
        if (!live(v)) continue;
        const double gain = ev.push_data(arc_data.at({u, v}));
        obj.count_segment();
        ev.pop();
        kids.push_back({gain, v});
      }
      std::sort(kids.begin(), kids.end(), [](auto& a, auto& b) { return a.first > b.first; });
      for (const auto& [gain, v] : kids) {
        if (stop) return;
        ev.push_data(arc_data.at({u, v}));
        path_nodes[k + 1] = v;
        self(self, v, k + 1);
        ev.pop();
      }
    };
    dfs(dfs, g.start(), 0);

    const double incumbent = ctx.has_incumbent() ? ctx.best_value() : best;
    // Timeout: the open subtrees have no bound of their own computed, so the root bound certifies.
    const double bound = stop ? std::max(root_bound, incumbent) : incumbent * (1.0 + rel_tol_);
    const double gap = incumbent > 0 ? (bound - incumbent) / incumbent : 0.0;
    // rel_tol > 0 prunes subtrees that may hold a path up to rel_tol better: feasible, not optimal.
    const SolveStatus status = stop ? SolveStatus::Timeout : rel_tol_ > 0 ? SolveStatus::Feasible : SolveStatus::Optimal;
    SolveSummary s = ctx.finish(
        status, stop               ? "budget exhausted: best path with the root bound (relative gap " + gap_text(gap) + ")"
                : rel_tol_ > 0 ? "within rel_tol of the optimum (every other subtree's bound is below (1 + rel_tol) x the incumbent)"
                               : "optimal: every other subtree pruned by the monotonicity bound");
    s.stats["nodes_explored"] = static_cast<double>(nodes);
    s.stats["bounds_computed"] = static_cast<double>(bounds);
    s.stats["subtrees_pruned"] = static_cast<double>(pruned);
    s.stats["leaves_evaluated"] = static_cast<double>(leaves);
    s.stats["root_bound"] = root_bound;
    s.stats["bound"] = bound;
    s.stats["gap_rel"] = gap;
    s.stats["initial_incumbent"] = value0;
    s.stats["root_bound_prior"] = root_prior ? 1.0 : 0.0;
    s.stats["root_bound_banded"] = root_banded ? 1.0 : 0.0;
    if (root_prior)
      s.message += "; root bound = the prior variance (R of all dominating data would not fit the time left or "
                   "AREABENCH_MAX_MEMORY_MB)";
    if (root_banded)
      s.message += "; root bound R(all dominating data) from the banded OA (its dense Cholesky would not fit the time "
                   "left or AREABENCH_MAX_MEMORY_MB)";
    return s;
  }

  // Best-first search on the window bound (see the header comment): the open prefixes in a
  // priority queue by the bound of their best completion; leaves come out in non-increasing bound
  // order and are evaluated exactly (in batches, on `threads`), so the queue's top is a proven bound
  // at every moment.
  SolveSummary run_window(SolveContext& ctx, PathProblem& p, oa::SvpVarianceObjective& obj) {
    const PathGraph& g = p.graph();
    const int N = g.stages();
    const int threads = resolve_thread_count(o_.threads);
    const double margin = 1.0 + o_.safety, ninf = -std::numeric_limits<double>::infinity();
    // The incumbent first: the tables stop at the budget, and a short budget still gives a path.
    if (init_n_ >= 0 && !ctx.out_of_budget()) {
      LookbackOptions lo;
      lo.n = std::min(init_n_, N - 1);
      LookbackResult lr = lookback_path(ctx, p, lo);
      if (lr.complete) offer_path(ctx, lr.depths_m);
    }
    const auto t0 = std::chrono::steady_clock::now();
    const WindowBound wb(g, obj.model(),
                         WindowBoundOptions{o_.window_before, o_.window_after, threads, o_.max_window_tuples,
                                            [&ctx] { return ctx.out_of_budget(); }, [&ctx] { return seconds_left(ctx); }});
    const double table_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double root_bound = wb.root() * margin;

    const double value0 = ctx.has_incumbent() ? ctx.best_value() : ninf;
    auto best = [&] { return ctx.has_incumbent() ? ctx.best_value() : ninf; };
    // A subtree is dropped when its bound (with the safety margin) cannot beat the incumbent by
    // more than rel_tol.
    auto dominated = [&](double f) { return f * margin <= best() + rel_tol_ * std::abs(best()); };

    struct Open {
      double f;    // bound of the best completion (closed terms + DP value)
      double g;    // closed terms
      int k, id;   // waypoints 0..k fixed; id in `tree`
      bool operator<(const Open& o) const { return f < o.f; }
    };
    std::vector<std::pair<int, int>> tree{{-1, g.start()}};  // (parent, node)
    std::priority_queue<Open> open;
    open.push({wb.root(), 0.0, 0, 0});
    std::vector<int> nodes(N + 1);
    auto load = [&](int id, int k) {
      for (int j = k; j >= 0; --j, id = tree[id].first) nodes[j] = tree[id].second;
    };
    long long expanded = 0, pruned = 0, leaves = 0;
    const long long max_evals = ctx.options().budget.max_evaluations;
    bool stop = false;
    std::vector<std::vector<double>> batch;
    std::vector<double> values;
    // The open prefixes must stay within half of AREABENCH_MAX_MEMORY_MB (with the tables): where
    // the bound is nearly flat (every column on R_c(U), a long section) best first degenerates to
    // breadth first and would grow the queue by about 10^7 prefixes a minute.
    const double open_bytes_max = 0.5 * limits().max_memory_mb * 1024.0 * 1024.0 - wb.table_bytes();
    bool memory_stop = false;
    while (!open.empty()) {
      if (ctx.out_of_budget()) {
        stop = true;
        break;
      }
      if (static_cast<double>(tree.size()) * sizeof(tree[0]) + static_cast<double>(open.size()) * sizeof(Open) > open_bytes_max) {
        stop = memory_stop = true;
        break;
      }
      if (dominated(open.top().f)) break;
      if (open.top().k == N) {
        int cap = 4 * threads;
        if (max_evals >= 0) cap = static_cast<int>(std::clamp<long long>(max_evals - ctx.evaluations(), 1, cap));
        batch.clear();
        while (!open.empty() && open.top().k == N && static_cast<int>(batch.size()) < cap && !dominated(open.top().f)) {
          load(open.top().id, N);
          batch.push_back(g.depths_of(nodes));
          open.pop();
        }
        values.assign(batch.size(), 0.0);
        parallel_jobs(
            static_cast<int>(batch.size()), threads, [] { return 0; },
            [&](int&, int j) { values[j] = obj.reduction(batch[j]); });
        obj.count_evaluation(static_cast<long long>(batch.size()));
        leaves += static_cast<long long>(batch.size());
        for (size_t j = 0; j < batch.size(); ++j) {
          Solution s;
          s.depths_m = std::move(batch[j]);
          ctx.offer(s, values[j]);
        }
        continue;
      }
      const Open top = open.top();
      open.pop();
      ++expanded;
      load(top.id, top.k);
      for (int v : g.successors(nodes[top.k])) {
        if (v == g.end()) continue;
        nodes[top.k + 1] = v;
        const double tail = wb.completion(nodes, top.k + 1);
        if (tail == ninf) continue;
        const double closed = top.g + wb.step(nodes, top.k + 1);
        if (dominated(closed + tail)) {
          ++pruned;
          continue;
        }
        tree.push_back({top.id, v});
        open.push({closed + tail, closed, top.k + 1, static_cast<int>(tree.size()) - 1});
      }
    }

    const double incumbent = best();
    // Every path not evaluated lies in an open subtree, whose bound is at most the queue's top.
    const double bound = open.empty() ? incumbent : std::max(incumbent, open.top().f * margin);
    const double gap = incumbent > 0 ? (bound - incumbent) / incumbent : 0.0;
    const SolveStatus status = stop ? SolveStatus::Timeout : gap > 0 ? SolveStatus::Feasible : SolveStatus::Optimal;
    SolveSummary s = ctx.finish(
        status, stop         ? std::string(memory_stop ? "open subtrees reached half of AREABENCH_MAX_MEMORY_MB"
                                                       : "budget exhausted") +
                                   ": best path with the window bound of the open subtrees (relative gap " + gap_text(gap) + ")"
                : gap > 0 ? "within rel_tol of the optimum (every open subtree's window bound is below (1 + rel_tol) x the incumbent)"
                          : "optimal: every other subtree pruned by the window bound");
    s.stats["nodes_explored"] = static_cast<double>(expanded);
    s.stats["subtrees_pruned"] = static_cast<double>(pruned);
    s.stats["leaves_evaluated"] = static_cast<double>(leaves);
    s.stats["open_subtrees"] = static_cast<double>(open.size());
    s.stats["open_memory_stop"] = memory_stop ? 1.0 : 0.0;
    s.stats["root_bound"] = root_bound;
    s.stats["bound"] = bound;
    s.stats["gap_rel"] = gap;
    s.stats["initial_incumbent"] = value0;
    s.stats["window_tables_s"] = table_s;
    s.stats["window_tuples"] = static_cast<double>(wb.windows());
    s.stats["window_columns_untabled"] = wb.incomplete_columns();
    s.stats["window_columns_prior"] = wb.prior_columns();
    s.stats["window_columns_monotone"] = wb.monotone_columns();
    s.stats["window_column_mb"] = wb.column_bytes() / 1e6;
    s.stats["window_tables_mb"] = wb.table_bytes() / 1e6;
    if (wb.monotone_columns() > 0)
      s.message += "; " + std::to_string(wb.monotone_columns()) + " of " + std::to_string(wb.columns()) +
                   " SVP columns bounded by R_c(all dominating data) (their conditioning would not fit the time left or "
                   "AREABENCH_MAX_MEMORY_MB: a valid, weaker bound)";
    if (wb.prior_columns() > 0)
      s.message += "; " + std::to_string(wb.prior_columns()) + " of " + std::to_string(wb.columns()) +
                   " SVP columns bounded by their prior variance (no time was left for R_c(all dominating data): a valid, "
                   "weaker bound)";
    s.stats["window_before"] = wb.before();
    s.stats["window_after"] = wb.after();
    return s;
  }

  BnbOptions o_;
  int bound_stages_;
  int init_n_;
  double rel_tol_;
};

}  // namespace

SolverInfo bnb_info() {
  return {"bnb",
          "branch and bound with a proven monotonicity bound (svp_variance): optimal with certificate, or a "
          "bound when the budget runs out",
          {DecisionSpace::GraphPath},
          bnb_params().specs(),
          [](const Params& p) { return std::make_unique<BranchAndBound>(bnb_params().read(p)); }};
}

}  // namespace areabench::solvers
