// NLopt on the continuous path: variables z1..zN (z0 fixed), any NLopt algorithm by name.
//
// The objective is the problem's shared objective of the continuous polyline as it is (the
// measurement model samples any polyline, Ch. 5.3.1), so it is piecewise constant in z (samples
// snap to OA nodes): gradient-free algorithms are the natural fit. Constraints (Ch. 5.2):
//   bounds      UB <= zk <= min(LB, zb(rk) - clearance)
//   inequality  |z_{k+1} - z_k| <= Δr·tan(θmax), and the clearance at bathymetry vertices inside a
//               segment, both linear (areabench/solvers/continuous_path.hpp).
// constraints=auto passes them as NLopt inequality constraints to the algorithms that accept
// them (GN_ISRES, GN_ORIG_DIRECT(_L), GN_AGS, LN_COBYLA, LD_MMA, LD_CCSAQ, LD_SLSQP, *AUGLAG*)
// and reparametrises for the others (GN_ESCH, GN_CRS2_LM, GN_DIRECT_L, ...): u ∈ [0,1]^N and
// z_k = lo_k + u_k (hi_k - lo_k) with [lo_k, hi_k] the feasible interval of z_k given z_{k-1},
// so every u is a feasible path. constraints=penalty instead scores v - P·violation with
// P = |v(x0)| per metre of violation. Gradient-based algorithms (LD_/GD_) get forward
// differences with step fd_step (m), N extra evaluations per gradient.
// Only feasible points are offered as incumbents; the returned Solution is the best continuous
// path (output=continuous), and stats["snapped_value"] is the shared objective of its nearest
// feasible graph path. refine=true runs LN_COBYLA from the best point after a global algorithm.
// Deterministic for a given seed (nlopt::srand) and evaluation budget; a time limit cuts the run
// at a machine-dependent point.
#include <nlopt.hpp>

#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

#include "areabench/solvers/baselines.hpp"
#include "areabench/solvers/continuous_path.hpp"
#include "areabench/solvers/nlopt.hpp"
#include "areabench/solvers/path_solver.hpp"

namespace areabench::solvers {
namespace {

enum class Mode { Inequality, Reparam, Penalty };

bool takes_constraints(const std::string& a) {
  for (const char* s : {"GN_ISRES", "GN_ORIG_DIRECT", "GN_ORIG_DIRECT_L", "GN_AGS", "LN_COBYLA", "LD_MMA", "LD_CCSAQ",
                        "LD_SLSQP", "LN_AUGLAG", "LD_AUGLAG", "AUGLAG"})
    if (a == s) return true;
  return false;
}
bool needs_gradient(const std::string& a) { return a.rfind("LD_", 0) == 0 || a.rfind("GD_", 0) == 0; }
bool needs_local(const std::string& a) { return a.find("AUGLAG") != std::string::npos || a.find("MLSL") != std::string::npos; }

struct Run {
  SolveContext* ctx = nullptr;
  const PathGeometry* geo = nullptr;
  Mode mode = Mode::Inequality;
  double sign = 1, penalty = 0, fd_step = 1;
  bool gradient = false;
  std::optional<std::string> error;  // an exception inside a callback, rethrown after optimize()
  long long infeasible = 0;

