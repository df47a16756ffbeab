// The run protocol (see protocol.hpp).
#include "areabench/protocol.hpp"

#include <chrono>
#include <cmath>
#include <exception>
#include <stdexcept>

#include "areabench/budget.hpp"
#include "areabench/errors.hpp"
#include "areabench/registry.hpp"

namespace areabench {

std::string not_applicable(const std::string& problem_spec, const Instance& inst) {
  const ProblemInfo& info = problem_registry().get(parse_spec(problem_spec).name);
  if (!info.applicable || info.applicable(inst)) return "";
  return "problem '" + info.name + "' does not apply to instance '" + inst.name + "'" +
         (inst.file.empty() ? "" : " (" + inst.file + ")") + ": it needs " +
         (info.needs.empty() ? "what the problem's summary says: " + info.summary : info.needs);
}

std::unique_ptr<Problem> make_applicable_problem(const std::string& problem_spec, const Instance& inst) {
  const std::string why = not_applicable(problem_spec, inst);
  if (!why.empty()) throw std::invalid_argument(why);
  return make_problem(problem_spec, inst);
}

void rescore(Problem& problem, RunOutcome& out) {
  SolveSummary& s = out.summary;
  out.objectives.clear();
  if (s.solution.empty()) return;
  try {
    out.objectives = problem.report(s.solution);
  } catch (const InfeasibleSolution& e) {
    s.status = SolveStatus::Invalid;
    s.message = std::string("the solver's solution fails the problem's check: ") + e.what();
    return;
  } catch (const std::exception& e) {
    s.status = SolveStatus::Error;
    s.message = std::string("re-scoring the solution failed: ") + e.what();
    return;
  }
  for (const auto& v : out.objectives)
    if (!std::isfinite(v.value)) {
      s.status = SolveStatus::Error;
      s.message = "objective " + v.name + " is not finite for the solver's solution (numerical failure)";
      out.objectives.clear();
      return;
    }
}

RunOutcome run_solver(Problem& problem, Solver& solver, const SolveOptions& options) {
  RunOutcome out;
  SolveSummary& s = out.summary;
  if (!solver.supports(problem)) {
    SolveContext ctx(problem, options);
    s = ctx.finish(SolveStatus::Unsupported, solver.name() + " does not handle problem " + problem.name());
    return out;
  }
  const auto t0 = std::chrono::steady_clock::now();
  try {
    s = solver.solve(problem, options);
  } catch (const std::exception& e) {
    s = SolveSummary{};
    s.status = SolveStatus::Error;
    s.message = std::string("solver threw: ") + e.what();
    s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    note_time_limit_overrun(s, options.budget);
    return out;
  }
  note_time_limit_overrun(s, options.budget);
  rescore(problem, out);
  return out;
}

}  // namespace areabench
