#include "areabench/runner/ask_tell.hpp"

#include <time.h>

#include <cctype>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "areabench/budget.hpp"
#include "areabench/errors.hpp"
#include "areabench/protocol.hpp"
#include "areabench/registry.hpp"
#include "areabench/runner/context.hpp"
#include "areabench/runner/database.hpp"
#include "areabench/runner/solve_json.hpp"
#include "sqlite_stmt.hpp"

namespace areabench::runner {

using json = nlohmann::json;

namespace {

double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

bool token_ok(const std::string& s, const std::string& extra) {
  for (char c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && extra.find(c) == std::string::npos) return false;
  return true;
}

}  // namespace

std::string external_solver_spec(const std::string& name, const std::string& version) {
  if (name.empty() || !std::isalpha(static_cast<unsigned char>(name[0])) || !token_ok(name, "_-.") || name.size() > 64)
    throw std::invalid_argument("external solver name '" + name +
                                "': expected 1-64 letters, digits, '_', '-' or '.', starting with a letter");
  if (solver_registry().find(name))
    throw std::invalid_argument("external solver name '" + name +
                                "' is the name of a built-in solver; choose another one (e.g. '" + name + "_ext')");
  if (!token_ok(version, "_-.+") || version.size() > 64)
    throw std::invalid_argument("external solver version '" + version +
                                "': expected at most 64 letters, digits, '_', '-', '.' or '+'");
  return version.empty() ? name : name + ":version=" + version;
}

std::vector<TaskSpec> suite_tasks(const std::shared_ptr<const Suite>& suite, const std::string& name,
                                  const std::string& version) {
  const std::string spec = external_solver_spec(name, version);
  Suite one = *suite;  // the suite's instances, problems and seed with this solver only
  one.solvers.clear();
  for (const auto& sv : suite->solvers)
    if (sv.is_external() && sv.external.name == name) {
      one.solvers.push_back(sv);
      one.solvers.back().spec = spec;  // the version given here wins
      break;
    }
  if (one.solvers.empty()) {
    // No entry of that name: the suite's budget and repetitions (from its first solver entry,
    // which starts from them, unless that entry overrides them).
    SuiteSolver sv;
    sv.spec = spec;
    sv.external.name = name;
    sv.external.version = version;
    sv.budget = suite->budget;
    sv.repetitions = suite->repetitions;
    sv.hard_limit_s = suite->hard_limit_s;
    one.solvers.push_back(sv);
  }
  std::vector<TaskSpec> out;
  for (const RunSpec& r : expand_runs(one)) {
    TaskSpec t;
    const SuiteInstance& si = suite->instances[r.instance];
    t.instance = std::shared_ptr<const Instance>(suite, &si.instance);
    t.instance_source = si.source;
    t.problem = r.problem;
    t.budget = one.solvers[0].budget;
    t.seed = r.seed;
    t.repetition = r.repetition;
    t.suite_seed = suite->seed;
    t.solver_spec = spec;
    t.key = r.key;
    t.hard_limit_s = one.solvers[0].hard_limit_s;
    out.push_back(std::move(t));
  }
  return out;
}

const char* to_string(EvalStatus s) {
  switch (s) {
    case EvalStatus::Ok: return "ok";
    case EvalStatus::Infeasible: return "infeasible";
    case EvalStatus::OverBudget: return "over_budget";
    case EvalStatus::Error: return "error";
  }
  return "?";
}

AskTellTask::AskTellTask(const TaskSpec& spec, std::string solver_name, std::string solver_version)
    : spec_(spec), name_(std::move(solver_name)), version_(std::move(solver_version)) {
  if (!spec_.instance) throw std::invalid_argument("ask-tell task without an instance");
  spec_.solver_spec = external_solver_spec(name_, version_);
  start();
}

AskTellTask::AskTellTask(const Instance& inst, const std::string& problem_spec, const Budget& budget,
                         std::uint64_t seed, std::string solver_name, std::string solver_version)
    : name_(std::move(solver_name)), version_(std::move(solver_version)) {
  spec_.instance = std::make_shared<const Instance>(inst);
  spec_.instance_source = inst.file;
  spec_.problem = canonical_problem_spec(problem_spec);
  spec_.budget = budget;
  spec_.seed = seed;
  spec_.suite_seed = seed;
  spec_.solver_spec = external_solver_spec(name_, version_);
  spec_.key = run_key(inst.content_hash, spec_.problem, spec_.solver_spec, budget, seed, 0);
  start();
}

AskTellTask::~AskTellTask() = default;

void AskTellTask::start() {
  result_.started = now_utc_iso();
  problem_ = make_applicable_problem(spec_.problem, *spec_.instance);
  Objective& obj = problem_->objective();
  result_.objective = obj.name();
  result_.unit = obj.unit();
  result_.sense = obj.sense();
  evals0_ = obj.evaluations();
  segs0_ = obj.segment_evaluations();
  cpu0_ = thread_cpu_s();
  t0_ = std::chrono::steady_clock::now();
}

Solution AskTellTask::to_solution(const std::vector<double>& x) const {
  Solution s;
  if (dynamic_cast<const ParamProblem*>(problem_.get())) s.params = x;
  else if (dynamic_cast<const PathProblem*>(problem_.get())) s.depths_m = x;
  else
    throw std::invalid_argument("problem " + problem_->name() +
                                " is not decided by a vector of numbers (give a Solution with its policy)");
  return s;
}

double AskTellTask::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
}

