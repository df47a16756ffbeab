// NLopt on the real variables of an IntegerReal problem (the yoyo problem: gamma), the integer
// ones (p) either enumerated over the problem's grid (integers=enumerate, refined by `refine`:
// one NLopt run per value) or relaxed (integers=relax: every variable goes to NLopt and integers
// are rounded before scoring). The objective of the yoyo problem is piecewise constant in gamma
// for a fixed set of truths (a threshold changes the track only when it crosses a gradient
// estimate), so derivative-free algorithms are the fit: default GN_DIRECT_L (global, on the
// bounds); any NLopt algorithm name without derivatives works (LN_SBPLX, LN_COBYLA, GN_CRS2_LM..).
// Every point is scored once by the shared objective (a memo: points that round alike are free).
// Deterministic for a given seed (nlopt::srand) and budget.
#include <nlopt.hpp>

#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

#include "areabench/solvers/nlopt_gamma.hpp"
#include "areabench/solvers/param_solver.hpp"

namespace areabench::solvers {
namespace {

struct Run {
  SolveContext* ctx = nullptr;
  ParamEvaluator* eval = nullptr;
  const ParamProblem* pp = nullptr;
  std::vector<double> fixed;        // the full point; free variables overwritten from x
  std::vector<int> free_vars;       // indices of the variables NLopt moves
  double sign = 1;                  // NLopt minimizes sign * value
  bool stop = false;
  std::optional<std::string> error;
};

double callback(unsigned n, const double* x, double* grad, void* data) {
  auto* r = static_cast<Run*>(data);
  if (grad) for (unsigned i = 0; i < n; ++i) grad[i] = 0;
  try {
    if (r->ctx->out_of_budget()) {
      r->stop = true;
      throw nlopt::forced_stop();
    }
    std::vector<double> p = r->fixed;
    for (unsigned i = 0; i < n; ++i) p[r->free_vars[i]] = x[i];
    p = snap_params(*r->pp, p);
    return r->sign * (*r->eval)(p);
  } catch (const nlopt::forced_stop&) {
    throw;
  } catch (const std::exception& e) {
    r->error = e.what();
    throw nlopt::forced_stop();
  }
}

class NloptGamma : public Solver {
 public:
  explicit NloptGamma(const NloptGammaConfig& c)
      : algorithm_(c.algorithm), integers_(c.integers), maxeval_(c.maxeval), refine_(c.refine), xtol_(c.xtol) {}
  std::string name() const override { return "nlopt_gamma"; }
  bool supports(const Problem& p) const override { return as_param_problem(p) != nullptr; }

  SolveSummary solve(Problem& p, const SolveOptions& o) override {
    ParamProblem* pp = as_param_problem(p);
    SolveContext ctx(p, o);
    if (!pp) return ctx.finish(SolveStatus::Unsupported, "nlopt_gamma needs an IntegerReal (parameter) problem");
    ParamEvaluator eval(ctx, *pp);
    try {
      const auto& vars = pp->variables();
      const std::vector<double> x0 = snap_params(*pp, o.initial.params.empty() ? pp->default_point() : o.initial.params);
      // Which variables NLopt moves, and the enumerated combinations of the others.
      std::vector<int> free_vars, enum_vars;
      for (size_t i = 0; i < vars.size(); ++i)
        (integers_ == "relax" || !vars[i].integer ? free_vars : enum_vars).push_back(static_cast<int>(i));
      std::vector<std::vector<double>> combos{x0};
      for (int i : enum_vars) {
        std::vector<std::vector<double>> next;
        for (const auto& c : combos)
          for (double v : refined_grid(vars[i], static_cast<int>(refine_))) {
            auto c2 = c;
            c2[i] = v;
            next.push_back(c2);
          }
        combos = next;
      }
      nlopt::srand(o.seed);
      Run run;
      run.ctx = &ctx;
      run.eval = &eval;
      run.pp = pp;
      run.free_vars = free_vars;
      run.sign = p.objective().sense() == Sense::Maximize ? -1.0 : 1.0;
      long long runs = 0;
      for (const auto& c : combos) {
        if (run.stop || ctx.out_of_budget()) break;
        run.fixed = c;
        if (free_vars.empty()) {
          eval(c);
          continue;
        }
        const unsigned n = static_cast<unsigned>(free_vars.size());
        nlopt::opt opt(algorithm_.c_str(), n);
        std::vector<double> lo(n), hi(n), x(n);
        for (unsigned k = 0; k < n; ++k) {
          lo[k] = vars[free_vars[k]].lower;
          hi[k] = vars[free_vars[k]].upper;
          x[k] = std::clamp(c[free_vars[k]], lo[k], hi[k]);
        }
        opt.set_lower_bounds(lo);
        opt.set_upper_bounds(hi);
        opt.set_min_objective(callback, &run);
        opt.set_maxeval(maxeval_);
        if (xtol_ > 0) opt.set_xtol_abs(xtol_);
        double f = 0;
        try {
          opt.optimize(x, f);
        } catch (const nlopt::forced_stop&) {
        } catch (const nlopt::roundoff_limited&) {
        }
        ++runs;
        if (run.error) throw std::runtime_error(*run.error);
      }
      const bool timed_out = run.stop || (ctx.out_of_budget() && runs < static_cast<long long>(combos.size()));
      SolveSummary s = ctx.finish(timed_out ? SolveStatus::Timeout : SolveStatus::Feasible,
                                  algorithm_ + ": " + std::to_string(runs) + " run(s) (integers " + integers_ + "), " +
                                      std::to_string(eval.distinct()) + " distinct points scored" +
                                      (timed_out ? " (budget exhausted)" : ""));
      eval.write_stats(s.stats);
      s.stats["nlopt_runs"] = static_cast<double>(runs);
      s.stats["memo_hits"] = static_cast<double>(eval.memo_hits());
      return s;
    } catch (const std::exception& e) {
      return ctx.finish(SolveStatus::Error, e.what());
    }
  }

 private:
  std::string algorithm_, integers_;
  int maxeval_, refine_;
  double xtol_;
};

}  // namespace

std::unique_ptr<Solver> make_nlopt_gamma(const NloptGammaConfig& c) {
  // The checks that need NLopt itself, with the text of a ParamSet check.
  try {
    nlopt::opt probe(c.algorithm.c_str(), 1);
  } catch (const std::exception&) {
    throw std::invalid_argument("nlopt_gamma: unknown NLopt algorithm '" + c.algorithm +
                                "' (e.g. GN_DIRECT_L, LN_SBPLX, LN_COBYLA)");
  }
  if (c.algorithm.rfind("LD_", 0) == 0 || c.algorithm.rfind("GD_", 0) == 0)
    throw std::invalid_argument("nlopt_gamma: '" + c.algorithm + "' needs derivatives; the objective is piecewise constant");
  return std::make_unique<NloptGamma>(c);
}

}  // namespace areabench::solvers
