#pragma once
// Helpers shared by the fleet solvers (independent, coordinate_descent, fleet_exhaustive,
// fleet_bnb): problem fleet_svp, DecisionSpace::FleetPaths.
#include <string>
#include <vector>

#include "areabench/problems/fleet.hpp"
#include "areabench/solver.hpp"

namespace areabench::solvers {

using FleetPaths = std::vector<std::vector<double>>;

// The solution of fleet paths.
Solution fleet_solution(const FleetPaths& paths);

// Evaluates the paths with the fleet problem's shared objective (counted) and offers them.
double offer_fleet(SolveContext& ctx, const FleetPaths& paths);

// Budget left of ctx's options for a sub-solve (time and evaluations), never negative.
Budget remaining_budget(const SolveContext& ctx);

// Each vehicle planned alone on its own section (problem svp_path on its view of the section,
// the other sections and vehicles ignored) by the single-path solver `spec`; alone[k] is the
// single-section reduction it reached. Adds the sub-solves' evaluations to the fleet objective's
// counters. Throws std::runtime_error when a sub-solve ends without a path.
FleetPaths plan_each_alone(SolveContext& ctx, const fleet::FleetModel& m, const std::string& spec, std::vector<double>* alone);

// Vehicle k re-planned by `spec` with the others fixed (fleet::VehicleSubproblem); returns its path.
std::vector<double> replan_vehicle(SolveContext& ctx, const std::shared_ptr<const fleet::FleetModel>& m, int k,
                                   const FleetPaths& paths, const std::string& spec);

// "lookback:n=<n>" or "exhaustive": the single-path solver of the fleet solvers' `method`/`n`.
std::string single_path_spec(const std::string& method, int n);

}  // namespace areabench::solvers

namespace areabench::solvers {

// Depth-first search over every vehicle's graph paths, vehicle after vehicle and stage after
// stage, sharing prefixes on a fleet::FleetIncremental stack (fleet_exhaustive, fleet_bnb).
// With `bound`, a node is pruned when the monotone bound — the stack's value plus the gain of the
// dominating data of everything still open (each OA node any remaining segment of the current
// vehicle and of every later vehicle can hit, with the sum over stages of its largest count per
// stage) — is no better than the incumbent; more or more precise data never lower Σ w UR_ii, so
// the bound is valid and a finished search is a proof. Ends Optimal, or Timeout on the budget or
// after max_nodes pushes.
struct FleetSearchStats {
  long long nodes = 0, leaves = 0, pruned = 0, bounds = 0;
  double root_bound = 0;
  bool complete = false;
};
FleetSearchStats fleet_search(SolveContext& ctx, const fleet::FleetModel& m, bool bound, double max_nodes);

}  // namespace areabench::solvers