  std::vector<double> decode(const std::vector<double>& x) const {
    std::vector<double> z(x.size() + 1);
    z[0] = geo->z0();
    for (size_t k = 0; k < x.size(); ++k) {
      if (mode != Mode::Reparam) {
        z[k + 1] = x[k];
        continue;
      }
      double lo, hi;
      geo->next_interval(static_cast<int>(k), z[k], lo, hi);
      z[k + 1] = lo <= hi ? lo + std::clamp(x[k], 0.0, 1.0) * (hi - lo) : std::min(lo, hi);
    }
    return z;
  }
  std::vector<double> encode(const std::vector<double>& z) const {
    std::vector<double> x(z.begin() + 1, z.end());
    if (mode != Mode::Reparam) return x;
    for (size_t k = 0; k < x.size(); ++k) {
      double lo, hi;
      geo->next_interval(static_cast<int>(k), z[k], lo, hi);
      x[k] = hi > lo ? std::clamp((z[k + 1] - lo) / (hi - lo), 0.0, 1.0) : 0.5;
    }
    return x;
  }
  // sign·objective (penalised in penalty mode); offers feasible paths.
  double value(const std::vector<double>& x) {
    if (ctx->out_of_budget()) throw nlopt::forced_stop();
    Solution s;
    s.depths_m = decode(x);
    const double v = ctx->problem().objective().evaluate(s);
    const double viol = geo->violation(s.depths_m);
    if (viol <= 1e-7 && geo->feasible(s.depths_m)) {
      if (!ctx->has_incumbent() || ctx->better(v, ctx->best_value())) ctx->offer(s, v);
    } else {
      ++infeasible;
    }
    return sign * v - (mode == Mode::Penalty || mode == Mode::Reparam ? penalty * std::max(0.0, viol) : 0.0);
  }
  static double objective(const std::vector<double>& x, std::vector<double>& grad, void* data) {
    auto* r = static_cast<Run*>(data);
    try {
      const double f = r->value(x);
      if (!grad.empty()) {
        std::vector<double> xp = x;
        for (size_t i = 0; i < x.size(); ++i) {
          const double h = r->mode == Mode::Reparam ? 1e-2 : r->fd_step;
          xp[i] = x[i] + h;
          grad[i] = (r->value(xp) - f) / h;
          xp[i] = x[i];
        }
      }
      return f;
    } catch (const nlopt::forced_stop&) {
      throw;
    } catch (const std::exception& e) {
      r->error = e.what();
      throw nlopt::forced_stop();
    }
  }
};

struct ConstraintData {
  const LinearConstraint* c;
};
double linear_constraint(const std::vector<double>& x, std::vector<double>& grad, void* data) {
  const LinearConstraint& c = *static_cast<ConstraintData*>(data)->c;
  // Variable i holds z_{i+1}; z0 is the fixed start depth (folded into the right-hand side).
  if (!grad.empty()) {
    std::fill(grad.begin(), grad.end(), 0.0);
    if (c.k > 0) grad[c.k - 1] = c.a0;
    grad[c.k] = c.a1;
  }
  return (c.k > 0 ? c.a0 * x[c.k - 1] : 0.0) + c.a1 * x[c.k] - c.b;
}

class NloptSolver : public Solver {
 public:
  explicit NloptSolver(const NloptOptions& o)
      : algo_(o.algo), mode_(o.constraints), output_(o.output), maxeval_(o.maxeval), refine_maxeval_(o.refine_maxeval),
        refine_(o.refine), fd_step_(o.fd_step), pop_(o.population) {}
  std::string name() const override { return "nlopt"; }
  bool supports(const Problem& p) const override { return as_path_problem(p, DecisionSpace::ContinuousDepths) != nullptr; }

