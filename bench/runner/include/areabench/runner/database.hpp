#pragma once
// The SQLite results database (schema in bench/runner/README.md). WAL journal, one transaction
// per finished run (a crash or kill loses at most the runs in progress), busy_timeout so a second
// writer waits instead of failing.
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "areabench/runner/context.hpp"
#include "areabench/runner/execute.hpp"
#include "areabench/runner/suite.hpp"

struct sqlite3;

namespace areabench::runner {

// PRAGMA user_version of the schema this build writes. Version 1 (no runs.solution_json, no
// claims) is upgraded on a read-write open and read as it is on a read-only one.
constexpr int kSchemaVersion = 2;

// Which recorded runs a resume runs again (bench/runner/README.md, "Resume and statuses"):
// env-error always; with `errors` (`run --retry-errors`) also error and a timeout whose solve
// never started (killed in problem set-up). Every other status is final.
struct RetryPolicy {
  bool errors = false;
};
// The runner's message for a run killed before solve() started (a timeout of the set-up).
inline constexpr const char* kSetupKilledNote = "of problem set-up (the solve never started)";
bool should_retry(const std::string& status, const std::string& message, const RetryPolicy& policy);

class Database {
 public:
  // Opens (read_only = false: creates, with parent folders, and migrates) the database at path.
  // Throws std::runtime_error naming the file when it cannot be opened or is not an areabench db.
  explicit Database(const std::string& path, bool read_only = false);
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  long long add_experiment(const ExperimentContext& c, const Suite& s, int jobs, int ranks);
  long long ensure_instance(const SuiteInstance& i);
  long long ensure_solver(const std::string& canonical_spec);
  // Every recorded run: run_key -> (status, message).
  std::map<std::string, std::pair<std::string, std::string>> recorded_runs();

  struct RunIds {
    long long experiment = 0, instance = 0, solver = 0;
  };
  // Inserts the run, its objective values and its progress in one transaction and drops its
  // claim. A recorded row of the key that `retry` retries is replaced (with its objective values
  // and progress). false (nothing written): another process recorded the same run key first.
  bool insert_run(const RunIds& ids, const RunSpec& spec, const SuiteSolver& solver, const RunResult& r,
                  const RetryPolicy& retry = {});
  // Claims a run key for this process before running it, atomically (BEGIN IMMEDIATE): false if
  // the run is already recorded or claimed by another live process (a claim of a dead process on
  // this host is taken over). Two `areabench run` on one database thus never run a key twice.
  // A recorded run that `retry` retries counts as not recorded.
  bool claim(const std::string& run_key, const RetryPolicy& retry = {});
  int version() const { return version_; }   // PRAGMA user_version as opened

  void exec(const std::string& sql);
  sqlite3* handle() { return db_; }
  const std::string& path() const { return path_; }

 private:
  sqlite3* db_ = nullptr;
  std::string path_;
  int version_ = kSchemaVersion;
};

// A stored run with its instance and solver, as compare and report read them.
struct StoredRun {
  long long id = 0;
  // `instance` is the stored name, made unique by load_runs(): two instances of one name but
  // different content get " [first 8 hex digits of the content hash]" appended.
  std::string instance, instance_hash, instance_source, instance_json;
  // The stored instance parsed by parse_instance() (the only reader of instance JSON), shared
  // by the runs of one instance; best_known and the report's maps come from here.
  std::shared_ptr<const Instance> parsed;
  long long instance_id = 0, experiment_id = 0;
  std::string problem, solver;
  double time_limit_s = std::numeric_limits<double>::infinity();  // the run's budget (inf: none)
  long long max_evaluations = -1;
  int repetition = 0;
  long long seed = 0;
  SolveStatus status = SolveStatus::Error;
  bool env_error = false;  // status Error recorded as env-error (execute.hpp)
  std::string message;
  double wall_s = 0, cpu_s = 0;
  long long evaluations = 0;
  std::vector<double> path_m;
  std::vector<double> params;              // IntegerReal solutions (yoyo_params: {p, gamma})
  std::map<std::string, double> stats;     // solver-specific figures
  // yoyo_params: the points scored and the tracks flown (runs.study_json; for a run recorded
  // before that column, the points from the legacy stats keys "f(p=..,gamma=..)", no tracks).
  ParamStudy study;
  std::string solution_json;           // runs.solution_json ("" for none or a version-1 database)
  std::string objective, unit;  // primary
  Sense sense = Sense::Maximize;
  bool has_value = false;
  double value = 0;                    // primary objective value
  std::vector<ObjectiveValue> objectives;  // as problem->report() gave them, primary first
  std::vector<ProgressEvent> progress;
  // Instance size figures.
  long long nodes = 0, arcs = 0, stages = 0, levels = 0, svp_points = 0;
  std::string paths;
};

// Which runs to load; an empty list matches everything. Instance: name or content-hash prefix;
// solver: the canonical spec ("lookback:n=2") or the bare name ("lookback", every configuration).
struct RunFilter {
  std::vector<std::string> instances, solvers, problems;
  std::vector<long long> experiments;
  bool matches(const StoredRun& r) const;
  bool empty() const { return instances.empty() && solvers.empty() && problems.empty() && experiments.empty(); }
};

// Every run matching the filter, with its instance. Throws InputError naming the database and the
// instance when a stored instance no longer loads (e.g. its CSV file moved), never a silently
// partial result.
std::vector<StoredRun> load_runs(Database& db, const RunFilter& filter = {});

// Experiment rows (provenance): one per `areabench run` invocation that ran something.
struct StoredExperiment {
  long long id = 0;
  std::string suite, suite_file, git_commit, build_type, compiler, host, cpu, date, command;
  std::string load_avg;  // "1-min 5-min 15-min" when the run started; "" in databases before it was recorded
  long long suite_seed = 0;
  int cores = 0, jobs = 0, ranks = 0;
};
std::vector<StoredExperiment> load_experiments(Database& db);

}  // namespace areabench::runner
