// Local search over single-waypoint moves on the path graph (thesis Ch. 10 future work 3):
// a move changes the depth level of one waypoint z_k (k = 1..N) so that the arcs into and out of
// it stay in the graph. method=steepest takes the best improving move until none improves;
// method=anneal is simulated annealing with random moves, Metropolis acceptance and a geometric
// temperature schedule from t0·|f(init)| to t1·|f(init)|. Deterministic for a given seed.
// Starts from SolveOptions::initial (--init) when given, else from the path named by `init`.
#include <cmath>
#include <random>
#include <stdexcept>

#include "areabench/errors.hpp"
#include "areabench/registry.hpp"
#include "areabench/solvers/baselines.hpp"
#include "areabench/solvers/greedy.hpp"
#include "areabench/solvers/lookback.hpp"
#include "areabench/solvers/path_solver.hpp"

namespace areabench::solvers {
namespace {

struct LocalOptions {
  std::string method = "steepest", init = "yoyo";
  long long iterations = 2000;  // steepest: improving moves; anneal: proposals
  double t0 = 0.01, t1 = 1e-5;  // anneal temperatures relative to |f(init)|
};

const ParamSet<LocalOptions>& local_params() {
  static const ParamSet<LocalOptions> ps = [] {
    ParamSet<LocalOptions> s("local");
    s.add("method", &LocalOptions::method, "steepest ascent or simulated annealing").choices({"steepest", "anneal"});
    s.add("init", &LocalOptions::init, "start when no --init (lookback: n=1)")
        .choices({"yoyo", "predetermined", "greedy", "lookback"});
    s.add("iterations", &LocalOptions::iterations, "steepest: at most this many improving moves; anneal: proposals")
        .range(0, 1000000000);
    s.add("t0", &LocalOptions::t0, "anneal: initial temperature relative to |f(start)|").above(0).max(1e6);
    s.add("t1", &LocalOptions::t1, "anneal: final temperature relative to |f(start)|, at most t0").above(0).max(1e6);
    s.check([](const LocalOptions& o) {
      return o.t1 > o.t0 ? "t1 = " + format_number(o.t1) + " exceeds t0 = " + format_number(o.t0) : std::string();
    });
    return s;
  }();
  return ps;
}

class Local : public Solver {
 public:
  explicit Local(const LocalOptions& o) : o_(o) {}
  std::string name() const override { return "local"; }
  bool supports(const Problem& p) const override { return as_path_problem(p) != nullptr; }

  SolveSummary solve(Problem& p, const SolveOptions& so) override {
    PathProblem* pp = as_path_problem(p);
    if (!pp) return unsupported(p, so, "local search needs a graph-path problem");
    return guarded(p, so, [&](SolveContext& ctx) {
      const PathGraph& g = pp->graph();
      std::vector<int> cur;
      if (!so.initial.depths_m.empty()) {
        try {
          cur = g.nodes_of(so.initial.depths_m);
        } catch (const InfeasibleSolution& e) {
          return ctx.finish(SolveStatus::Invalid, std::string("initial path is not a graph path: ") + e.what());
        }
      } else if (o_.init == "yoyo") {
        cur = g.nodes_of(yoyo_path(g));
      } else if (o_.init == "predetermined") {
        cur = g.nodes_of(predetermined_path(g, pp->instance()));
      } else if (o_.init == "greedy") {
        cur = g.nodes_of(greedy_path(ctx, *pp));
      } else {
        LookbackResult r = lookback_path(ctx, *pp, LookbackOptions{});
        if (!r.complete) return ctx.finish(SolveStatus::Timeout, "budget exhausted in the look-back start");
        cur = g.nodes_of(r.depths_m);
      }
      return o_.method == "steepest" ? steepest(ctx, *pp, cur) : anneal(ctx, *pp, cur);
    });
  }

 private:
  // Alternatives for waypoint k (1..N) of the node path `ids`, excluding the current node.
  static std::vector<int> moves(const PathGraph& g, const std::vector<int>& ids, int k) {
    std::vector<int> out;
    const int N = g.stages();
    for (int v : g.successors(ids[k - 1])) {
      if (v == g.end() || v == ids[k]) continue;
      if (k < N) {
        const auto& s = g.successors(v);
        if (std::find(s.begin(), s.end(), ids[k + 1]) == s.end()) continue;
      }
      out.push_back(v);
    }
    return out;
  }

