// areabench solve | list
#include <cmath>
#include <fmt/format.h>
#include <iostream>
#include <limits>
#include <memory>

#include "areabench/budget.hpp"
#include "areabench/fileio.hpp"
#include "areabench/instance.hpp"
#include "areabench/problems/adaptive_routing.hpp"
#include "areabench/protocol.hpp"
#include "areabench/registry.hpp"
#include "areabench/runner/external.hpp"
#include "areabench/status_line.hpp"
#include "cmd_yoyo.hpp"
#include "common.hpp"

namespace areabench::cli {

namespace {
// list --json "params" entries: name, type, default, help, and when declared: min / max (numbers,
// inclusive unless min_exclusive / max_exclusive), choices, limit_env (the environment variable
// that raises max, a resource limit), range (the same as text).
json params_json(const std::vector<ParamSpec>& ps) {
  json a = json::array();
  for (const auto& p : ps) {
    json e = {{"name", p.name}, {"type", to_string(p.type)}, {"default", p.default_value}, {"help", p.help}};
    // Int bounds as JSON integers: ±2^63 in the spec's double is the long long limit 2^63-1 (-2^63).
    auto bound = [&](double v) -> json {
      if (p.type != ParamType::Int) return v;
      if (v >= 9223372036854775807.0) return std::numeric_limits<long long>::max();
      if (v <= -9223372036854775807.0) return std::numeric_limits<long long>::min();
      return static_cast<long long>(v);
    };
    if (p.min) e["min"] = bound(*p.min);
    if (const auto hi = p.effective_max()) e["max"] = bound(*hi);
    if (p.min && p.min_exclusive) e["min_exclusive"] = true;
    if (p.max && p.max_exclusive) e["max_exclusive"] = true;
    if (!p.choices.empty()) e["choices"] = p.choices;
    if (!p.limit_env.empty()) e["limit_env"] = p.limit_env;
    const std::string r = p.range_text();
    if (!r.empty()) e["range"] = r;
    a.push_back(e);
  }
  return a;
}
}  // namespace

// solve --external: the ask-tell pipe (bench/runner/include/areabench/runner/external.hpp).
template <class Opts>
void solve_external(const Opts& o, const SolveOptions& so) {
  runner::ExternalSolver x;
  x.name = o.external_name;
  x.version = o.external_version;
  x.grace_s = parse_seconds_option("--grace", o.grace);
  try {
    x.command = runner::split_command(o.external);
    runner::external_solver_spec(x.name, x.version);
  } catch (const std::invalid_argument& e) {
    throw Exit{kExitBadInput, std::string("--external: ") + e.what()};
  }
  const Instance inst = load_valid_instance(o.file);  // the verdict of validate (protocol.hpp)
  runner::AskTellTask task(inst, o.problem, so.budget, so.seed, x.name, x.version);
  const runner::RunResult& r = runner::run_external(task, x);
  if (o.json) {
    print_json(json::parse(task.summary_json()));
  } else {
    std::cout << "solver     " << task.spec().solver_spec << "\nstatus     " << to_string(r.status) << "  " << r.message
              << "\n";
    if (!r.path_m.empty()) {
      std::cout << "path_m    ";
      for (double z : r.path_m) std::cout << " " << format_value(z);
      std::cout << "\n";
    }
    for (const auto& v : r.objectives) std::cout << v.name << " = " << format_value(v.value) << " " << v.unit << "\n";
    std::cout << "wall_s     " << format_value(r.wall_s) << "\nevaluations " << r.evaluations << "\n";
  }
  if (r.status == SolveStatus::Error) throw Exit{kExitFailure, "solver error: " + r.message};
  if (r.status == SolveStatus::Invalid) throw Exit{kExitFailure, "the solver's solution is invalid: " + r.message};
  if (r.status == SolveStatus::Unsupported) throw Exit{kExitUnsupported, ""};
}

void add_solve(CLI::App& app) {
  auto* c = app.add_subcommand("solve", "Run one solver on an instance; the result is re-scored by the shared objectives. "
                               "Exit 3 when the solver does not handle the problem (status unsupported)");
  struct Opts {
    std::string file, solver, problem = "svp_path", init, policy_out, external, external_name = "external",
        external_version, grace = "5";
    std::string time_limit = "0", max_evals = "-1", seed = "1";  // parsed strictly in the callback
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  c->add_option("FILE", o->file, "instance file")->required();
  c->add_option("--solver", o->solver, "solver spec NAME[:key=value,...] (see `areabench list solvers`)");
  c->add_option("--external", o->external,
                "instead of --solver: run this command (split on spaces, quotes group, no shell) as a solver speaking "
                "the ask-tell pipe protocol (docs/protocol/README.md)");
  c->add_option("--external-name", o->external_name, "--external: the solver's name in the result (default external)");
  c->add_option("--external-version", o->external_version, "--external: its version string (letters, digits, _ - . +)");
  c->add_option("--grace", o->grace, "--external: seconds after the budget for the final answer (default 5)");
  c->add_option("--problem", o->problem, "problem spec (default svp_path)");
  c->add_option("--time-limit", o->time_limit, "wall-time budget in seconds, finite, >= 0 (0: none)");
  c->add_option("--max-evals", o->max_evals, "objective-evaluation budget, >= 1 (-1: none)");
  c->add_option("--seed", o->seed, "random seed, an integer in [0, 2^63-1]");
  c->add_option("--init", o->init, "initial path z0,...,zN in metres for solvers that take one (parameter problems: p=20,gamma=0.5)");
  c->add_flag("--json", o->json, "JSON output");
  c->add_option("--policy-out", o->policy_out, "adaptive_routing: write the policy file (JSON) here");
  c->callback([=] {
    // Under mpirun: the Monte-Carlo truths over the ranks (an external solver: every rank alone).
    const std::unique_ptr<McRanks> ranks = o->external.empty() ? std::make_unique<McRanks>() : nullptr;
    // Every option first: bad input ends here with exit 2, before any work.
    SolveOptions so;
    const double time_limit = parse_seconds_option("--time-limit", o->time_limit);
    if (time_limit > 0) so.budget.time_limit_s = time_limit;
    so.budget.max_evaluations =
        parse_int_option("--max-evals", o->max_evals, -1, std::numeric_limits<long long>::max(), "-1: no limit");
    if (so.budget.max_evaluations == 0)
      throw Exit{kExitBadInput, "--max-evals = '0': expected an evaluation budget >= 1, or -1 for none"};
    so.seed = parse_seed_option("--seed", o->seed);
    if (o->solver.empty() == o->external.empty())
      throw Exit{kExitBadInput, "solve: expected exactly one of --solver SPEC and --external CMD"};
    if (!o->external.empty()) {
      if (!o->init.empty() || !o->policy_out.empty())
        throw Exit{kExitBadInput, "--init and --policy-out do not apply to --external solvers"};
      solve_external(*o, so);
      return;
    }
    const Instance inst = load_instance(o->file);
    StatusLine status("solve " + o->solver + " on " + inst.name);  // stderr, on a terminal only
    status.update("building the problem");
    // The run protocol (protocol/include/areabench/protocol.hpp): validation (validate_instance, in
    // make_applicable_problem), applicability, problem, solver,
    // solve with exceptions caught, re-scoring by the shared objective.
    auto problem = make_applicable_problem(o->problem, inst);
    auto solver = make_solver(o->solver);
    auto* param_problem = dynamic_cast<ParamProblem*>(problem.get());
    if (!o->init.empty()) {
      if (param_problem) so.initial.params = parse_param_values(*param_problem, o->init, "--init");
      else so.initial.depths_m = parse_depths(o->init, "--init");
      problem->check(so.initial);
    }
    if (!o->policy_out.empty() && !dynamic_cast<AdaptiveRoutingProblem*>(problem.get()))
      throw Exit{kExitBadInput, "--policy-out: only the adaptive_routing problem produces a policy"};
    if (!o->policy_out.empty()) check_output_path(o->policy_out, "--policy-out");  // before the solver runs
    status.update("solving");
    so.progress = [&status](const ProgressEvent& e) {
      status.update(fmt::format("solving: {} evaluations, best {:.6g}", e.evaluations, e.best_value));
    };
    const RunOutcome run = run_solver(*problem, *solver, so);
    const SolveSummary& s = run.summary;
    status.update("scoring the solution");
    // adaptive_routing: the policy file and the per-test-truth outcome.
    if (dynamic_cast<AdaptiveRoutingProblem*>(problem.get()) && !s.solution.policy_json.empty() &&
        s.status != SolveStatus::Invalid && !o->policy_out.empty())
      write_file_atomic(o->policy_out, s.solution.policy_json, "--policy-out");
    const json routing_json = runner::routing_json(*problem, s, o->policy_out);
    status.close();
    if (o->json) {
      json j = runner::solve_json(*problem, o->solver, so.seed, run, routing_json);
      // Solver diagnostics are not results: one not known (no bound before the budget ran out:
      // inf) is null. Every other figure is guarded: a failed run still reports (its figures may
      // be missing) and exits 1 below.
      if (j.contains("stats") && j["stats"].is_object())
        for (auto& [k, v] : j["stats"].items())
          if (v.is_number_float() && !std::isfinite(v.get<double>())) v = nullptr;
      print_json(j, !(s.status == SolveStatus::Error || s.status == SolveStatus::Invalid));
    } else {
      std::cout << "solver     " << o->solver << "\nstatus     " << to_string(s.status) << "  " << s.message << "\n";
      if (!s.solution.depths_m.empty()) {
        std::cout << "path_m    ";
        for (double z : s.solution.depths_m) std::cout << " " << format_value(z);
        std::cout << "\n";
      }
      if (param_problem && !s.solution.params.empty())
        std::cout << "params     " << params_object(*param_problem, s.solution.params).dump() << "\n";
      for (const auto& v : run.objectives)
        std::cout << v.name << " = " << (std::isfinite(v.value) || !(s.status == SolveStatus::Error || s.status == SolveStatus::Invalid) ? format_value(v.value) : "nan") << " "
                  << v.unit << "\n";
      std::cout << totals_note(run.objectives);
      if (!routing_json.is_null() && !o->policy_out.empty()) std::cout << "policy     " << o->policy_out << "\n";
      std::cout << "wall_s     " << format_value(s.wall_s) << "\nevaluations " << s.evaluations << "\n";
    }
    // Not the user's input: the solver threw, failed numerically or broke a constraint (exit 1);
    // unsupported exits 3; optimal, feasible and timeout are results (exit 0).
    if (s.status == SolveStatus::Error) throw Exit{kExitFailure, "solver error: " + s.message};
    if (s.status == SolveStatus::Invalid) throw Exit{kExitFailure, "the solver's solution is invalid: " + s.message};
    if (s.status == SolveStatus::Unsupported) throw Exit{kExitUnsupported, ""};  // the result above says why
  });
}

void add_list(CLI::App& app) {
  auto* c = app.add_subcommand("list", "List registered solvers, problems or objectives with their parameters");
  auto what = std::make_shared<std::string>();
  auto as_json = std::make_shared<bool>(false);
  c->add_option("WHAT", *what, "solvers | problems | objectives")->required()->check(CLI::IsMember({"solvers", "problems", "objectives"}));
  c->add_flag("--json", *as_json, "JSON output");
  c->callback([=] {
    json out = json::array();
    if (*what == "solvers") {
      for (const auto& s : solver_registry().all()) {
        json sp = json::array();
        for (auto d : s.spaces) sp.push_back(to_string(d));
        out.push_back({{"name", s.name}, {"summary", s.summary}, {"spaces", sp}, {"params", params_json(s.params)}});
        if (!s.plugin.empty()) out.back()["plugin"] = s.plugin;  // registered by a solver plugin (--plugin)
      }
    } else if (*what == "problems") {
      for (const auto& p : problem_registry().all()) {
        json sp = json::array();
        for (auto d : p.spaces) sp.push_back(to_string(d));
        out.push_back({{"name", p.name}, {"summary", p.summary}, {"spaces", sp}, {"params", params_json(p.params)}});
      }
    } else {
      for (const auto& p : objective_registry().all())
        out.push_back({{"name", p.name}, {"unit", p.unit}, {"summary", p.summary}, {"params", params_json(p.params)}});
    }
    if (*as_json) {
      print_json(out);
      return;
    }
    for (const auto& e : out) {
      std::cout << e["name"].get<std::string>() << "  -  " << e["summary"].get<std::string>()
                << (e.contains("plugin") ? " [plugin " + e["plugin"].get<std::string>() + "]" : std::string()) << "\n";
      for (const auto& p : e["params"])
        std::cout << "    " << p["name"].get<std::string>() << " (" << p["type"].get<std::string>()
                  << (p.contains("range") ? " " + p["range"].get<std::string>() : std::string()) << ", default "
                  << p["default"].get<std::string>() << "): " << p["help"].get<std::string>() << "\n";
    }
  });
}

}  // namespace areabench::cli