  SolveSummary solve(Problem& p, const SolveOptions& o) override {
    PathProblem* pp = as_path_problem(p, DecisionSpace::ContinuousDepths);
    if (!pp) return unsupported(p, o, "nlopt needs a path problem with continuous depths");
    return guarded(p, o, [&](SolveContext& ctx) {
      const PathGraph& g = pp->graph();
      const PathGeometry geo(pp->instance());
      const int N = geo.stages();
      Run run;
      run.ctx = &ctx;
      run.geo = &geo;
      run.sign = p.objective().sense() == Sense::Maximize ? 1.0 : -1.0;
      run.fd_step = fd_step_;
      run.mode = mode_ == "reparam" ? Mode::Reparam
                 : mode_ == "penalty" ? Mode::Penalty
                 : mode_ == "inequality" || takes_constraints(algo_) ? Mode::Inequality
                                                                    : Mode::Reparam;
      // Start: the warm start if it is feasible, else the yoyo graph path.
      std::vector<double> z0 = o.initial.depths_m;
      if (!geo.feasible(z0)) z0 = yoyo_path(g);
      nlopt::srand(o.seed);
      std::vector<double> x = run.encode(z0);
      const double f0 = run.value(x);
      run.penalty = std::max(std::abs(f0), 1e-12);  // per metre of violation
      std::string phase = "global";
      std::string result = run_phase(run, algo_, x, maxeval_, ctx);
      if (refine_ && algo_ != "LN_COBYLA" && !ctx.out_of_budget() && !run.error) {
        Run local = run;
        local.mode = Mode::Inequality;
        std::vector<double> xl = local.encode(ctx.best().depths_m);
        result += "; refine LN_COBYLA: " + run_phase(local, "LN_COBYLA", xl, refine_maxeval_, ctx);
        run.infeasible = local.infeasible;
        if (local.error) run.error = local.error;
      }
      if (run.error) return ctx.finish(SolveStatus::Error, "objective failed inside NLopt: " + *run.error);
      const bool timed_out = ctx.out_of_budget();
      // Snapped score: the nearest feasible graph path of the best continuous path.
      const Solution best = ctx.best();
      Solution snapped;
      snapped.depths_m = snap_to_graph(g, best.depths_m);
      // Skipped (stat absent) when the evaluation budget is spent: the budget is a hard cap.
      const auto& budget = o.budget;
      const bool can_snap = !snapped.depths_m.empty() &&
                            (budget.max_evaluations < 0 || ctx.evaluations() < budget.max_evaluations);
      const double snapped_value = can_snap ? p.objective().evaluate(snapped) : 0.0;
      SolveSummary s = ctx.finish(timed_out ? SolveStatus::Timeout : SolveStatus::Feasible,
                                  algo_ + " (" + (run.mode == Mode::Inequality ? "inequality constraints"
                                                  : run.mode == Mode::Reparam  ? "feasible reparametrisation"
                                                                               : "penalty") +
                                      "): " + result + "; returned the " + output_ + " path");
      s.stats["continuous_value"] = ctx.best_value();
      if (can_snap) s.stats["snapped_value"] = snapped_value;
      s.stats["returned_snapped"] = output_ == "snapped" ? 1.0 : 0.0;
      s.stats["infeasible_points"] = static_cast<double>(run.infeasible);
      s.stats["snap_max_shift_m"] = 0;
      for (int k = 0; k <= N && !snapped.depths_m.empty(); ++k)
        s.stats["snap_max_shift_m"] =
            std::max(s.stats["snap_max_shift_m"], std::abs(best.depths_m[k] - snapped.depths_m[k]));
      if (output_ == "snapped" && !snapped.depths_m.empty()) s.solution = snapped;
      return s;
    });
  }

