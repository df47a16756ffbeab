#include "areabench/solvers/fleet_solver.hpp"

#include <algorithm>
#include <stdexcept>

#include "areabench/registry.hpp"

namespace areabench::solvers {

Solution fleet_solution(const FleetPaths& paths) {
  Solution s;
  s.vehicle_depths_m = paths;
  return s;
}

double offer_fleet(SolveContext& ctx, const FleetPaths& paths) {
  const Solution s = fleet_solution(paths);
  const double v = ctx.problem().objective().evaluate(s);
  ctx.offer(s, v);
  return v;
}

Budget remaining_budget(const SolveContext& ctx) {
  Budget b = ctx.options().budget;
  b.time_limit_s = std::max(0.0, b.time_limit_s - ctx.elapsed_s());
  if (b.max_evaluations >= 0) b.max_evaluations = std::max(0LL, b.max_evaluations - ctx.evaluations());
  return b;
}

namespace {
std::vector<double> run_sub(SolveContext& ctx, Problem& sub, const std::string& spec, const std::string& what) {
  auto solver = make_solver(spec);
  SolveOptions so;
  so.budget = remaining_budget(ctx);
  so.seed = ctx.options().seed;
  const SolveSummary s = solver->solve(sub, so);
  ctx.problem().objective().count_evaluation(s.evaluations);
  ctx.problem().objective().count_segment(s.segment_evaluations);
  if (s.solution.depths_m.empty())
    throw std::runtime_error(what + ": " + spec + " ended " + to_string(s.status) + " without a path (" + s.message + ")");
  return s.solution.depths_m;
}
}  // namespace

FleetPaths plan_each_alone(SolveContext& ctx, const fleet::FleetModel& m, const std::string& spec, std::vector<double>* alone) {
  FleetPaths paths;
  for (int k = 0; k < m.vehicles(); ++k) {
    auto sub = make_problem("svp_path", m.plan(k));
    paths.push_back(run_sub(ctx, *sub, spec, "vehicle " + std::to_string(k) + " alone"));
    if (alone) {
      Solution s;
      s.depths_m = paths.back();
      alone->push_back(sub->report(s).front().value);
    }
  }
  return paths;
}

std::vector<double> replan_vehicle(SolveContext& ctx, const std::shared_ptr<const fleet::FleetModel>& m, int k,
                                   const FleetPaths& paths, const std::string& spec) {
  fleet::VehicleSubproblem sub(m, k, paths);
  return run_sub(ctx, sub, spec, "vehicle " + std::to_string(k) + " with the others fixed");
}

std::string single_path_spec(const std::string& method, int n) {
  return method == "exhaustive" ? std::string("exhaustive") : "lookback:n=" + std::to_string(n);
}

}  // namespace areabench::solvers