  SolveSummary steepest(SolveContext& ctx, PathProblem& p, std::vector<int> ids) {
    const PathGraph& g = p.graph();
    const double sign = p.objective().sense() == Sense::Maximize ? 1.0 : -1.0;
    PathCache cache(p.objective(), g);
    offer_path(ctx, g.depths_of(ids));
    double f = sign * cache.value(g.depths_of(ids));
    long long steps = 0, neighbours = 0;
    bool local_opt = false;
    while (steps < o_.iterations && !ctx.out_of_budget()) {
      int best_k = -1, best_v = -1;
      double best_f = f;
      // Last waypoint first, so consecutive candidates share the longest prefix.
      for (int k = g.stages(); k >= 1 && !ctx.out_of_budget(); --k)
        for (int v : moves(g, ids, k)) {
          std::vector<int> cand = ids;
          cand[k] = v;
          const double fc = sign * cache.value(g.depths_of(cand));
          ++neighbours;
          if (fc > best_f) best_f = fc, best_k = k, best_v = v;
        }
      if (best_k < 0) {
        local_opt = !ctx.out_of_budget();
        break;
      }
      ids[best_k] = best_v;
      f = best_f;
      ++steps;
      offer_path(ctx, g.depths_of(ids));
    }
    SolveSummary s = ctx.finish(local_opt ? SolveStatus::Feasible : (ctx.out_of_budget() ? SolveStatus::Timeout : SolveStatus::Feasible),
                                local_opt ? "steepest ascent: local optimum of single-waypoint moves"
                                          : "steepest ascent: stopped by the iteration or evaluation budget");
    s.stats["moves"] = static_cast<double>(steps);
    s.stats["neighbours_evaluated"] = static_cast<double>(neighbours);
    s.stats["local_optimum"] = local_opt ? 1.0 : 0.0;
    return s;
  }

  SolveSummary anneal(SolveContext& ctx, PathProblem& p, std::vector<int> ids) {
    const PathGraph& g = p.graph();
    const double sign = p.objective().sense() == Sense::Maximize ? 1.0 : -1.0;
    PathCache cache(p.objective(), g);
    std::mt19937_64 rng(ctx.options().seed);
    std::uniform_real_distribution<double> unif(0.0, 1.0);
    offer_path(ctx, g.depths_of(ids));
    double f = sign * cache.value(g.depths_of(ids)), best = f;
    const double scale = std::max(std::abs(f), 1e-300);
    long long it = 0, accepted = 0;
    const int N = g.stages();
    for (; it < o_.iterations && !ctx.out_of_budget(); ++it) {
      const double frac = o_.iterations > 1 ? static_cast<double>(it) / (o_.iterations - 1) : 0.0;
      const double T = scale * o_.t0 * std::pow(o_.t1 / o_.t0, frac);
      const int k = 1 + static_cast<int>(rng() % static_cast<std::uint64_t>(N));
      const auto mv = moves(g, ids, k);
      if (mv.empty()) continue;
      std::vector<int> cand = ids;
      cand[k] = mv[rng() % mv.size()];
      const double fc = sign * cache.value(g.depths_of(cand));
      if (fc >= f || unif(rng) < std::exp((fc - f) / T)) {
        ids = std::move(cand);
        f = fc;
        ++accepted;
        if (f > best) {
          best = f;
          offer_path(ctx, g.depths_of(ids));
        }
      }
    }
    SolveSummary s = ctx.finish(it < o_.iterations ? SolveStatus::Timeout : SolveStatus::Feasible,
                                "simulated annealing over single-waypoint moves, " + std::to_string(it) + " proposals");
    s.stats["proposals"] = static_cast<double>(it);
    s.stats["accepted"] = static_cast<double>(accepted);
    return s;
  }

  LocalOptions o_;
};

}  // namespace

SolverInfo local_info() {
  return {"local",
          "local search over single-waypoint graph moves: steepest ascent or simulated annealing, from --init or a baseline",
          {DecisionSpace::GraphPath},
          local_params().specs(),
          [](const Params& p) { return std::make_unique<Local>(local_params().read(p)); },
          /*stochastic=*/true};
}

}  // namespace areabench::solvers
