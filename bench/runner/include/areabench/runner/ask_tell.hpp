#pragma once
// Ask-tell evaluation sessions: a solver that lives outside the binary (a Python optimizer, a
// process over a pipe, docs/protocol/README.md) asks areabench to score candidates one at a time
// and finally names its answer. The library counts the evaluations, enforces the budget, records
// the anytime curve and produces the same RunResult as a built-in solver's run (re-scored by the
// shared objective code), recorded in the results database exactly as `areabench run` records
// one (same tables: `compare` and `report` show it beside the built-in solvers).
//
//   auto suite = std::make_shared<const Suite>(load_suite("instances/suites/byo-smoke.json"));
//   auto db = std::make_shared<ResultsRecorder>("results/areabench.sqlite", suite);
//   for (const TaskSpec& t : suite_tasks(suite, "my_es", "0.1")) {
//     if (db->recorded(t.key)) continue;                 // resume
//     AskTellTask task(t, "my_es", "0.1");
//     while (!task.budget_exhausted()) {
//       const Evaluation e = task.evaluate(candidate());  // depths z0..zN, or params
//       ...                                               // e.status, e.value
//     }
//     task.finish();                                      // best so far; or finish(x)
//     db->record(task);
//   }
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "areabench/instance.hpp"
#include "areabench/problem.hpp"
#include "areabench/protocol.hpp"
#include "areabench/runner/execute.hpp"
#include "areabench/runner/suite.hpp"
#include "areabench/solver.hpp"

namespace areabench::runner {

class Database;

// The solver_configs spec of an external solver: "NAME", or "NAME:version=VERSION" when a
// version is given (each version is its own configuration in compare). NAME: letters, digits,
// '_', '-', '.', starting with a letter, not a registered solver's name; VERSION: letters,
// digits, '_', '-', '.', '+'. Throws std::invalid_argument saying which rule is broken.
std::string external_solver_spec(const std::string& name, const std::string& version);

// One task: what a built-in solver's run of a suite would get.
struct TaskSpec {
  std::shared_ptr<const Instance> instance;
  std::string instance_source;  // file path or generate:FAMILY/SEED/INDEX
  std::string problem;          // canonical problem spec
  Budget budget;
  std::uint64_t seed = 1;       // < 2^63
  int repetition = 0;
  std::uint64_t suite_seed = 1;
  std::string solver_spec;      // external_solver_spec(name, version)
  std::string key;              // run key (resume identity), as `areabench run` forms it
  double hard_limit_s = 0;      // the suite's hard limit for the run (0: none)
};

// The tasks (instance x problem x repetition) of a suite for the external solver NAME/VERSION:
// budget, repetitions, seeds and run keys come from the suite's {"external": ...} entry of that
// name when it has one, else from the suite's own budget and repetitions. The instances are
// shared with `suite` (kept alive by the TaskSpecs).
std::vector<TaskSpec> suite_tasks(const std::shared_ptr<const Suite>& suite, const std::string& name,
                                  const std::string& version);

enum class EvalStatus {
  Ok,          // scored: value (and objectives when asked)
  Infeasible,  // breaks a constraint (message says which); counted as an evaluation, no value
  OverBudget,  // refused: the evaluation or time budget is exhausted (not counted)
  Error,       // the objective failed numerically for this candidate (message); counted
};
const char* to_string(EvalStatus s);  // "ok", "infeasible", "over_budget", "error"

struct Evaluation {
  EvalStatus status = EvalStatus::Error;
  double value = 0;                        // primary objective, its unit (Ok only)
  std::vector<ObjectiveValue> objectives;  // objective().details(x) when asked (Ok only; not counted)
  std::string message;
  bool improved = false;                   // became the best so far
  long long evaluations = 0;               // counted so far, this one included
  long long evaluations_left = -1;         // -1: no evaluation budget
  double elapsed_s = 0;                    // since the session started, s
  double time_left_s = 0;                  // +inf: no time budget
  bool budget_exhausted = false;           // after this evaluation
};

class AskTellTask {
 public:
  // Builds the problem (the run protocol: a problem that does not apply is std::invalid_argument,
  // a bad spec too). The session's clock starts when the constructor returns.
  AskTellTask(const TaskSpec& spec, std::string solver_name, std::string solver_version = "");
  // A task outside any suite (`solve --external`): key "" unless recorded (then a key of the
  // run-key form with suite seed = seed, repetition 0).
  AskTellTask(const Instance& inst, const std::string& problem_spec, const Budget& budget, std::uint64_t seed,
              std::string solver_name, std::string solver_version = "");
  ~AskTellTask();
  AskTellTask(const AskTellTask&) = delete;
  AskTellTask& operator=(const AskTellTask&) = delete;

