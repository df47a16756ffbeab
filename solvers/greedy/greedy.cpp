// Greedy baseline: one stage at a time, the next waypoint of largest marginal reduction given
// every segment chosen so far (the 0-step look-ahead counterpart of the look-back, Ch. 7.3.2).
#include "areabench/solvers/greedy.hpp"

#include <stdexcept>

#include "areabench/registry.hpp"
#include "areabench/solvers/path_solver.hpp"

namespace areabench::solvers {

std::vector<char> reaches_last_stage(const PathGraph& g) {
  std::vector<char> ok(g.node_count(), 0);
  ok[g.end()] = 1;
  for (int k = g.stages(); k >= 0; --k)
    for (int v : g.stage_nodes(k)) {
      if (k == g.stages()) {
        ok[v] = 1;
        continue;
      }
      for (int w : g.successors(v))
        if (w != g.end() && ok[w]) ok[v] = 1;
    }
  return ok;
}

std::vector<double> greedy_path(SolveContext& ctx, PathProblem& p) {
  const PathGraph& g = p.graph();
  auto ev = p.objective().incremental();
  if (!ev) throw std::runtime_error("greedy needs an objective with an incremental evaluator");
  const double sign = p.objective().sense() == Sense::Maximize ? 1.0 : -1.0;
  const auto ok = reaches_last_stage(g);
  std::vector<int> ids{g.start()};
  for (int k = 0; k < g.stages(); ++k) {
    const int u = ids.back();
    const double r0 = g.stage_range(k), r1 = g.stage_range(k + 1), z0 = g.nodes()[u].depth_m;
    int best = -1;
    double best_gain = 0;
    for (int v : g.successors(u)) {
      if (v == g.end() || !ok[v]) continue;
      const double gain = sign * ev->push(r0, z0, r1, g.nodes()[v].depth_m);
      ev->pop();
      if (best < 0 || gain > best_gain) best = v, best_gain = gain;
    }
    if (best < 0) throw std::runtime_error("greedy: no successor of stage " + std::to_string(k) + " reaches the last stage");
    ev->push(r0, z0, r1, g.nodes()[best].depth_m);
    ids.push_back(best);
    (void)ctx;
  }
  return g.depths_of(ids);
}

PathCache::PathCache(Objective& obj, const PathGraph& g) : ev_(obj.incremental()), dr_(g.stage_spacing()) {
  if (!ev_) throw std::runtime_error("this solver needs an objective with an incremental evaluator");
}

double PathCache::value(const std::vector<double>& z) {
  size_t c = 0;
  while (c < z.size() && c < pushed_.size() && z[c] == pushed_[c]) ++c;
  const int keep = c == 0 ? 0 : static_cast<int>(c) - 1;  // segments whose both ends are unchanged
  while (ev_->depth() > keep) ev_->pop();
  for (int k = ev_->depth(); k + 1 < static_cast<int>(z.size()); ++k) ev_->push(k * dr_, z[k], (k + 1) * dr_, z[k + 1]);
  pushed_ = z;
  return ev_->value();
}

namespace {

class Greedy : public Solver {
 public:
  std::string name() const override { return "greedy"; }
  bool supports(const Problem& p) const override { return as_path_problem(p) != nullptr; }
  SolveSummary solve(Problem& p, const SolveOptions& o) override {
    PathProblem* pp = as_path_problem(p);
    if (!pp) return unsupported(p, o, "greedy needs a graph-path problem");
    return guarded(p, o, [&](SolveContext& ctx) {
      offer_path(ctx, greedy_path(ctx, *pp));
      return ctx.finish(SolveStatus::Feasible, "greedy: largest marginal gain stage by stage");
    });
  }
};

}  // namespace

SolverInfo greedy_info() {
  return {"greedy", "stage by stage, the next waypoint of largest marginal reduction given the path so far",
          {DecisionSpace::GraphPath},
          {},
          [](const Params&) { return std::make_unique<Greedy>(); }};
}

}  // namespace areabench::solvers