long long AskTellTask::evaluations() const { return problem_->objective().evaluations() - evals0_; }

long long AskTellTask::evaluations_left() const {
  if (spec_.budget.max_evaluations < 0) return -1;
  return std::max(0LL, spec_.budget.max_evaluations - evaluations());
}

double AskTellTask::time_left_s() const {
  if (!std::isfinite(spec_.budget.time_limit_s)) return std::numeric_limits<double>::infinity();
  return std::max(0.0, spec_.budget.time_limit_s - elapsed_s());
}

bool AskTellTask::budget_exhausted() const {
  const Budget& b = spec_.budget;
  return finished_ || (b.max_evaluations >= 0 && evaluations() >= b.max_evaluations) || elapsed_s() >= b.time_limit_s;
}

Evaluation AskTellTask::evaluate(const Solution& x, bool with_objectives) {
  Evaluation e;
  if (finished_) {
    e.status = EvalStatus::OverBudget;
    e.message = "the session is finished; no more evaluations";
  } else if (budget_exhausted()) {
    refused_ = true;
    e.status = EvalStatus::OverBudget;
    const Budget& b = spec_.budget;
    e.message = b.max_evaluations >= 0 && evaluations() >= b.max_evaluations
                    ? "evaluation budget of " + std::to_string(b.max_evaluations) + " exhausted"
                    : "time budget of " + std::to_string(b.time_limit_s) + " s exhausted";
  } else {
    Objective& obj = problem_->objective();
    try {
      problem_->check(x);
      e.value = obj.evaluate(x);  // counted by the objective
      e.status = EvalStatus::Ok;
      if (with_objectives) e.objectives = require_finite(obj.details(x));
      if (!has_best_ || (result_.sense == Sense::Maximize ? e.value > best_value_ : e.value < best_value_)) {
        has_best_ = true;
        best_ = x;
        best_value_ = e.value;
        e.improved = true;
        const ProgressEvent pe{elapsed_s(), evaluations(), e.value};
        // Past 20000 events only those at least 1 ms apart (as execute_run keeps them).
        auto& pg = result_.progress;
        if (pg.size() < 20000 || pe.elapsed_s - pg.back().elapsed_s >= 1e-3) pg.push_back(pe);
        if (hook_) hook_(pe);
      }
    } catch (const InfeasibleSolution& ex) {
      obj.count_evaluation();  // an answered candidate costs budget, feasible or not
      ++infeasible_;
      e.status = EvalStatus::Infeasible;
      e.message = ex.what();
    } catch (const std::exception& ex) {
      e.status = EvalStatus::Error;
      e.message = std::string("evaluating the candidate failed: ") + ex.what();
    }
  }
  e.evaluations = evaluations();
  e.evaluations_left = evaluations_left();
  e.elapsed_s = elapsed_s();
  e.time_left_s = time_left_s();
  e.budget_exhausted = budget_exhausted();
  return e;
}

SolveSummary AskTellTask::summary(SolveStatus status, std::string message, bool keep_solution) const {
  SolveSummary s;
  s.status = status;
  s.message = std::move(message);
  s.wall_s = elapsed_s();
  s.evaluations = evaluations();
  s.segment_evaluations = problem_->objective().segment_evaluations() - segs0_;
  if (keep_solution && has_best_) s.solution = best_;
  s.stats = result_.stats;
  s.stats["infeasible_candidates"] = static_cast<double>(infeasible_);
  note_time_limit_overrun(s, spec_.budget);
  return s;
}

