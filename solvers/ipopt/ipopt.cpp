// Ipopt (3.11, interior point, MUMPS) on the continuous relaxation of the SVP-variance path.
//
// Variables z1..zN (z0 fixed); bounds UB <= zk <= min(LB, zb(rk) - clearance); linear
// inequalities for the pitch limit and the clearance at bathymetry vertices inside segments
// (areabench/solvers/continuous_path.hpp), with their constant Jacobian. The objective is the smooth
// surrogate of areabench/solvers/surrogate.hpp (the shared objective is piecewise constant in z), with
// its analytic gradient; the Hessian is Ipopt's limited-memory quasi-Newton approximation.
// Ipopt minimizes -f/f_start (scaled to about 1).
// Multistart, in this order: the warm start (if feasible), the yoyo and predetermined baselines
// (solvers/baselines), and the `lookback:n=1` path when that solver is registered. Each start and
// each Ipopt result (clamped onto the feasible set to remove Ipopt's bound relaxation) is scored
// by the shared objective, never by the surrogate; the best is returned. The surrogate value of
// the returned path is in stats["surrogate_value"] (objective units). Deterministic.
#include <coin/IpIpoptApplication.hpp>
#include <coin/IpTNLP.hpp>

#include <cmath>
#include <limits>

#include "areabench/solvers/baselines.hpp"
#include "areabench/solvers/continuous_path.hpp"
#include "areabench/solvers/ipopt.hpp"
#include "areabench/solvers/lookback.hpp"
#include "areabench/solvers/path_solver.hpp"
#include "areabench/solvers/surrogate.hpp"

namespace areabench::solvers {
namespace {

using Ipopt::Index;
using Ipopt::Number;

class PathNlp : public Ipopt::TNLP {
 public:
  PathNlp(const PathGeometry& geo, const SvpSurrogate& sur, std::vector<double> start, double scale,
          SolveContext& ctx)
      : geo_(geo), sur_(sur), start_(std::move(start)), scale_(scale), ctx_(ctx), best_(start_) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h, IndexStyleEnum& style) override {
    n = geo_.stages();
    m = static_cast<Index>(geo_.constraints().size());
    nnz_jac = 0;
    for (const auto& c : geo_.constraints()) nnz_jac += c.k > 0 ? 2 : 1;
    nnz_h = 0;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* xl, Number* xu, Index m, Number* gl, Number* gu) override {
    for (Index i = 0; i < n; ++i) {
      xl[i] = geo_.lower(i + 1);
      xu[i] = std::max(geo_.lower(i + 1), geo_.upper(i + 1));
    }
    for (Index j = 0; j < m; ++j) {
      const auto& c = geo_.constraints()[j];
      gl[j] = -2e19;
      gu[j] = c.b - (c.k == 0 ? c.a0 * geo_.z0() : 0.0);
    }
    return true;
  }
  bool get_starting_point(Index n, bool init_x, Number* x, bool, Number*, Number*, Index, bool, Number*) override {
    if (init_x)
      for (Index i = 0; i < n; ++i) x[i] = start_[i + 1];
    return true;
  }
  bool eval_f(Index n, const Number* x, bool, Number& f) override {
    f = -sur_.value(path(n, x)) / scale_;
    ++evals_;
    return std::isfinite(f);
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* g) override {
    std::vector<double> grad;
    sur_.value(path(n, x), &grad);
    for (Index i = 0; i < n; ++i) g[i] = -grad[i + 1] / scale_;
    return true;
  }
  bool eval_g(Index, const Number* x, bool, Index m, Number* g) override {
    for (Index j = 0; j < m; ++j) {
      const auto& c = geo_.constraints()[j];
      g[j] = (c.k > 0 ? c.a0 * x[c.k - 1] : 0.0) + c.a1 * x[c.k];
    }
    return true;
  }
  bool eval_jac_g(Index, const Number*, bool, Index m, Index, Index* row, Index* col, Number* val) override {
    Index e = 0;
    for (Index j = 0; j < m; ++j) {
      const auto& c = geo_.constraints()[j];
      if (c.k > 0) {
        if (val) val[e] = c.a0;
        else row[e] = j, col[e] = c.k - 1;
        ++e;
      }
      if (val) val[e] = c.a1;
      else row[e] = j, col[e] = c.k;
      ++e;
    }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number*, const Number*, Index,
                         const Number*, const Number*, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    status_ = status;
    best_ = path(n, x);
  }
  bool intermediate_callback(Ipopt::AlgorithmMode, Index iter, Number, Number, Number, Number, Number, Number,
                             Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    iterations_ = iter;
    return !ctx_.out_of_budget();  // false stops Ipopt (time or evaluation budget spent)
  }

  const std::vector<double>& result() const { return best_; }
  Ipopt::SolverReturn status() const { return status_; }
  Index iterations() const { return iterations_; }
  long long surrogate_evaluations() const { return evals_; }

