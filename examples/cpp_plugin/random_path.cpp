// random_path: a solver built out of tree against the installed areabench (solvers/README.md).
// It walks the path graph from the start, taking a uniformly random successor at every stage,
// scores each complete path with the problem's objective and keeps the best, until `paths`
// paths are drawn or the budget (time, evaluations) runs out: the baseline every solver beats.
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "areabench/graph.hpp"
#include "areabench/params.hpp"
#include "areabench/plugin.hpp"
#include "areabench/registry.hpp"
#include "areabench/solver.hpp"

namespace {
using namespace areabench;

struct RandomPathOptions {
  long long paths = 100000;  // random paths drawn at most
};

const ParamSet<RandomPathOptions>& random_path_params() {
  static const ParamSet<RandomPathOptions> ps = [] {
    ParamSet<RandomPathOptions> s("random_path");
    s.add("paths", &RandomPathOptions::paths, "random paths drawn at most (the budget may stop it first)").range(1, 1e9);
    return s;
  }();
  return ps;
}

class RandomPath : public Solver {
 public:
  explicit RandomPath(RandomPathOptions o) : o_(o) {}
  std::string name() const override { return "random_path"; }
  bool supports(const Problem& p) const override {
    return p.has_space(DecisionSpace::GraphPath) && dynamic_cast<const PathProblem*>(&p) != nullptr;
  }
  SolveSummary solve(Problem& p, const SolveOptions& o) override {
    SolveContext ctx(p, o);  // the budget, the incumbent, the anytime curve
    if (!supports(p)) return ctx.finish(SolveStatus::Unsupported, "random_path needs a graph-path problem");
    const PathGraph& g = dynamic_cast<PathProblem&>(p).graph();
    std::mt19937_64 rng(o.seed);
    for (long long i = 0; i < o_.paths && !ctx.out_of_budget(); ++i) {
      std::vector<int> nodes{g.start()};
      while (nodes.back() != g.end() && !g.successors(nodes.back()).empty()) {
        const auto& next = g.successors(nodes.back());
        nodes.push_back(next[std::uniform_int_distribution<std::size_t>(0, next.size() - 1)(rng)]);
      }
      if (nodes.back() != g.end()) continue;  // a dead end before the last stage: draw again
      nodes.pop_back();                        // the artificial end node
      Solution s;
      s.depths_m = g.depths_of(nodes);
      ctx.offer(s, p.objective().evaluate(s));  // scored by the problem only, counted there
    }
    if (!ctx.has_incumbent()) return ctx.finish(SolveStatus::Timeout, "no complete path drawn within the budget");
    return ctx.finish(ctx.out_of_budget() ? SolveStatus::Timeout : SolveStatus::Feasible);
  }

 private:
  RandomPathOptions o_;
};

void register_solvers(std::vector<SolverInfo>& out) {
  SolverInfo info{"random_path", "random graph paths within the budget, keeping the best (example plugin)",
                  {DecisionSpace::GraphPath}, random_path_params().specs(),
                  [](const Params& p) { return std::make_unique<RandomPath>(random_path_params().read(p)); }};
  info.stochastic = true;  // results depend on the seed
  out.push_back(std::move(info));
}
}  // namespace

AREABENCH_SOLVER_PLUGIN("random_path example", register_solvers)
