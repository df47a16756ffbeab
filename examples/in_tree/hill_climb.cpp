// hill_climb: the in-tree solver example of solvers/README.md (would be solvers/hill_climb/
// hill_climb.cpp plus one line in solvers/registry.cpp). From a random path it moves one
// waypoint at a time to another depth level that keeps both of its arcs, accepts a move that
// improves the objective, and restarts from a new random path when no move improves, until the
// budget runs out. tests/plugins/test_in_tree_example.cpp builds and runs it.
#include <memory>
#include <random>
#include <vector>

#include "areabench/graph.hpp"
#include "areabench/params.hpp"
#include "areabench/registry.hpp"

namespace areabench::solvers {
namespace {

struct HillClimbOptions {
  int restarts = 50;  // random starting paths at most
};

const ParamSet<HillClimbOptions>& hill_climb_params() {
  static const ParamSet<HillClimbOptions> ps = [] {
    ParamSet<HillClimbOptions> s("hill_climb");
    s.add("restarts", &HillClimbOptions::restarts, "random starting paths at most").range(1, 1000000);
    return s;
  }();
  return ps;
}

// A uniformly random walk from the start node to the last stage (node ids), or {} at a dead end.
std::vector<int> random_walk(const PathGraph& g, std::mt19937_64& rng) {
  std::vector<int> nodes{g.start()};
  while (g.nodes()[nodes.back()].stage < g.stages()) {
    const auto& next = g.successors(nodes.back());
    if (next.empty()) return {};
    nodes.push_back(next[std::uniform_int_distribution<std::size_t>(0, next.size() - 1)(rng)]);
  }
  return nodes;
}

bool has_arc(const PathGraph& g, int from, int to) {
  for (const int n : g.successors(from))
    if (n == to) return true;
  return false;
}

class HillClimb : public Solver {
 public:
  explicit HillClimb(HillClimbOptions o) : o_(o) {}
  std::string name() const override { return "hill_climb"; }
  bool supports(const Problem& p) const override {
    return p.has_space(DecisionSpace::GraphPath) && dynamic_cast<const PathProblem*>(&p);
  }
  SolveSummary solve(Problem& p, const SolveOptions& o) override {
    SolveContext ctx(p, o);  // starts the clock; holds the incumbent and the anytime curve
    if (!supports(p)) return ctx.finish(SolveStatus::Unsupported, "hill_climb needs a graph-path problem");
    const PathGraph& g = dynamic_cast<const PathProblem&>(p).graph();
    std::mt19937_64 rng(o.seed);
    auto score = [&](const std::vector<int>& nodes) {  // the only way a path gets a value
      Solution s;
      s.depths_m = g.depths_of(nodes);
      const double v = p.objective().evaluate(s);  // counted against the evaluation budget
      ctx.offer(s, v);
      return v;
    };
    for (int r = 0; r < o_.restarts && !ctx.out_of_budget(); ++r) {
      std::vector<int> path = random_walk(g, rng);
      if (path.empty()) continue;
      double value = score(path);
      for (bool improved = true; improved && !ctx.out_of_budget();) {
        improved = false;
        for (std::size_t k = 1; k < path.size() && !ctx.out_of_budget(); ++k)
          for (const int n : g.stage_nodes(g.nodes()[path[k]].stage)) {
            if (n == path[k] || !has_arc(g, path[k - 1], n) || (k + 1 < path.size() && !has_arc(g, n, path[k + 1])))
              continue;
            std::vector<int> moved = path;
            moved[k] = n;
            const double v = score(moved);
            if (ctx.better(v, value)) path = moved, value = v, improved = true;
            if (ctx.out_of_budget()) break;
          }
      }
    }
    if (!ctx.has_incumbent()) return ctx.finish(SolveStatus::Timeout, "no path within the budget");
    return ctx.finish(ctx.out_of_budget() ? SolveStatus::Timeout : SolveStatus::Feasible);
  }

 private:
  HillClimbOptions o_;
};

}  // namespace

// Declared and added in solvers/registry.cpp: SolverInfo hill_climb_info(); r.add(solvers::hill_climb_info());
SolverInfo hill_climb_info() {
  SolverInfo info{"hill_climb", "first-improvement hill climbing over the path graph with random restarts",
                  {DecisionSpace::GraphPath}, hill_climb_params().specs(),
                  [](const Params& p) { return std::make_unique<HillClimb>(hill_climb_params().read(p)); }};
  info.stochastic = true;  // the random starts depend on SolveOptions::seed
  return info;
}

}  // namespace areabench::solvers
