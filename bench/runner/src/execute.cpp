#include "areabench/budget.hpp"
#include "areabench/runner/execute.hpp"

#include <time.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "areabench/errors.hpp"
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

std::string result_to_json(const RunResult& r) {
  json j;
  j["status"] = r.status;
  j["message"] = r.message;
  j["wall_s"] = num(r.wall_s);
  j["cpu_s"] = num(r.cpu_s);
  j["evaluations"] = r.evaluations;
  j["segment_evaluations"] = r.segment_evaluations;
  j["path_m"] = r.path_m;
  j["params"] = r.params;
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
  j["sense"] = r.sense;
  j["started"] = r.started;
  j["finished"] = r.finished;
  j["rank"] = r.rank;
  return j.dump();
}

RunResult result_from_json(const std::string& text) {
  try {
    const json j = json::parse(text);
    RunResult r;
    r.status = j.at("status").get<std::string>();
    r.message = j.at("message").get<std::string>();
    r.wall_s = get_num(j.at("wall_s"));
    r.cpu_s = get_num(j.at("cpu_s"));
    r.evaluations = j.at("evaluations").get<long long>();
    r.segment_evaluations = j.at("segment_evaluations").get<long long>();
    r.path_m = j.at("path_m").get<std::vector<double>>();
    r.params = j.at("params").get<std::vector<double>>();
    for (const auto& [k, v] : j.at("stats").items()) r.stats[k] = get_num(v);
    for (const auto& o : j.at("objectives")) r.objectives.push_back({o[0].get<std::string>(), get_num(o[1]), o[2].get<std::string>()});
    for (const auto& e : j.at("progress")) r.progress.push_back({get_num(e[0]), e[1].get<long long>(), get_num(e[2])});
    r.objective = j.at("objective").get<std::string>();
    r.unit = j.at("unit").get<std::string>();
    r.sense = j.at("sense").get<std::string>();
    r.started = j.at("started").get<std::string>();
    r.finished = j.at("finished").get<std::string>();
    r.rank = j.at("rank").get<int>();
    return r;
  } catch (const json::exception& e) {
    throw std::runtime_error(std::string("malformed run result: ") + e.what());
  }
}

RunResult execute_run(const Instance& inst, const std::string& problem_spec, const std::string& solver_spec,
                      const Budget& budget, std::uint64_t seed, const ProgressHook& live, bool thread_cpu,
                      const std::function<void()>& on_solve_start) {
  RunResult r;
  r.started = now_utc_iso();
  try {
    const Spec ps = parse_spec(problem_spec);
    const ProblemInfo& pinfo = problem_registry().get(ps.name);
    if (pinfo.applicable && !pinfo.applicable(inst)) {
      r.status = to_string(SolveStatus::Unsupported);
      r.message = "problem '" + problem_spec + "' is not applicable to instance '" + inst.name + "'";
      r.finished = now_utc_iso();
      return r;
    }
    auto problem = pinfo.make(inst, Params(pinfo.name, pinfo.params, ps.values));
    r.objective = problem->objective().name();
    r.unit = problem->objective().unit();
    r.sense = problem->objective().sense() == Sense::Maximize ? "max" : "min";
    auto solver = make_solver(solver_spec);
    if (!solver->supports(*problem)) {
      r.status = to_string(SolveStatus::Unsupported);
      r.message = "solver '" + solver_spec + "' does not support problem '" + problem_spec + "'";
      r.finished = now_utc_iso();
      return r;
    }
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
    const auto t0 = std::chrono::steady_clock::now();
    SolveSummary s;
    try {
      s = solver->solve(*problem, so);
    } catch (const std::exception& e) {
      s.status = SolveStatus::Error;
      s.message = std::string("solver threw: ") + e.what();
      s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    note_time_limit_overrun(s, so.budget);
    r.cpu_s = cpu_now(thread_cpu) - c0;
    r.status = to_string(s.status);
    r.message = s.message;
    r.wall_s = s.wall_s;
    r.evaluations = s.evaluations;
    r.segment_evaluations = s.segment_evaluations;
    r.stats = s.stats;
    r.path_m = s.solution.depths_m;
    r.params = s.solution.params;
    if (!s.solution.empty()) {
      try {
        r.objectives = problem->report(s.solution);
      } catch (const InfeasibleSolution& e) {
        r.status = to_string(SolveStatus::Invalid);
        r.message = std::string("solution fails the problem's check: ") + e.what();
      } catch (const std::exception& e) {
        r.status = to_string(SolveStatus::Error);
        r.message = std::string("report() failed: ") + e.what();
      }
    }
  } catch (const std::exception& e) {
    r.status = to_string(SolveStatus::Error);
    r.message = e.what();
  }
  r.finished = now_utc_iso();
  return r;
}

}  // namespace areabench::runner
