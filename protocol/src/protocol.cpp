// The run protocol (see protocol.hpp).
#include "areabench/protocol.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <stdexcept>

#include "areabench/budget.hpp"
#include "areabench/errors.hpp"
#include "areabench/format.hpp"
#include "areabench/graph.hpp"
#include "areabench/registry.hpp"

namespace areabench {

namespace {

std::string label(const Instance& inst) { return inst.file.empty() ? inst.name : inst.file; }

// The deepest seabed of the section (m).
double deepest_seabed(const Instance& inst) {
  double zb = 0;
  for (const auto& p : inst.section.bathymetry_m.pts) zb = std::max(zb, p.second);
  return std::max(zb, inst.section.seabed_depth(inst.section.max_range_m));
}

// Why the graph has no start-end path, naming the first stage no node reaches and what to change.
std::string no_path_reason(const Instance& inst, const PathGraph& g) {
  int k = 1;
  while (k <= g.stages() && !g.stage_nodes(k).empty()) ++k;
  const double r = g.stage_range(k), zb = inst.section.seabed_depth(r);
  const auto& A = inst.auv;
  std::string why = "at least one feasible path: no node of stage " + std::to_string(k) + " (range " + num(r) +
                    " m) is reachable under the pitch limit and the seabed clearance";
  if (A.depth_min_m > zb - A.seabed_clearance_m)
    why += " (the seabed there, " + num(zb) + " m, rises above the shallowest level depth_min_m = " + num(A.depth_min_m) +
           " m plus seabed_clearance_m = " + num(A.seabed_clearance_m) +
           " m; end the section before it, or lower depth_min_m or seabed_clearance_m)";
  else
    why += " (a level above the seabed there exists, but none can be reached from stage " + std::to_string(k - 1) +
           " within max_pitch_deg = " + num(A.max_pitch_deg) +
           " deg and the clearance along the segment; change "
           "graph.level_spacing_m, graph.stage_spacing_m or auv.max_pitch_deg)";
  return why;
}

}  // namespace

void validate_instance(const Instance& inst) {
  if (inst.fleet) {
    // Every section and every vehicle's view of its section passes the single-section verdict.
    auto part = [&](const Instance& i, const std::string& field, const std::string& what) {
      try {
        validate_instance(i);
      } catch (const InputError& e) {
        throw InputError(label(inst), field, what + " (" + e.what() + ")");
      }
    };
    const auto& f = *inst.fleet;
    for (size_t j = 0; j < f.sections.size(); ++j)
      part(*f.sections[j].instance, "fleet.sections[" + std::to_string(j) + "].instance", "a valid section instance");
    for (size_t k = 0; k < f.vehicles.size(); ++k)
      part(*f.vehicles[k].plan, "fleet.vehicles[" + std::to_string(k) + "]", "a vehicle that fits its section");
    return;
  }
  {
    const PathGraph g(inst);
    if (g.stage_nodes(g.stages()).empty()) throw InputError(label(inst), "graph", no_path_reason(inst, g));
  }
  for (const auto& info : objective_registry().all())
    if (info.check) info.check(inst);
}

Instance load_valid_instance(const std::string& path) {
  Instance inst = load_instance(path);
  validate_instance(inst);
  return inst;
}

std::vector<std::string> instance_warnings(const Instance& inst) {
  std::vector<std::string> w;
  if (inst.fleet) {
    for (const auto& v : inst.fleet->vehicles)
      for (const auto& s : instance_warnings(*v.plan)) w.push_back(label(inst) + ": vehicle '" + v.name + "': " + s);
    return w;
  }
  const std::string file = label(inst);
  const PathGraph g(inst);
  if (g.path_count() == BigCount(1))
    w.push_back(file +
                ": field 'graph': the graph has a single start-end path, so every path solver returns it "
                "(nothing to optimise); a smaller graph.level_spacing_m or a larger auv.max_pitch_deg gives choices");
  // The prior below the SVP grid's last depth is extrapolated (the last row repeated): say so
  // when the grid stops more than max(10 m, its last depth step) above the deepest seabed.
  const auto& zs = inst.svp.sigma_m_s.z.x;
  const double zb = deepest_seabed(inst), zlast = zs.back();
  const double step = zs.size() > 1 ? zs[zs.size() - 1] - zs[zs.size() - 2] : 0.0;
  const double gap = zb - zlast;
  if (gap > std::max(10.0, step))
    w.push_back(file + ": field 'svp.grid.depths_m': the SVP grid stops at " + num(zlast) + " m, " + num(gap) +
                " m above the deepest seabed (" + num(zb) +
                " m); below it the prior is extrapolated from the last "
                "depth (the TL objectives and the sediment interface see it)");
  return w;
}

std::string not_applicable(const std::string& problem_spec, const Instance& inst) {
  const ProblemInfo& info = problem_registry().get(parse_spec(problem_spec).name);
  if (!info.applicable || info.applicable(inst)) return "";
  return "problem '" + info.name + "' does not apply to instance '" + inst.name + "'" +
         (inst.file.empty() ? "" : " (" + inst.file + ")") + ": it needs " +
         (info.needs.empty() ? "what the problem's summary says: " + info.summary : info.needs);
}

std::unique_ptr<Problem> make_applicable_problem(const std::string& problem_spec, const Instance& inst) {
  validate_instance(inst);
  const std::string why = not_applicable(problem_spec, inst);
  if (!why.empty()) throw std::invalid_argument(why);
  return make_problem(problem_spec, inst);
}

void rescore(Problem& problem, RunOutcome& out) {
  SolveSummary& s = out.summary;
  out.objectives.clear();
  if (s.solution.empty()) {
    // A solution is what optimal and feasible claim; without one the claim is a solver failure.
    if (s.status == SolveStatus::Optimal || s.status == SolveStatus::Feasible) {
      s.message = "the solver reported " + std::string(to_string(s.status)) + " without a solution" +
                  (s.message.empty() ? "" : " (" + s.message + ")");
      s.status = SolveStatus::Error;
    }
    return;
  }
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
