#pragma once
// A candidate solution of any problem. Which fields are used depends on the decision space.
#include <string>
#include <vector>

namespace areabench {

enum class DecisionSpace {
  GraphPath,         // waypoint depths on the path graph's levels
  ContinuousDepths,  // waypoint depths z1..zN anywhere in [UB, LB] (z0 fixed)
  IntegerReal,       // yoyo controller parameters (p integer >= 1, gamma >= 0)
  Policy,            // adaptive routing policy
  FleetPaths,        // one graph path per vehicle of a fleet instance (Solution::vehicle_depths_m)
};
const char* to_string(DecisionSpace s);

struct Solution {
  std::vector<double> depths_m;  // GraphPath / ContinuousDepths: z0..zN at ranges k·Δr
  std::vector<double> params;    // IntegerReal: e.g. {p, gamma}
  std::string policy_json;       // Policy: serialized policy (problem-defined)
  // GraphPath round trips (lookback:round_trip=true): the return leg's depths in travel order,
  // stage N back to stage 0 (first = depths_m.back(), last = z0). Not scored by Objective::evaluate,
  // which sees the outbound leg depths_m only; empty for one-way paths.
  std::vector<double> return_depths_m;
  // FleetPaths: vehicle k's waypoint depths z0..zN_k on its section's graph, in the order of the
  // fleet file's vehicles (depths_m stays empty).
  std::vector<std::vector<double>> vehicle_depths_m;
  bool empty() const { return depths_m.empty() && params.empty() && policy_json.empty() && vehicle_depths_m.empty(); }
};

// The whole solution as one JSON object (the runner's runs.solution_json, bench/runner/README.md):
// {"depths_m": [...], "return_depths_m": [...], "params": [...], "policy": <JSON or string>,
// "vehicle_depths_m": [[...], ...]}, each
// key only when its field is non-empty; a non-finite number is null. A new Solution field is
// added here and in solution_from_json (which throws std::runtime_error on malformed text).
std::string solution_to_json(const Solution& s);
Solution solution_from_json(const std::string& text);

}  // namespace areabench
