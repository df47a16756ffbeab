#pragma once
// One run: build the problem and the solver from their specs, solve under the budget, and
// recompute every reported figure with the shared objective code (problem->report()).
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "areabench/instance.hpp"
#include "areabench/objective.hpp"
#include "areabench/runner/param_study.hpp"
#include "areabench/solver.hpp"

namespace areabench::runner {

// The runner's status text for a run that could not be attempted in this environment (a plugin
// or its library missing, memory exhausted, the child killed from outside): status Error with
// env_error set; `run` retries it on resume (bench/runner/README.md, Resume).
inline constexpr const char* kEnvErrorStatus = "env-error";
// The database / JSON text of a run's status: to_string(status), or kEnvErrorStatus.
std::string status_text(SolveStatus status, bool env_error);
// Reads a status text (env-error included); throws std::invalid_argument for another text.
SolveStatus parse_status_text(const std::string& text, bool& env_error);

// Status and sense are enums; status_text() gives the database / JSON text (optimal, feasible,
// timeout, unsupported, invalid, error, env-error; max, min).
struct RunResult {
  SolveStatus status = SolveStatus::Error;
  bool env_error = false;  // with status Error: not this run's fault (kEnvErrorStatus)
  std::string message;
  double wall_s = 0;   // wall time of solve(), s (problem construction excluded)
  double cpu_s = 0;    // CPU time of the process (forked run) or thread (in-process run), s
  long long evaluations = 0, segment_evaluations = 0;
  std::vector<double> path_m;  // z0..zN, metres (empty: no solution)
  std::vector<double> params;  // IntegerReal solutions
  std::string solution_json;   // the whole Solution (solution_to_json; "" without a solution)
  std::map<std::string, double> stats;
  ParamStudy study;                        // yoyo_params: scored points and flown tracks (runs.study_json)
  std::vector<ObjectiveValue> objectives;  // problem->report(solution), primary first
  std::vector<ProgressEvent> progress;     // incumbent improvements (SolveOptions::progress)
  std::string objective, unit;             // primary objective of the problem
  Sense sense = Sense::Maximize;
  std::string started, finished;           // ISO 8601 UTC
  int rank = 0;                            // MPI rank that ran it
  bool has_value() const { return !objectives.empty(); }
  double value() const { return objectives.empty() ? 0.0 : objectives.front().value; }
};

std::string result_to_json(const RunResult& r);
RunResult result_from_json(const std::string& text);  // throws std::runtime_error on malformed text

// Runs solver `solver_spec` on problem `problem_spec` of `inst` by the run protocol
// (protocol/include/areabench/protocol.hpp). Never throws: an exception becomes status error, a
// problem that does not apply or a pair the solver refuses becomes unsupported, a solution that
// fails the problem's check becomes invalid. `live` (may be empty) sees every progress event.
// thread_cpu: measure CPU time of the calling thread instead of the whole process.
// on_solve_start (may be empty) is called once the problem and solver are built, just before solve().
RunResult execute_run(const Instance& inst, const std::string& problem_spec, const std::string& solver_spec,
                      const Budget& budget, std::uint64_t seed, const ProgressHook& live, bool thread_cpu,
                      const std::function<void()>& on_solve_start = {});

}  // namespace areabench::runner
