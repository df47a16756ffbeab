#pragma once
// Parameter (IntegerReal) problems in the CLI: parsing --params / --init, the JSON "params"
// object, and `evaluate --problem yoyo_params --params ... [--tracks FILE]`.
#include <string>
#include <vector>

#include "areabench/instance.hpp"
#include "areabench/problem.hpp"
#include "common.hpp"

namespace areabench::cli {

// "p=20,gamma=0.5" -> values in variable order; every variable required; checked by the problem.
// Throws Exit{2} naming `option`, the parameter and what was expected.
std::vector<double> parse_param_values(const ParamProblem& p, const std::string& text, const std::string& option);
using runner::params_object;  // {"p": 20, "gamma": 0.5} (areabench/runner/solve_json.hpp)
void evaluate_param_problem(const Instance& inst, const std::string& file, Problem& problem,
                            const std::string& params_text, const std::string& tracks_file, bool as_json);

}  // namespace areabench::cli
