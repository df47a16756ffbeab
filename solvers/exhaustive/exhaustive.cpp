// Exhaustive search over every start-end path of the graph. Depth-first, sharing the work of a
// common prefix: the objective's incremental evaluator extends the block Cholesky factor by one
// segment per DFS step and pops it on the way back, so each prefix is factored once.
#include <cmath>
#include <limits>

#include "areabench/registry.hpp"
#include "areabench/solvers/path_solver.hpp"

namespace areabench::solvers {
namespace {

struct ExhaustiveOptions {
  double max_paths = 1e7;
};

const ParamSet<ExhaustiveOptions>& exhaustive_params() {
  static const ParamSet<ExhaustiveOptions> ps = [] {
    ParamSet<ExhaustiveOptions> s("exhaustive");
    s.add("max_paths", &ExhaustiveOptions::max_paths, "refuse graphs with more start-end paths than this").range(1, 1e18);
    return s;
  }();
  return ps;
}

class Exhaustive : public Solver {
 public:
  explicit Exhaustive(const ExhaustiveOptions& o) : max_paths_(o.max_paths) {}
  std::string name() const override { return "exhaustive"; }
  bool supports(const Problem& p) const override { return as_path_problem(p) != nullptr; }

  SolveSummary solve(Problem& p, const SolveOptions& o) override {
    PathProblem* pp = as_path_problem(p);
    if (!pp) return unsupported(p, o, "exhaustive search needs a graph-path problem");
    const PathGraph& g = pp->graph();
    const BigCount count = g.path_count();
    if (!(count.to_double() <= max_paths_))
      return unsupported(p, o, "refused: the graph has " + count.str() + " start-end paths, more than max_paths=" +
                                   BigCount(static_cast<std::uint64_t>(max_paths_)).str() +
                                   " (raise max_paths or use lookback)");
    return guarded(p, o, [&](SolveContext& ctx) {
      auto ev = p.objective().incremental();
      const int N = g.stages();
      std::vector<double> path(N + 1);
      path[0] = g.start_depth();
      long long leaves = 0;
      bool stop = false;
      Solution cand;
      // Recursive DFS; depth N is small (stages), fan-out is the level count.
      auto dfs = [&](auto&& self, int node, int k) -> void {
        if (k == N) {
          double v;
          if (ev) {
            v = ev->value();
          } else {
            cand.depths_m = path;
            v = p.objective().evaluate(cand);
          }
          if (!ctx.has_incumbent() || ctx.better(v, ctx.best_value())) {
            cand.depths_m = path;
            ctx.offer(cand, v);
          }
          if ((++leaves & 255) == 0 && ctx.out_of_budget()) stop = true;
          return;
        }
        for (int next : g.successors(node)) {
          if (stop) return;
          if (next == g.end()) continue;
          path[k + 1] = g.nodes()[next].depth_m;
          if (ev) ev->push(k * g.stage_spacing(), path[k], (k + 1) * g.stage_spacing(), path[k + 1]);
          self(self, next, k + 1);
          if (ev) ev->pop();
        }
      };
      dfs(dfs, g.start(), 0);
      SolveSummary s = ctx.finish(stop ? SolveStatus::Timeout : SolveStatus::Optimal,
                                  stop ? "budget exhausted after " + std::to_string(leaves) + " of " + count.str() + " paths"
                                       : "all " + count.str() + " paths evaluated");
      s.stats["paths_evaluated"] = static_cast<double>(leaves);
      s.stats["paths_per_s"] = s.wall_s > 0 ? leaves / s.wall_s : 0.0;
      return s;
    });
  }

 private:
  double max_paths_;
};

}  // namespace

SolverInfo exhaustive_info() {
  return {"exhaustive",
          "every start-end path of the graph, depth-first with incremental factorization (exact)",
          {DecisionSpace::GraphPath},
          exhaustive_params().specs(),
          [](const Params& p) { return std::make_unique<Exhaustive>(exhaustive_params().read(p)); }};
}

}  // namespace areabench::solvers