 private:
  std::vector<double> path(Index n, const Number* x) const {
    std::vector<double> z(n + 1);
    z[0] = geo_.z0();
    for (Index i = 0; i < n; ++i) z[i + 1] = x[i];
    return z;
  }
  const PathGeometry& geo_;
  const SvpSurrogate& sur_;
  std::vector<double> start_;
  double scale_;
  SolveContext& ctx_;
  std::vector<double> best_;
  Ipopt::SolverReturn status_ = Ipopt::INTERNAL_ERROR;
  Index iterations_ = 0;
  long long evals_ = 0;
};

class IpoptSolver : public Solver {
 public:
  explicit IpoptSolver(const IpoptOptions& o)
      : max_iter_(o.max_iter), groups_(o.groups), tol_(o.tol), lookback_(o.lookback) {}
  std::string name() const override { return "ipopt"; }
  // The surrogate models the SVP-variance objective only.
  bool supports(const Problem& p) const override {
    const PathProblem* pp = as_path_problem(p, DecisionSpace::ContinuousDepths);
    // objective() is non-const only because evaluate() counts; name() does not change it.
    return pp && const_cast<PathProblem*>(pp)->objective().name() == "svp_variance";
  }

  SolveSummary solve(Problem& p, const SolveOptions& o) override {
    if (!supports(p))
      return unsupported(p, o, "ipopt needs a continuous-depth path problem with the svp_variance objective");
    PathProblem* pp = as_path_problem(p, DecisionSpace::ContinuousDepths);
    return guarded(p, o, [&](SolveContext& ctx) {
      const PathGraph& g = pp->graph();
      const PathGeometry geo(pp->instance());
      const SvpSurrogate sur(pp->instance(), static_cast<int>(groups_));
      // Starts.
      std::vector<std::pair<std::string, std::vector<double>>> starts;
      std::string lookback_note;
      if (geo.feasible(o.initial.depths_m)) starts.emplace_back("initial", o.initial.depths_m);
      starts.emplace_back("yoyo", yoyo_path(g));
      starts.emplace_back("predetermined", predetermined_path(g, pp->instance()));
      if (lookback_ && !ctx.out_of_budget()) {
        // The 1-step look-back path, by the look-back path function itself (no registry lookup):
        // within this solve's budget, its evaluations counted here.
        LookbackOptions lo;
        lo.n = 1;
        std::string why;
        try {
          const LookbackResult lb = lookback_path(ctx, *pp, lo);
          if (lb.complete && geo.feasible(lb.depths_m, &why)) starts.emplace_back("lookback:n=1", lb.depths_m);
          else lookback_note = "; lookback:n=1 start unavailable (" + (lb.complete ? why : std::string("budget exhausted")) + ")";
        } catch (const std::exception& e) {
          lookback_note = std::string("; lookback:n=1 start unavailable (") + e.what() + ")";
        }
      }
      Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
      app->Options()->SetIntegerValue("print_level", 0);
      app->Options()->SetStringValue("sb", "yes");
      app->Options()->SetStringValue("hessian_approximation", "limited-memory");
      app->Options()->SetIntegerValue("max_iter", static_cast<Index>(max_iter_));
      app->Options()->SetNumericValue("tol", tol_);
      if (app->Initialize() != Ipopt::Solve_Succeeded) return ctx.finish(SolveStatus::Error, "Ipopt failed to initialize");

      long long iterations = 0, sur_evals = 0, improved = 0, runs = 0;
      std::string best_from;
      for (const auto& [label, z0] : starts) {
        if (ctx.out_of_budget()) break;
        Solution s0;
        s0.depths_m = z0;
        const double v0 = p.objective().evaluate(s0);
        if (ctx.offer(s0, v0)) best_from = label;
        if (ctx.out_of_budget()) break;
        const double scale = std::max(std::abs(sur.value(z0)), 1e-12);
        Ipopt::SmartPtr<PathNlp> nlp = new PathNlp(geo, sur, z0, scale, ctx);
        app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(Ipopt::GetRawPtr(nlp)));
        ++runs;
        iterations += nlp->iterations();
        sur_evals += nlp->surrogate_evaluations();
        std::vector<double> z = nlp->result();
        geo.repair(z);
        if (!geo.feasible(z) || ctx.out_of_budget()) continue;
        Solution s;
        s.depths_m = z;
        const double v = p.objective().evaluate(s);
        if (ctx.better(v, v0)) ++improved;
        if (ctx.offer(s, v)) best_from = "ipopt from " + label;
      }
      const bool timed_out = ctx.out_of_budget();
      SolveSummary s = ctx.finish(timed_out ? SolveStatus::Timeout : SolveStatus::Feasible,
                                  std::to_string(runs) + " Ipopt runs from " + std::to_string(starts.size()) +
                                      " starts; best: " + (best_from.empty() ? "none" : best_from) + lookback_note);
      if (!s.solution.depths_m.empty()) s.stats["surrogate_value"] = sur.value(s.solution.depths_m);
      s.stats["surrogate_groups"] = sur.groups();
      s.stats["ipopt_iterations"] = static_cast<double>(iterations);
      s.stats["surrogate_evaluations"] = static_cast<double>(sur_evals);
      s.stats["starts"] = static_cast<double>(starts.size());
      s.stats["starts_improved"] = static_cast<double>(improved);
      s.stats["returned_ipopt_result"] = best_from.rfind("ipopt", 0) == 0 ? 1.0 : 0.0;
      return s;
    });
  }

 private:
  long long max_iter_, groups_;
  double tol_;
  bool lookback_;
};

}  // namespace

std::unique_ptr<Solver> make_ipopt(const IpoptOptions& o) { return std::make_unique<IpoptSolver>(o); }

}  // namespace areabench::solvers
