#include "areabench/solvers/baselines.hpp"

#include <cmath>
#include <limits>

#include "areabench/registry.hpp"
#include "areabench/solvers/path_solver.hpp"

namespace areabench::solvers {

namespace {
// Successors of `node` other than the end node.
std::vector<int> stage_successors(const PathGraph& g, int node) {
  std::vector<int> s;
  for (int v : g.successors(node))
    if (v != g.end()) s.push_back(v);
  return s;
}
}  // namespace

std::vector<double> yoyo_path(const PathGraph& g) {
  std::vector<int> ids{g.start()};
  bool down = true;
  for (int k = 0; k < g.stages(); ++k) {
    const auto succ = stage_successors(g, ids.back());
    const double z = g.nodes()[ids.back()].depth_m;
    int deepest = succ.front(), shallowest = succ.front();
    for (int v : succ) {
      if (g.nodes()[v].depth_m > g.nodes()[deepest].depth_m) deepest = v;
      if (g.nodes()[v].depth_m < g.nodes()[shallowest].depth_m) shallowest = v;
    }
    if (down && !(g.nodes()[deepest].depth_m > z + 1e-9)) down = false;
    else if (!down && !(g.nodes()[shallowest].depth_m < z - 1e-9)) down = true;
    ids.push_back(down ? deepest : shallowest);
  }
  return g.depths_of(ids);
}

std::vector<double> predetermined_path(const PathGraph& g, const Instance& inst) {
  const auto& lv = g.levels_m();
  int target = 0;
  double best = -1;
  for (int j = 0; j < static_cast<int>(lv.size()); ++j) {
    double s = 0;
    int n = 0;
    for (int k = 0; k <= g.stages(); ++k)
      for (int i = 0; i < 8; ++i) {  // 8 samples per stage along the section
        const double r = std::min(inst.section.max_range_m, (k + i / 8.0) * g.stage_spacing());
        const double sig = inst.svp.sigma_m_s.at(r, lv[j]);
        s += sig * sig;
        ++n;
      }
    if (s / n > best) best = s / n, target = j;
  }
  std::vector<int> ids{g.start()};
  for (int k = 0; k < g.stages(); ++k) {
    const auto succ = stage_successors(g, ids.back());
    int pick = succ.front();
    for (int v : succ)
      if (std::abs(g.nodes()[v].level - target) < std::abs(g.nodes()[pick].level - target)) pick = v;
    ids.push_back(pick);
  }
  return g.depths_of(ids);
}

namespace {

template <class MakePath>
class Baseline : public Solver {
 public:
  Baseline(std::string name, MakePath mk) : name_(std::move(name)), make_(std::move(mk)) {}
  std::string name() const override { return name_; }
  bool supports(const Problem& p) const override { return as_path_problem(p) != nullptr; }
  SolveSummary solve(Problem& p, const SolveOptions& o) override {
    PathProblem* pp = as_path_problem(p);
    if (!pp) return unsupported(p, o, name_ + " needs a graph-path problem");
    return guarded(p, o, [&](SolveContext& ctx) {
      offer_path(ctx, make_(*pp));
      return ctx.finish(SolveStatus::Feasible, "baseline path (no search)");
    });
  }

 private:
  std::string name_;
  MakePath make_;
};

template <class F>
std::unique_ptr<Solver> make_baseline(std::string name, F f) {
  return std::make_unique<Baseline<F>>(std::move(name), std::move(f));
}

}  // namespace

SolverInfo yoyo_info() {
  return {"yoyo", "non-adaptive yoyo baseline: bounce between UB and LB at the largest graph pitch (Ch. 9)",
          {DecisionSpace::GraphPath},
          {},
          [](const Params&) {
            return make_baseline("yoyo", [](const PathProblem& p) { return yoyo_path(p.graph()); });
          }};
}

SolverInfo predetermined_info() {
  return {"predetermined", "empirical baseline: stay at the depth of largest prior error (Ch. 9)",
          {DecisionSpace::GraphPath},
          {},
          [](const Params&) {
            return make_baseline("predetermined",
                                 [](const PathProblem& p) { return predetermined_path(p.graph(), p.instance()); });
          }};
}

}  // namespace areabench::solvers