  const TaskSpec& spec() const { return spec_; }
  Problem& problem() { return *problem_; }
  const std::string& solver_name() const { return name_; }
  const std::string& solver_version() const { return version_; }

  // x: depths z0..zN in metres (path problems) or the parameter values in the order of
  // ParamProblem::variables(). Policy problems take a Solution with policy_json.
  Solution to_solution(const std::vector<double>& x) const;
  Evaluation evaluate(const Solution& x, bool with_objectives = false);
  Evaluation evaluate(const std::vector<double>& x, bool with_objectives = false) {
    return evaluate(to_solution(x), with_objectives);
  }

  bool budget_exhausted() const;
  long long evaluations() const;
  long long evaluations_left() const;  // -1: unlimited
  double elapsed_s() const;
  double time_left_s() const;          // +inf: unlimited
  bool has_best() const { return has_best_; }
  const Solution& best() const { return best_; }
  double best_value() const { return best_value_; }
  const std::vector<ProgressEvent>& progress() const { return result_.progress; }
  // Called at every improvement of the best so far (the runner's live anytime stream).
  void set_progress_hook(ProgressHook hook) { hook_ = std::move(hook); }

  // Ends the session with the solver's answer (`final`), or without one with the best feasible
  // candidate evaluated. The answer is re-scored by Problem::report (protocol.hpp): status
  // invalid when it breaks a constraint, timeout when the budget was exhausted, feasible
  // otherwise (an external solver's optimality is never taken on its word), error when there is
  // no answer and no feasible candidate. Idempotent: a second call returns the first result.
  const RunResult& finish(const std::optional<Solution>& final = std::nullopt);
  // Ends the session without the solver's answer: timeout keeps the best so far (re-scored),
  // error and invalid keep no solution. The message says why (a killed process, its stderr).
  const RunResult& abort(SolveStatus status, const std::string& message);
  bool finished() const { return finished_; }
  const RunResult& result() const { return result_; }

  // Extra figures for the result's stats (e.g. the process's exit code), and CPU time spent
  // outside this thread (a child process), added to cpu_s.
  void add_stat(const std::string& key, double value) { result_.stats[key] = value; }
  void add_cpu_s(double s) {
    if (finished_) result_.cpu_s += s;
    else extra_cpu_s_ += s;
  }
  // Appends "; note" to the finished result's message.
  void add_note(const std::string& note) { result_.message += (result_.message.empty() ? "" : "; ") + note; }

  // The `solve --json` object of the finished session (solver = the external spec, problem,
  // instance, seed, status, message, path_m, return_path_m, params, objectives, wall_s,
  // evaluations, segment_evaluations, stats), as JSON text.
  std::string summary_json() const;

 private:
  void start();
  SolveSummary summary(SolveStatus status, std::string message, bool keep_solution) const;
  void conclude(RunOutcome out);

  TaskSpec spec_;
  std::string name_, version_;
  std::unique_ptr<Problem> problem_;
  std::chrono::steady_clock::time_point t0_;
  double cpu0_ = 0, extra_cpu_s_ = 0;
  long long evals0_ = 0, segs0_ = 0;
  bool has_best_ = false, finished_ = false, refused_ = false;
  Solution best_;
  double best_value_ = 0;
  ProgressHook hook_;
  RunResult result_;
  long long infeasible_ = 0;
};

// Writes finished sessions into a results database, as `areabench run` writes its runs: an
// experiments row (this process, written with the first recorded run), the instance, the
// solver configuration (the external spec), the run with its objective values and progress.
class ResultsRecorder {
 public:
  // suite: the suite the tasks come from (experiments.suite / suite_file / suite_seed); null
  // for single tasks (suite "ask-tell"). Throws std::invalid_argument for a database that cannot
  // be opened (message names the file).
  ResultsRecorder(const std::string& db_path, std::shared_ptr<const Suite> suite = nullptr);
  ~ResultsRecorder();
  // Whether a run with this key is already in the database (resume).
  bool recorded(const std::string& key);
  // Records a finished task; false when its key was recorded first (by another process).
  // Throws std::logic_error for a task that is not finished.
  bool record(const AskTellTask& task);
  const std::string& path() const;
  long long experiment_id() const { return experiment_; }

 private:
  std::unique_ptr<Database> db_;
  std::shared_ptr<const Suite> suite_;
  long long experiment_ = 0;
};

}  // namespace areabench::runner
