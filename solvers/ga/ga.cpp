// Genetic algorithm on the graph path: pagmo2's sga on the integer encoding x_k = depth level of
// waypoint k (k = 1..N, levels 0..L-1; pagmo treats all N variables as integers via get_nix()).
//
// Feasibility by repair, not by penalty: a chromosome is mapped to the nearest feasible graph path
// (least squared depth distance, dynamic programming over the graph: see
// areabench/solvers/continuous_path.hpp), and its fitness is the shared objective of that path. With
// lamarck=true the repaired levels are written back into the population after every generation,
// so crossover and mutation work on feasible paths; with lamarck=false the repair is Baldwinian.
// Every distinct repaired path is evaluated once (a cache keyed by its node sequence), so the
// evaluation count is the number of distinct paths seen. Deterministic for a given seed: pagmo's
// population and sga are seeded from SolveOptions::seed, and the evolution is serial.
#include <cmath>
#include <limits>
#include <map>
#include <pagmo/algorithms/sga.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>

#include "areabench/solvers/baselines.hpp"
#include "areabench/solvers/continuous_path.hpp"
#include "areabench/solvers/ga.hpp"
#include "areabench/solvers/path_solver.hpp"

namespace areabench::solvers {
namespace {

// Shared between the solver and the (copied) pagmo problem.
struct GaState {
  SolveContext* ctx = nullptr;
  const PathGraph* g = nullptr;
  double sign = 1;  // +1 maximize, -1 minimize: pagmo minimizes -sign*value
  bool stop = false;
  long long cache_hits = 0, repaired = 0;
  std::map<std::vector<int>, double> cache;  // node sequence -> objective value

  std::vector<int> repair(const pagmo::vector_double& x) const {
    std::vector<double> t(x.size() + 1, g->start_depth());
    const auto& lv = g->levels_m();
    for (size_t k = 0; k < x.size(); ++k)
      t[k + 1] = lv[std::clamp(static_cast<int>(std::lround(x[k])), 0, static_cast<int>(lv.size()) - 1)];
    return nearest_graph_nodes(*g, t);
  }
  // Fitness (pagmo minimizes); +max when the budget is exhausted (such individuals never win, and
  // cost no repair: a large population stops within one fitness call of the limit).
  double fitness(const pagmo::vector_double& x) {
    if (stop) return std::numeric_limits<double>::max();
    const std::vector<int> ids = repair(x);
    if (ids.empty()) return std::numeric_limits<double>::max();
    for (size_t k = 0; k < x.size(); ++k)
      if (g->nodes()[ids[k + 1]].level != static_cast<int>(std::lround(x[k]))) {
        ++repaired;
        break;
      }
    auto it = cache.find(ids);
    if (it != cache.end()) {
      ++cache_hits;
      return -sign * it->second;
    }
    if (stop || ctx->out_of_budget()) {
      stop = true;
      return std::numeric_limits<double>::max();
    }
    Solution s;
    s.depths_m = g->depths_of(ids);
    const double v = ctx->problem().objective().evaluate(s);
    cache.emplace(ids, v);
    if (!ctx->has_incumbent() || ctx->better(v, ctx->best_value())) ctx->offer(s, v);
    return -sign * v;
  }
};

struct GaUdp {
  GaState* st = nullptr;
  unsigned n = 1, levels = 1;
  pagmo::vector_double fitness(const pagmo::vector_double& x) const { return {st->fitness(x)}; }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {pagmo::vector_double(n, 0.0), pagmo::vector_double(n, static_cast<double>(levels - 1))};
  }
  pagmo::vector_double::size_type get_nix() const { return n; }
  std::string get_name() const { return "areabench graph path (levels per stage)"; }
};

pagmo::vector_double levels_of(const PathGraph& g, const std::vector<double>& depths) {
  const auto ids = nearest_graph_nodes(g, depths);
  pagmo::vector_double x;
  for (size_t k = 1; k < ids.size(); ++k) x.push_back(g.nodes()[ids[k]].level);
  return x;
}

class Ga : public Solver {
 public:
  explicit Ga(const GaOptions& o)
      : pop_(o.pop), gens_(o.gens), cr_(o.cr), m_(o.m), eta_c_(o.eta_c), param_m_(o.param_m), tournament_(o.tournament),
        crossover_(o.crossover), mutation_(o.mutation), lamarck_(o.lamarck), baselines_(o.baselines) {}
  std::string name() const override { return "ga"; }
  bool supports(const Problem& p) const override { return as_path_problem(p) != nullptr; }