 private:
  // Runs one NLopt algorithm from x within the remaining budget; returns a short result text.
  std::string run_phase(Run& run, const std::string& algo, std::vector<double>& x, long long maxeval,
                        SolveContext& ctx) const {
    const int n = static_cast<int>(x.size());
    nlopt::opt opt(algo.c_str(), static_cast<unsigned>(n));
    std::vector<double> lb(n), ub(n);
    for (int k = 0; k < n; ++k) {
      lb[k] = run.mode == Mode::Reparam ? 0.0 : run.geo->lower(k + 1);
      ub[k] = run.mode == Mode::Reparam ? 1.0 : std::max(run.geo->lower(k + 1), run.geo->upper(k + 1));
      x[k] = std::clamp(x[k], lb[k], ub[k]);
    }
    opt.set_lower_bounds(lb);
    opt.set_upper_bounds(ub);
    run.gradient = needs_gradient(algo);
    opt.set_max_objective(&Run::objective, &run);
    std::vector<ConstraintData> cd;
    cd.reserve(run.geo->constraints().size());
    if (run.mode == Mode::Inequality)
      for (const auto& c : run.geo->constraints()) {
        cd.push_back({&c});
        opt.add_inequality_constraint(&linear_constraint, &cd.back(), 1e-8);
      }
    if (needs_local(algo)) {
      nlopt::opt local(needs_gradient(algo) ? "LD_LBFGS" : "LN_BOBYQA", static_cast<unsigned>(n));
      local.set_xtol_abs(1e-3);
      opt.set_local_optimizer(local);
    }
    if (pop_ > 0) opt.set_population(static_cast<unsigned>(pop_));
    const auto& b = ctx.options().budget;
    long long cap = maxeval;
    if (b.max_evaluations >= 0) cap = std::min(cap, std::max(1LL, b.max_evaluations - ctx.evaluations()));
    if (run.gradient) cap = std::max(1LL, cap / (n + 1));
    opt.set_maxeval(static_cast<int>(std::min<long long>(cap, std::numeric_limits<int>::max())));
    if (std::isfinite(b.time_limit_s)) opt.set_maxtime(std::max(1e-3, b.time_limit_s - ctx.elapsed_s()));
    opt.set_xtol_abs(1e-4);  // m (or units of u in reparam mode)
    if (algo == "LN_COBYLA") {
      // Half a level spacing, but at most a quarter of each variable's box: an initial simplex
      // larger than the box (one graph level, a spacing wider than [UB, LB]) sends NLopt's COBYLA
      // into a loop in its trust-region step that never calls back, so no budget can stop it.
      const double step = run.mode == Mode::Reparam ? 0.1 : 0.5 * ctx.problem().instance().graph.level_spacing_m;
      std::vector<double> dx(n);
      bool any_free = false;
      for (int k = 0; k < n; ++k) {
        const double box = ub[k] - lb[k];
        any_free |= box > 1e-6;
        dx[k] = box > 1e-6 ? std::min(step, 0.25 * box) : 1e-3;
      }
      if (!any_free) return "skipped (every depth is fixed by its bounds)";
      opt.set_initial_step(dx);
    }
    double f = 0;
    std::string res;
    try {
      const nlopt::result r = opt.optimize(x, f);
      switch (r) {
        case nlopt::MAXEVAL_REACHED: res = "maxeval reached"; break;
        case nlopt::MAXTIME_REACHED: res = "time limit reached"; break;
        case nlopt::XTOL_REACHED: res = "xtol reached"; break;
        case nlopt::FTOL_REACHED: res = "ftol reached"; break;
        default: res = "converged (code " + std::to_string(static_cast<int>(r)) + ")";
      }
    } catch (const nlopt::forced_stop&) {
      res = "stopped (budget)";
    } catch (const nlopt::roundoff_limited&) {
      res = "roundoff limited";
    } catch (const std::runtime_error& e) {
      res = std::string("NLopt failure: ") + e.what();
    }
    return res + " after " + std::to_string(opt.get_numevals()) + " NLopt evaluations";
  }

  std::string algo_, mode_, output_;
  long long maxeval_, refine_maxeval_;
  bool refine_;
  double fd_step_;
  long long pop_;
};

}  // namespace

std::unique_ptr<Solver> make_nlopt(const NloptOptions& o) {
  // The checks that need NLopt itself, in the order (and with the text) of a ParamSet check.
  if (nlopt_algorithm_from_string(o.algo.c_str()) < 0)
    throw std::invalid_argument("nlopt: unknown algorithm '" + o.algo +
                                "' (NLopt names without the NLOPT_ prefix, e.g. GN_ISRES, GN_ESCH, GN_CRS2_LM, "
                                "GN_DIRECT_L, LN_COBYLA)");
  if (o.constraints == "inequality" && !takes_constraints(o.algo))
    throw std::invalid_argument("nlopt: " + o.algo +
                                " does not take nonlinear inequality constraints; use constraints=reparam or "
                                "constraints=penalty");
  return std::make_unique<NloptSolver>(o);
}

}  // namespace areabench::solvers
