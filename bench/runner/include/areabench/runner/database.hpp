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

constexpr int kSchemaVersion = 1;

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
  std::set<std::string> finished_keys();

  struct RunIds {
    long long experiment = 0, instance = 0, solver = 0;
  };
  // Inserts the run, its objective values and its progress in one transaction.
  void insert_run(const RunIds& ids, const RunSpec& spec, const SuiteSolver& solver, const RunResult& r);

  void exec(const std::string& sql);
  sqlite3* handle() { return db_; }
  const std::string& path() const { return path_; }

 private:
  sqlite3* db_ = nullptr;
  std::string path_;
};

// A stored run with its instance and solver, as compare and report read them.
struct StoredRun {
  long long id = 0;
  std::string instance, instance_hash, instance_source, instance_json;
  long long instance_id = 0, experiment_id = 0;
  std::string problem, solver;
  double time_limit_s = std::numeric_limits<double>::infinity();  // the run's budget (inf: none)
  long long max_evaluations = -1;
  int repetition = 0;
  long long seed = 0;
  std::string status, message;
  double wall_s = 0, cpu_s = 0;
  long long evaluations = 0;
  std::vector<double> path_m;
  std::string objective, unit, sense;  // primary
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

std::vector<StoredRun> load_runs(Database& db, const RunFilter& filter = {});

// Experiment rows (provenance): one per `areabench run` invocation that ran something.
struct StoredExperiment {
  long long id = 0;
  std::string suite, suite_file, git_commit, build_type, compiler, host, cpu, date, command;
  long long suite_seed = 0;
  int cores = 0, jobs = 0, ranks = 0;
};
std::vector<StoredExperiment> load_experiments(Database& db);

}  // namespace areabench::runner
