#pragma once
// The `areabench solve --json` object (README.md, "JSON contract"), built here so that the CLI
// and the Python module (python/) give the same keys and the same numbers.
#include <nlohmann/json_fwd.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "areabench/objective.hpp"
#include "areabench/problem.hpp"
#include "areabench/protocol.hpp"
#include "areabench/solver.hpp"

namespace areabench::runner {

// {"name": {"value": x, "unit": u}, ...}
nlohmann::json objectives_json(const std::vector<ObjectiveValue>& v);
// status, message, path_m, return_path_m (round trips), params (raw), wall_s, evaluations,
// segment_evaluations, stats.
nlohmann::json summary_json(const SolveSummary& s);
// {"p": 20, "gamma": 0.5}: integers as integers, +inf as the string "inf".
nlohmann::json params_object(const ParamProblem& p, const std::vector<double>& x);
// adaptive_routing: the "routing" object of a solve (rule, terminal cost, candidates, per-test-truth
// choices and costs, base path provenance; policy_file as given, null when empty). Null for any
// other problem, a run without a policy, or an invalid one. Runs the test evaluation of the policy
// (cached by the problem).
nlohmann::json routing_json(Problem& problem, const SolveSummary& s, const std::string& policy_file);
// yoyo_params: which truths produced what (issue 26): {"seeding", "validation": {key, seed,
// truths, used_by}, "test": {...}} (streams) or {"seeding", "legacy": {...}}. Null for any other problem.
nlohmann::json yoyo_streams_json(const Problem& problem);
// summary_json plus solver (the spec as given), problem, instance, seed, objectives, params
// (parameter problems), routing (when not null) and streams (yoyo_params).
nlohmann::json solve_json(Problem& problem, const std::string& solver_spec, std::uint64_t seed, const RunOutcome& run,
                          const nlohmann::json& routing);

}  // namespace areabench::runner
