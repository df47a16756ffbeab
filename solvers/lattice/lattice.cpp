// Local search on the lattice of an IntegerReal problem (the yoyo problem's (p, gamma) grid,
// refined by `refine`): from the default point (the yoyo problem: the empirical (20, 0.5)) or
// --init snapped to the nearest lattice node, move to the best of the up to 3^d - 1 neighbours
// (index +-1 in any subset of the variables) while it improves (steepest descent/ascent by the
// objective's sense). restarts=k adds k random lattice starts (seeded); the incumbent is the best
// point seen. Every point is scored once by the shared objective. Status feasible (a local
// optimum of a noisy estimate), timeout when the budget stops the search.
#include <cmath>
#include <random>

#include "areabench/registry.hpp"
#include "areabench/solvers/param_solver.hpp"

namespace areabench::solvers {
namespace {

struct LatticeConfig {
  int refine = 1;
  int restarts = 0;
};

const ParamSet<LatticeConfig>& lattice_params() {
  static const ParamSet<LatticeConfig> ps = [] {
    ParamSet<LatticeConfig> s("lattice");
    s.add("refine", &LatticeConfig::refine, "lattice = the problem's grid with refine-1 values inserted between neighbours")
        .range(1, 100);
    s.add("restarts", &LatticeConfig::restarts, "extra random lattice starts (seeded by --seed)").range(0, 10000);
    return s;
  }();
  return ps;
}

class Lattice : public Solver {
 public:
  explicit Lattice(const LatticeConfig& c) : refine_(c.refine), restarts_(c.restarts) {}
  std::string name() const override { return "lattice"; }
  bool supports(const Problem& p) const override { return as_param_problem(p) != nullptr; }

  SolveSummary solve(Problem& p, const SolveOptions& o) override {
    ParamProblem* pp = as_param_problem(p);
    SolveContext ctx(p, o);
    if (!pp) return ctx.finish(SolveStatus::Unsupported, "lattice needs an IntegerReal (parameter) problem");
    ParamEvaluator eval(ctx, *pp);
    try {
      std::vector<std::vector<double>> axes;
      for (const auto& v : pp->variables()) axes.push_back(refined_grid(v, static_cast<int>(refine_)));
      const size_t d = axes.size();
      auto point = [&](const std::vector<int>& i) {
        std::vector<double> x(d);
        for (size_t k = 0; k < d; ++k) x[k] = axes[k][i[k]];
        return x;
      };
      auto nearest = [&](const std::vector<double>& x) {
        std::vector<int> i(d, 0);
        for (size_t k = 0; k < d; ++k)
          for (size_t j = 1; j < axes[k].size(); ++j)
            if (std::abs(axes[k][j] - x[k]) < std::abs(axes[k][i[k]] - x[k])) i[k] = static_cast<int>(j);
        return i;
      };
      std::vector<std::vector<int>> starts;
      starts.push_back(nearest(o.initial.params.empty() ? pp->default_point() : o.initial.params));
      std::mt19937_64 rng(o.seed);
      for (int r = 0; r < restarts_; ++r) {
        std::vector<int> i(d);
        for (size_t k = 0; k < d; ++k) i[k] = std::uniform_int_distribution<int>(0, static_cast<int>(axes[k].size()) - 1)(rng);
        starts.push_back(i);
      }
      bool timed_out = false;
      long long moves = 0;
      for (const auto& s0 : starts) {
        std::vector<int> cur = s0;
        if (ctx.out_of_budget()) { timed_out = true; break; }
        double fcur = eval(point(cur));
        for (;;) {
          std::vector<int> best = cur;
          double fbest = fcur;
          // Offsets in {-1, 0, 1}^d except all zero.
          long long combos = 1;
          for (size_t k = 0; k < d; ++k) combos *= 3;
          for (long long c = 0; c < combos; ++c) {
            std::vector<int> n = cur;
            long long code = c;
            bool moved = false, inside = true;
            for (size_t k = 0; k < d; ++k) {
              const int off = static_cast<int>(code % 3) - 1;
              code /= 3;
              n[k] += off;
              moved |= off != 0;
              inside &= n[k] >= 0 && n[k] < static_cast<int>(axes[k].size());
            }
            if (!moved || !inside) continue;
            if (ctx.out_of_budget()) { timed_out = true; break; }
            const double fn = eval(point(n));
            if (ctx.better(fn, fbest)) { fbest = fn; best = n; }
          }
          if (timed_out || best == cur) break;
          cur = best;
          fcur = fbest;
          ++moves;
        }
        if (timed_out) break;
      }
      SolveSummary s = ctx.finish(timed_out ? SolveStatus::Timeout : SolveStatus::Feasible,
                                  std::to_string(starts.size()) + " start(s), " + std::to_string(moves) + " move(s), " +
                                      std::to_string(eval.distinct()) + " lattice points scored" +
                                      (timed_out ? " (budget exhausted)" : ""));
      eval.write_stats(s.stats);
      s.stats["moves"] = static_cast<double>(moves);
      return s;
    } catch (const std::exception& e) {
      return ctx.finish(SolveStatus::Error, e.what());
    }
  }

 private:
  int refine_, restarts_;
};

}  // namespace

SolverInfo lattice_info() {
  return {"lattice",
          "local search (steepest descent) on the parameter lattice of an IntegerReal problem, from the default point",
          {DecisionSpace::IntegerReal},
          lattice_params().specs(),
          [](const Params& p) { return std::make_unique<Lattice>(lattice_params().read(p)); }};
}

}  // namespace areabench::solvers
