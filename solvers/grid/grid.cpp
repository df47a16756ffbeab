// Exhaustive search over the grid of an IntegerReal problem (the yoyo problem: the instance's
// yoyo.grid, thesis Ch. 7.2: "about 4 promising p values and about 4 promising gamma values");
// refine=k inserts k-1 values between neighbouring grid values (integers rounded) for a finer
// lattice. Every grid value is written to stats as "f(p=..,gamma=..)" and "se(p=..,gamma=..)", so
// the report can draw f over the grid. Status feasible (the optimum of the grid, not of the
// continuous space; the objective is an estimate with a standard error), timeout when the budget
// stops the sweep.
#include "areabench/registry.hpp"
#include "areabench/solvers/param_solver.hpp"

namespace areabench::solvers {
namespace {

struct GridConfig {
  int refine = 1;
};

const ParamSet<GridConfig>& grid_params() {
  static const ParamSet<GridConfig> ps = [] {
    ParamSet<GridConfig> s("grid");
    s.add("refine", &GridConfig::refine, "insert refine-1 values between neighbouring grid values (1: the grid as given)")
        .range(1, 100);
    return s;
  }();
  return ps;
}

class Grid : public Solver {
 public:
  explicit Grid(const GridConfig& c) : refine_(c.refine) {}
  std::string name() const override { return "grid"; }
  bool supports(const Problem& p) const override { return as_param_problem(p) != nullptr; }

  SolveSummary solve(Problem& p, const SolveOptions& o) override {
    ParamProblem* pp = as_param_problem(p);
    if (!pp) {
      SolveContext ctx(p, o);
      return ctx.finish(SolveStatus::Unsupported, "grid needs an IntegerReal (parameter) problem");
    }
    SolveContext ctx(p, o);
    ParamEvaluator eval(ctx, *pp);
    try {
      std::vector<std::vector<double>> axes;
      long long total = 1;
      for (const auto& v : pp->variables()) {
        axes.push_back(refined_grid(v, static_cast<int>(refine_)));
        total *= static_cast<long long>(axes.back().size());
      }
      bool timed_out = false;
      std::vector<size_t> idx(axes.size(), 0);
      for (long long n = 0; n < total; ++n) {
        if (ctx.out_of_budget()) {
          timed_out = true;
          break;
        }
        std::vector<double> x(axes.size());
        for (size_t i = 0; i < axes.size(); ++i) x[i] = axes[i][idx[i]];
        eval(x);
        for (size_t i = axes.size(); i-- > 0;) {  // odometer, last variable fastest
          if (++idx[i] < axes[i].size()) break;
          idx[i] = 0;
        }
      }
      SolveSummary s = ctx.finish(timed_out ? SolveStatus::Timeout : SolveStatus::Feasible,
                                  "best of " + std::to_string(eval.distinct()) + " of " + std::to_string(total) +
                                      " grid points" + (timed_out ? " (budget exhausted)" : ""));
      eval.write_stats(s.stats);
      s.stats["grid_points"] = static_cast<double>(total);
      return s;
    } catch (const std::exception& e) {
      SolveSummary s = ctx.finish(SolveStatus::Error, e.what());
      return s;
    }
  }

 private:
  int refine_;
};

}  // namespace

SolverInfo grid_info() {
  return {"grid",
          "exhaustive search over the problem's parameter grid (yoyo: the instance's yoyo.grid), optionally refined",
          {DecisionSpace::IntegerReal},
          grid_params().specs(),
          [](const Params& p) { return std::make_unique<Grid>(grid_params().read(p)); }};
}

}  // namespace areabench::solvers