  SolveSummary solve(Problem& p, const SolveOptions& o) override {
    PathProblem* pp = as_path_problem(p);
    if (!pp) return unsupported(p, o, "ga needs a graph-path problem");
    return guarded(p, o, [&](SolveContext& ctx) {
      const PathGraph& g = pp->graph();
      if (g.stages() < 1 || nearest_graph_nodes(g, {g.start_depth()}).empty())
        return ctx.finish(SolveStatus::Invalid, "the path graph has no start-end path");
      GaState st;
      st.ctx = &ctx;
      st.g = &g;
      st.sign = p.objective().sense() == Sense::Maximize ? 1.0 : -1.0;
      GaUdp udp;
      udp.st = &st;
      udp.n = static_cast<unsigned>(g.stages());
      udp.levels = static_cast<unsigned>(g.levels_m().size());
      pagmo::problem prob(udp);
      const auto seed32 = static_cast<unsigned>(o.seed ^ (o.seed >> 32));
      // Warm starts first (the initial solution, then the two Ch. 9 baselines), random after.
      std::vector<pagmo::vector_double> starts;
      if (!o.initial.depths_m.empty()) starts.push_back(levels_of(g, o.initial.depths_m));
      if (baselines_) {
        starts.push_back(levels_of(g, yoyo_path(g)));
        starts.push_back(levels_of(g, predetermined_path(g, p.instance())));
      }
      pagmo::population pop(prob, 0u, seed32);
      for (const auto& x : starts)
        if (static_cast<long long>(pop.size()) < pop_ && !x.empty()) pop.push_back(x);
      // Each push evaluates the individual: stop filling when the budget runs out.
      while (static_cast<long long>(pop.size()) < pop_ && !st.stop && !ctx.out_of_budget())
        pop.push_back(pop.random_decision_vector());
      if (static_cast<long long>(pop.size()) < std::max<long long>(tournament_, 2)) {
        SolveSummary s = ctx.finish(SolveStatus::Timeout, "budget exhausted while building the initial population (" +
                                                              std::to_string(pop.size()) + " of " + std::to_string(pop_) + ")");
        s.stats["generations"] = 0;
        return s;
      }
      pagmo::sga algo(1u, cr_, eta_c_, m_, param_m_, static_cast<unsigned>(tournament_), crossover_, mutation_,
                      "tournament", seed32);
      long long gens_run = 0;
      for (; gens_run < gens_ && !st.stop && !ctx.out_of_budget(); ++gens_run) {
        pop = algo.evolve(pop);
        if (lamarck_ && !st.stop) write_back(st, pop);
      }
      const bool timed_out = st.stop || (gens_run < gens_ && ctx.out_of_budget());
      SolveSummary s = ctx.finish(timed_out ? SolveStatus::Timeout : SolveStatus::Feasible,
                                  "sga: " + std::to_string(gens_run) + " of " + std::to_string(gens_) +
                                      " generations, population " + std::to_string(pop_) +
                                      (timed_out ? " (budget exhausted)" : ""));
      s.stats["generations"] = static_cast<double>(gens_run);
      s.stats["distinct_paths"] = static_cast<double>(st.cache.size());
      s.stats["cache_hits"] = static_cast<double>(st.cache_hits);
      s.stats["repaired_chromosomes"] = static_cast<double>(st.repaired);
      return s;
    });
  }

 private:
  // Lamarckian step: each chromosome becomes the levels of its repaired path (same fitness).
  static void write_back(const GaState& st, pagmo::population& pop) {
    for (pagmo::population::size_type i = 0; i < pop.size(); ++i) {
      const auto ids = st.repair(pop.get_x()[i]);
      if (ids.empty()) continue;
      pagmo::vector_double x;
      for (size_t k = 1; k < ids.size(); ++k) x.push_back(st.g->nodes()[ids[k]].level);
      if (x != pop.get_x()[i]) pop.set_xf(i, x, pop.get_f()[i]);
    }
  }

  long long pop_, gens_;
  double cr_, m_, eta_c_, param_m_;
  long long tournament_;
  std::string crossover_, mutation_;
  bool lamarck_, baselines_;
};

}  // namespace

std::unique_ptr<Solver> make_ga(const GaOptions& o) { return std::make_unique<Ga>(o); }

}  // namespace areabench::solvers
