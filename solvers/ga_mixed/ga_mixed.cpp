// pagmo2's sga on an IntegerReal problem (the yoyo problem: gamma real, p integer). pagmo takes
// the last get_nix() components of a chromosome as integers, so the chromosome is the real
// variables first, then the integer ones; bounds are the problem's search bounds. The population
// starts with the default point (the yoyo problem: the empirical (20, 0.5)) or --init, the rest
// uniform random. Every distinct point is scored once by the shared objective (a memo), so the
// evaluation count is the number of distinct points. Deterministic for a given seed (pagmo's
// population and sga seeded from it; serial evolution).
#include <algorithm>
#include <limits>
#include <stdexcept>
#include <pagmo/algorithms/sga.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>

#include "areabench/solvers/ga_mixed.hpp"
#include "areabench/solvers/param_solver.hpp"

namespace areabench::solvers {
namespace {

struct GaState {
  SolveContext* ctx = nullptr;
  ParamEvaluator* eval = nullptr;
  const ParamProblem* pp = nullptr;
  std::vector<int> order;  // chromosome position -> variable index
  double sign = 1;         // pagmo minimizes sign * value
  bool stop = false;

  std::vector<double> decode(const pagmo::vector_double& x) const {
    std::vector<double> p(order.size());
    for (size_t k = 0; k < order.size(); ++k) p[order[k]] = x[k];
    return snap_params(*pp, p);
  }
  double fitness(const pagmo::vector_double& x) {
    if (stop || ctx->out_of_budget()) {
      stop = true;
      return std::numeric_limits<double>::max();
    }
    return sign * (*eval)(decode(x));
  }
};

struct Udp {
  GaState* st = nullptr;
  pagmo::vector_double lo, hi;
  pagmo::vector_double::size_type nix = 0;
  pagmo::vector_double fitness(const pagmo::vector_double& x) const { return {st->fitness(x)}; }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const { return {lo, hi}; }
  pagmo::vector_double::size_type get_nix() const { return nix; }
  std::string get_name() const { return "areabench IntegerReal parameters"; }
};

class GaMixed : public Solver {
 public:
  explicit GaMixed(const GaMixedConfig& c)
      : pop_(c.pop), gens_(c.gens), cr_(c.cr), m_(c.m), param_m_(c.param_m), crossover_(c.crossover), mutation_(c.mutation) {}
  std::string name() const override { return "ga_mixed"; }
  bool supports(const Problem& p) const override { return as_param_problem(p) != nullptr; }

  SolveSummary solve(Problem& p, const SolveOptions& o) override {
    ParamProblem* pp = as_param_problem(p);
    SolveContext ctx(p, o);
    if (!pp) return ctx.finish(SolveStatus::Unsupported, "ga_mixed needs an IntegerReal (parameter) problem");
    ParamEvaluator eval(ctx, *pp);
    try {
      const auto& vars = pp->variables();
      GaState st;
      st.ctx = &ctx;
      st.eval = &eval;
      st.pp = pp;
      st.sign = p.objective().sense() == Sense::Maximize ? -1.0 : 1.0;
      Udp udp;
      udp.st = &st;
      for (int pass = 0; pass < 2; ++pass)  // reals first, integers last (pagmo's convention)
        for (size_t i = 0; i < vars.size(); ++i)
          if (vars[i].integer == (pass == 1)) {
            st.order.push_back(static_cast<int>(i));
            udp.lo.push_back(vars[i].lower);
            udp.hi.push_back(vars[i].upper);
            udp.nix += pass == 1;
          }
      pagmo::problem prob(udp);
      const auto seed32 = static_cast<unsigned>(o.seed ^ (o.seed >> 32));
      pagmo::population pop(prob, 0u, seed32);
      const std::vector<double> x0 = snap_params(*pp, o.initial.params.empty() ? pp->default_point() : o.initial.params);
      pagmo::vector_double c0;
      for (int i : st.order) c0.push_back(x0[i]);
      pop.push_back(c0);
      while (static_cast<int>(pop.size()) < pop_ && !st.stop) pop.push_back(pop.random_decision_vector());
      pagmo::sga algo(1u, cr_, 1.0, m_, param_m_, 2u, crossover_, mutation_, "tournament", seed32);
      int gens_run = 0;
      for (; gens_run < gens_ && !st.stop && !ctx.out_of_budget(); ++gens_run) pop = algo.evolve(pop);
      const bool timed_out = st.stop || (gens_run < gens_ && ctx.out_of_budget());
      SolveSummary s = ctx.finish(timed_out ? SolveStatus::Timeout : SolveStatus::Feasible,
                                  "sga: " + std::to_string(gens_run) + " of " + std::to_string(gens_) +
                                      " generations, population " + std::to_string(pop_) + ", " +
                                      std::to_string(eval.distinct()) + " distinct points" +
                                      (timed_out ? " (budget exhausted)" : ""));
      eval.write_stats(s.stats);
      s.stats["generations"] = static_cast<double>(gens_run);
      s.stats["memo_hits"] = static_cast<double>(eval.memo_hits());
      return s;
    } catch (const std::exception& e) {
      return ctx.finish(SolveStatus::Error, e.what());
    }
  }

 private:
  int pop_, gens_;
  double cr_, m_, param_m_;
  std::string crossover_, mutation_;
};

}  // namespace

std::unique_ptr<Solver> make_ga_mixed(const GaMixedConfig& c) {
  try {
    pagmo::sga(1u, c.cr, 1.0, c.m, c.param_m, 2u, c.crossover, c.mutation, "tournament", 1u);
  } catch (const std::exception& e) {
    throw std::invalid_argument(std::string("ga_mixed: pagmo sga refuses the settings: ") + e.what());
  }
  return std::make_unique<GaMixed>(c);
}

}  // namespace areabench::solvers
