#include "areabench/solvers/path_solver.hpp"

namespace areabench::solvers {

PathProblem* as_path_problem(Problem& p, DecisionSpace space) {
  return p.has_space(space) ? dynamic_cast<PathProblem*>(&p) : nullptr;
}
const PathProblem* as_path_problem(const Problem& p, DecisionSpace space) {
  return p.has_space(space) ? dynamic_cast<const PathProblem*>(&p) : nullptr;
}

double offer_path(SolveContext& ctx, const std::vector<double>& depths_m) {
  Solution s;
  s.depths_m = depths_m;
  const double v = ctx.problem().objective().evaluate(s);
  ctx.offer(s, v);
  return v;
}

namespace {
std::string graph_verdict(const PathGraph& g) {
  if (g.stages() >= 1 && !g.stage_nodes(g.stages()).empty()) return "";
  return "no feasible path: no node of the last stage of the graph is reachable under the pitch limit and the seabed "
         "clearance (areabench validate refuses this instance)";
}
}  // namespace

std::string no_feasible_path(const Problem& p) {
  const auto* pp = dynamic_cast<const PathProblem*>(&p);
  return pp ? graph_verdict(pp->graph()) : "";
}

std::string no_feasible_path(const Instance& inst) { return graph_verdict(PathGraph(inst)); }

SolveSummary unsupported(Problem& p, const SolveOptions& o, const std::string& why) {
  SolveContext ctx(p, o);
  return ctx.finish(SolveStatus::Unsupported, why);
}

}  // namespace areabench::solvers
