#pragma once
// The run protocol: the one way `solve`, `sweep` and the benchmark runner run a solver on a
// problem and score its answer (protocol/src/protocol.cpp, in the areabench_registry library).
//
//   0. validate_instance(instance): the one verdict on an instance, the same for `validate` and
//      every command (load_valid_instance), the importer's output and the runner. An instance it
//      refuses never reaches a solver: commands exit 2, the runner records status error with a
//      message starting "bad input:".
//   1. check_applicable(problem spec, instance): the problem's ProblemInfo::applicable; a problem
//      that does not apply (e.g. linear_tl_path without an acoustic set-up) is never built on
//      invented defaults. `solve` exits 2 on it, `sweep` skips the instance with a note, the
//      runner records status unsupported.
//   2. make_problem / make_solver from their specs (bad specs: std::invalid_argument, exit 2).
//   3. run_solver(): supports() (else status unsupported), solve() with every exception caught
//      (status error, message "solver threw: ..."), then the answer re-scored by the problem's
//      shared objective code (Problem::report); a solution that breaks a constraint becomes status
//      invalid, an objective that is not finite becomes status error. The reported figures are
//      the re-scored ones, never the solver's own numbers.
//   4. The caller maps the status to its exit code / record: `solve` exits 1 on error and invalid
//      (not the user's input), 0 otherwise; bad input never reaches step 3.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "areabench/instance.hpp"
#include "areabench/objective.hpp"
#include "areabench/problem.hpp"
#include "areabench/solver.hpp"

namespace areabench {

// Every check an instance must pass before any command works on it, beyond what the parser
// checks field by field: a feasible path exists (some node of the last stage is reachable under
// the pitch limit and the seabed clearance), and every applicable objective's set-up accepts it
// (ObjectiveInfo::check, e.g. the PE / TL grid of the TL objectives). Throws InputError naming
// the file, the field and what was expected.
void validate_instance(const Instance& inst);

// load_instance(path) followed by validate_instance: what every command loads.
Instance load_valid_instance(const std::string& path);

// What `validate` warns about without refusing (stderr, `validate --json` "warnings"): a graph
// with a single start-end path (nothing to optimise), an SVP grid that stops well above the
// deepest seabed (the prior below it is extrapolated). One sentence each, naming the field.
std::vector<std::string> instance_warnings(const Instance& inst);

// Why the problem of `problem_spec` does not apply to inst ("" when it does). Throws
// std::invalid_argument for an unknown problem name or a malformed spec.
std::string not_applicable(const std::string& problem_spec, const Instance& inst);

// The problem, refusing with std::invalid_argument ("problem 'x' does not apply to instance 'y'
// (file): it needs ...") when not_applicable() says so.
// Calls validate_instance(inst) first (InputError).
std::unique_ptr<Problem> make_applicable_problem(const std::string& problem_spec, const Instance& inst);

struct RunOutcome {
  SolveSummary summary;                    // status and message after re-scoring
  std::vector<ObjectiveValue> objectives;  // Problem::report(solution), primary first; empty: none
  bool has_value() const { return !objectives.empty(); }
  double value() const { return objectives.empty() ? 0.0 : objectives.front().value; }
};

// Steps 3 of the protocol. Never throws for the solver's or the objective's failures.
RunOutcome run_solver(Problem& problem, Solver& solver, const SolveOptions& options);

// Re-scores a solution (step 3 without the solve): sets summary.status to invalid or error when
// the solution fails the problem's check or the objective is not finite.
void rescore(Problem& problem, RunOutcome& out);

}  // namespace areabench
