#include "areabench/budget.hpp"
#include "areabench/runner/execute.hpp"

#include <time.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "areabench/errors.hpp"
#include "areabench/plugin.hpp"
#include "areabench/protocol.hpp"
#include "areabench/registry.hpp"
#include "areabench/runner/context.hpp"

namespace areabench::runner {

using json = nlohmann::json;

namespace {
double cpu_now(bool thread) {
  timespec ts{};
  clock_gettime(thread ? CLOCK_THREAD_CPUTIME_ID : CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}
// JSON has no inf/nan: they travel as null and come back as NaN.
json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
double get_num(const json& j) { return j.is_number() ? j.get<double>() : std::nan(""); }
}  // namespace

std::string status_text(SolveStatus status, bool env_error) {
  return env_error && status == SolveStatus::Error ? kEnvErrorStatus : to_string(status);
}

SolveStatus parse_status_text(const std::string& text, bool& env_error) {
  env_error = text == kEnvErrorStatus;
  return env_error ? SolveStatus::Error : status_from_string(text);
}

std::string result_to_json(const RunResult& r) {
  json j;
  j["status"] = status_text(r.status, r.env_error);
  j["message"] = r.message;
  j["wall_s"] = num(r.wall_s);
  j["cpu_s"] = num(r.cpu_s);
  j["evaluations"] = r.evaluations;
  j["segment_evaluations"] = r.segment_evaluations;
  j["path_m"] = r.path_m;
  j["params"] = r.params;
  j["solution"] = r.solution_json;
  j["study"] = study_to_json(r.study);
  json st = json::object();
  for (const auto& [k, v] : r.stats) st[k] = num(v);
  j["stats"] = st;
  json ov = json::array();
  for (const auto& o : r.objectives) ov.push_back({o.name, num(o.value), o.unit});
  j["objectives"] = ov;
  json pg = json::array();
  for (const auto& e : r.progress) pg.push_back({num(e.elapsed_s), e.evaluations, num(e.best_value)});
  j["progress"] = pg;
  j["objective"] = r.objective;
  j["unit"] = r.unit;
  j["sense"] = to_string(r.sense);
  j["started"] = r.started;
  j["finished"] = r.finished;
  j["rank"] = r.rank;
  return j.dump();
}

RunResult result_from_json(const std::string& text) {
  try {
    const json j = json::parse(text);
    RunResult r;
    r.status = parse_status_text(j.at("status").get<std::string>(), r.env_error);
    r.message = j.at("message").get<std::string>();
    r.wall_s = get_num(j.at("wall_s"));
    r.cpu_s = get_num(j.at("cpu_s"));
    r.evaluations = j.at("evaluations").get<long long>();
    r.segment_evaluations = j.at("segment_evaluations").get<long long>();
    r.path_m = j.at("path_m").get<std::vector<double>>();
    r.params = j.at("params").get<std::vector<double>>();
    r.solution_json = j.value("solution", std::string());
    r.study = study_from_json(j.value("study", std::string()));
    for (const auto& [k, v] : j.at("stats").items()) r.stats[k] = get_num(v);
    for (const auto& o : j.at("objectives")) r.objectives.push_back({o[0].get<std::string>(), get_num(o[1]), o[2].get<std::string>()});
    for (const auto& e : j.at("progress")) r.progress.push_back({get_num(e[0]), e[1].get<long long>(), get_num(e[2])});
    r.objective = j.at("objective").get<std::string>();
    r.unit = j.at("unit").get<std::string>();
    r.sense = sense_from_string(j.at("sense").get<std::string>());
    r.started = j.at("started").get<std::string>();
    r.finished = j.at("finished").get<std::string>();
    r.rank = j.at("rank").get<int>();
    return r;
  } catch (const std::exception& e) {  // json::exception, or an unknown status / sense
    throw std::runtime_error(std::string("malformed run result: ") + e.what());
  }
}

RunResult execute_run(const Instance& inst, const std::string& problem_spec, const std::string& solver_spec,
                      const Budget& budget, std::uint64_t seed, const ProgressHook& live, bool thread_cpu,
                      const std::function<void()>& on_solve_start) {
  RunResult r;
  r.started = now_utc_iso();
  try {
    // The run protocol (protocol/include/areabench/protocol.hpp), as `solve` and `sweep`: an instance
    // that validate refuses is recorded as bad input, never run.
    try {
      validate_instance(inst);
    } catch (const InputError& e) {
      r.status = SolveStatus::Error;
      r.message = std::string("bad input: ") + e.what();
      r.finished = now_utc_iso();
      return r;
    }
    const std::string why = not_applicable(problem_spec, inst);
    if (!why.empty()) {
      r.status = SolveStatus::Unsupported;
      r.message = why;
      r.finished = now_utc_iso();
      return r;
    }
    auto problem = make_problem(problem_spec, inst);
    r.objective = problem->objective().name();
    r.unit = problem->objective().unit();
    r.sense = problem->objective().sense();
    auto solver = make_solver(solver_spec);
    SolveOptions so;
    so.budget = budget;
    so.seed = seed;
    // Past 20000 events keep only those at least 1 ms apart (the curve, not every tick).
    so.progress = [&](const ProgressEvent& e) {
      if (r.progress.size() < 20000 || e.elapsed_s - r.progress.back().elapsed_s >= 1e-3) r.progress.push_back(e);
      if (live) live(e);
    };
    if (on_solve_start) on_solve_start();
    const double c0 = cpu_now(thread_cpu);
    const RunOutcome run = run_solver(*problem, *solver, so);
    r.cpu_s = cpu_now(thread_cpu) - c0;
    const SolveSummary& s = run.summary;
    r.status = s.status;
    r.message = s.message;
    r.wall_s = s.wall_s;
    r.evaluations = s.evaluations;
    r.segment_evaluations = s.segment_evaluations;
    r.stats = s.stats;
    r.path_m = s.solution.depths_m;
    r.params = s.solution.params;
    if (!s.solution.empty()) r.solution_json = solution_to_json(s.solution);
    r.objectives = run.objectives;
    // The typed figures of a parameter run (yoyo_params): a failure there costs the figures, not the run.
    try {
      r.study = param_study(*problem, s.solution);
    } catch (const std::exception& e) {
      r.message += std::string(r.message.empty() ? "" : "; ") + "no study figures: " + e.what();
    }
  } catch (const PluginError& e) {  // not this run's fault: `run` retries it on resume
    r.status = SolveStatus::Error;
    r.env_error = true;
    r.message = e.what();
  } catch (const std::bad_alloc&) {  // the machine's memory, not a limit of ours (those are InputError)
    r.status = SolveStatus::Error;
    r.env_error = true;
    r.message = "out of memory (std::bad_alloc)";
  } catch (const std::exception& e) {
    r.status = SolveStatus::Error;
    r.message = e.what();
  }
  r.finished = now_utc_iso();
  return r;
}

}  // namespace areabench::runner
