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
#include "areabench/solver.hpp"

namespace areabench::runner {

// Status and sense are enums; to_string() gives the database / JSON text (optimal, feasible,
// timeout, unsupported, invalid, error; max, min).
struct RunResult {
  SolveStatus status = SolveStatus::Error;
  std::string message;
  double wall_s = 0;   // wall time of solve(), s (problem construction excluded)
  double cpu_s = 0;    // CPU time of the process (forked run) or thread (in-process run), s
  long long evaluations = 0, segment_evaluations = 0;
  std::vector<double> path_m;  // z0..zN, metres (empty: no solution)
  std::vector<double> params;  // IntegerReal solutions
  std::string solution_json;   // the whole Solution (solution_to_json; "" without a solution)
  std::map<std::string, double> stats;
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
// (core/include/areabench/protocol.hpp). Never throws: an exception becomes status error, a
// problem that does not apply or a pair the solver refuses becomes unsupported, a solution that
// fails the problem's check becomes invalid. `live` (may be empty) sees every progress event.
// thread_cpu: measure CPU time of the calling thread instead of the whole process.
// on_solve_start (may be empty) is called once the problem and solver are built, just before solve().
RunResult execute_run(const Instance& inst, const std::string& problem_spec, const std::string& solver_spec,
                      const Budget& budget, std::uint64_t seed, const ProgressHook& live, bool thread_cpu,
                      const std::function<void()>& on_solve_start = {});

}  // namespace areabench::runner
