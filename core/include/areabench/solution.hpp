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
};
const char* to_string(DecisionSpace s);

struct Solution {
  std::vector<double> depths_m;  // GraphPath / ContinuousDepths: z0..zN at ranges k·Δr
  std::vector<double> params;    // IntegerReal: e.g. {p, gamma}
  std::string policy_json;       // Policy: serialized policy (problem-defined)
  bool empty() const { return depths_m.empty() && params.empty() && policy_json.empty(); }
};

}  // namespace areabench