void AskTellTask::conclude(RunOutcome out) {
  // Counts and times before re-scoring (Problem::report may use the objective).
  result_.cpu_s = thread_cpu_s() - cpu0_ + extra_cpu_s_;
  rescore(*problem_, out);
  const SolveSummary& s = out.summary;
  result_.status = s.status;
  result_.message = s.message;
  result_.wall_s = s.wall_s;
  result_.evaluations = s.evaluations;
  result_.segment_evaluations = s.segment_evaluations;
  result_.stats = s.stats;
  result_.path_m = s.solution.depths_m;
  result_.params = s.solution.params;
  result_.solution_json = s.solution.empty() ? "" : solution_to_json(s.solution);
  result_.objectives = out.objectives;
  // The typed figures of a parameter run (yoyo_params), as execute_run records them.
  try {
    result_.study = param_study(*problem_, s.solution);
  } catch (const std::exception& e) {
    result_.message += std::string(result_.message.empty() ? "" : "; ") + "no study figures: " + e.what();
  }
  result_.finished = now_utc_iso();
  finished_ = true;
}

const RunResult& AskTellTask::finish(const std::optional<Solution>& final) {
  if (finished_) return result_;
  const bool out = refused_ || budget_exhausted();
  RunOutcome o;
  if (final) {
    o.summary = summary(out ? SolveStatus::Timeout : SolveStatus::Feasible, out ? "budget exhausted" : "", false);
    o.summary.solution = *final;
    if (final->empty()) {
      o.summary.status = SolveStatus::Invalid;
      o.summary.message = "the solver's final answer is empty";
    }
  } else if (has_best_) {
    o.summary = summary(out ? SolveStatus::Timeout : SolveStatus::Feasible,
                        std::string(out ? "budget exhausted; " : "") + "the best candidate evaluated", true);
  } else {
    o.summary = summary(out ? SolveStatus::Timeout : SolveStatus::Error,
                        infeasible_ > 0 ? "no feasible candidate evaluated (" + std::to_string(infeasible_) +
                                              " infeasible) and no final answer"
                                        : "no candidate evaluated and no final answer",
                        false);
  }
  conclude(std::move(o));
  return result_;
}

const RunResult& AskTellTask::abort(SolveStatus status, const std::string& message) {
  if (finished_) return result_;
  RunOutcome o;
  o.summary = summary(status, message, status == SolveStatus::Timeout);
  if (status == SolveStatus::Timeout && has_best_) o.summary.message += "; the best candidate evaluated is kept";
  conclude(std::move(o));
  return result_;
}

std::string AskTellTask::summary_json() const {
  RunOutcome run;
  SolveSummary& s = run.summary;
  s.status = result_.status;
  s.message = result_.message;
  if (!result_.solution_json.empty()) s.solution = solution_from_json(result_.solution_json);
  s.wall_s = result_.wall_s;
  s.evaluations = result_.evaluations;
  s.segment_evaluations = result_.segment_evaluations;
  s.stats = result_.stats;
  run.objectives = result_.objectives;
  return solve_json(*problem_, spec_.solver_spec, spec_.seed, run, json()).dump();
}

ResultsRecorder::ResultsRecorder(const std::string& db_path, std::shared_ptr<const Suite> suite)
    : db_(std::make_unique<Database>(db_path)), suite_(std::move(suite)) {}

ResultsRecorder::~ResultsRecorder() = default;

const std::string& ResultsRecorder::path() const { return db_->path(); }

bool ResultsRecorder::recorded(const std::string& key) {
  Stmt q(db_->handle(), "SELECT 1 FROM runs WHERE run_key = ?");
  q.bind(1, key);
  return q.step();
}

bool ResultsRecorder::record(const AskTellTask& task) {
  if (!task.finished()) throw std::logic_error("ResultsRecorder::record: the task is not finished");
  const TaskSpec& t = task.spec();
  if (experiment_ == 0) {
    Suite meta;
    if (suite_) {
      meta.name = suite_->name;
      meta.file = suite_->file;
      meta.seed = suite_->seed;
    } else {
      meta.name = "ask-tell";
      meta.seed = t.suite_seed;
    }
    experiment_ = db_->add_experiment(current_context(), meta, 1, 1);
  }
  Database::RunIds ids;
  ids.experiment = experiment_;
  ids.instance = db_->ensure_instance({*t.instance, t.instance_source});
  ids.solver = db_->ensure_solver(t.solver_spec);
  RunSpec rs;
  rs.problem = t.problem;
  rs.repetition = t.repetition;
  rs.seed = t.seed;
  rs.key = t.key;
  SuiteSolver sv;
  sv.spec = t.solver_spec;
  sv.budget = t.budget;
  return db_->insert_run(ids, rs, sv, task.result());
}

}  // namespace areabench::runner
