#pragma once
// Helpers shared by the path-problem solvers.
#include <string>
#include <vector>

#include "areabench/graph.hpp"
#include "areabench/problem.hpp"
#include "areabench/solver.hpp"

namespace areabench::solvers {

// The PathProblem behind p when it offers `space`, else null.
PathProblem* as_path_problem(Problem& p, DecisionSpace space = DecisionSpace::GraphPath);
const PathProblem* as_path_problem(const Problem& p, DecisionSpace space = DecisionSpace::GraphPath);

// Evaluates a path through the problem's shared objective and offers it to the context.
double offer_path(SolveContext& ctx, const std::vector<double>& depths_m);

// Summary for a problem the solver does not handle.
SolveSummary unsupported(Problem& p, const SolveOptions& o, const std::string& why);

// "" when p is no path problem or its graph has a start-end path; else why not. The run
// protocol refuses such an instance before any solver (validate_instance); this is the solvers'
// own guard for a direct call.
std::string no_feasible_path(const Problem& p);
// The same for the graph of an instance (the routing solvers' candidate tree lives on it).
std::string no_feasible_path(const Instance& inst);

// Runs body(ctx) and turns exceptions into status Error (keeping the incumbent). A path problem
// whose graph has no start-end path ends at once with status Error (never a crash, never optimal).
template <class Body>
SolveSummary guarded(Problem& p, const SolveOptions& o, Body&& body) {
  SolveContext ctx(p, o);
  if (const std::string why = no_feasible_path(p); !why.empty()) return ctx.finish(SolveStatus::Error, why);
  try {
    return body(ctx);
  } catch (const std::exception& e) {
    return ctx.finish(SolveStatus::Error, e.what());
  }
}

}  // namespace areabench::solvers
