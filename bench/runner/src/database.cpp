#include "areabench/runner/database.hpp"

#include <sqlite3.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "areabench/graph.hpp"
#include "areabench/params.hpp"
#include "sqlite_stmt.hpp"

namespace areabench::runner {

using json = nlohmann::json;

namespace {

const char* kSchema = R"SQL(
CREATE TABLE IF NOT EXISTS experiments (
  id INTEGER PRIMARY KEY,
  suite TEXT, suite_file TEXT, suite_seed INTEGER,
  git_commit TEXT, build_type TEXT, compiler TEXT, host TEXT, cpu TEXT, cores INTEGER,
  date TEXT, command TEXT, jobs INTEGER, ranks INTEGER);
CREATE TABLE IF NOT EXISTS instances (
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL, content_hash TEXT NOT NULL UNIQUE, source TEXT,
  nodes INTEGER, arcs INTEGER, paths TEXT, stages INTEGER, levels INTEGER, svp_points INTEGER,
  max_range_m REAL, json TEXT);
CREATE TABLE IF NOT EXISTS solver_configs (
  id INTEGER PRIMARY KEY, spec TEXT NOT NULL UNIQUE, name TEXT NOT NULL, params TEXT);
CREATE TABLE IF NOT EXISTS runs (
  id INTEGER PRIMARY KEY,
  run_key TEXT NOT NULL UNIQUE,
  experiment_id INTEGER NOT NULL REFERENCES experiments(id),
  instance_id INTEGER NOT NULL REFERENCES instances(id),
  problem TEXT NOT NULL,
  solver_id INTEGER NOT NULL REFERENCES solver_configs(id),
  repetition INTEGER NOT NULL, seed INTEGER NOT NULL,
  time_limit_s REAL, max_evaluations INTEGER,
  status TEXT NOT NULL, message TEXT,
  wall_s REAL, cpu_s REAL, evaluations INTEGER, segment_evaluations INTEGER,
  path_json TEXT, params_json TEXT, stats_json TEXT,
  objective TEXT, objective_value REAL, unit TEXT, sense TEXT,
  started TEXT, finished TEXT, rank INTEGER);
CREATE INDEX IF NOT EXISTS runs_by_instance ON runs(instance_id, problem, solver_id);
CREATE TABLE IF NOT EXISTS objective_values (
  run_id INTEGER NOT NULL REFERENCES runs(id) ON DELETE CASCADE,
  objective TEXT NOT NULL, value REAL, unit TEXT,
  PRIMARY KEY (run_id, objective));
CREATE TABLE IF NOT EXISTS progress (
  run_id INTEGER NOT NULL REFERENCES runs(id) ON DELETE CASCADE,
  seq INTEGER NOT NULL, time_s REAL, evaluations INTEGER, best_value REAL,
  PRIMARY KEY (run_id, seq));
)SQL";

// BEGIN IMMEDIATE takes the write lock up front, so busy_timeout applies and a concurrent writer
// waits; ROLLBACK on any exception.
class Transaction {
 public:
  explicit Transaction(Database& d) : d_(d) { d_.exec("BEGIN IMMEDIATE"); }
  void commit() { d_.exec("COMMIT"); done_ = true; }
  ~Transaction() {
    if (!done_) sqlite3_exec(d_.handle(), "ROLLBACK", nullptr, nullptr, nullptr);
  }

 private:
  Database& d_;
  bool done_ = false;
};

}  // namespace

Database::Database(const std::string& path, bool read_only) : path_(path) {
  if (read_only) {
    if (!std::filesystem::is_regular_file(path))
      throw std::invalid_argument("results database '" + path + "' does not exist (run `areabench run SUITE --db " + path + "` first)");
  } else {
    const auto parent = std::filesystem::path(path).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent);
  }
  const int flags = read_only ? SQLITE_OPEN_READONLY : (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  if (sqlite3_open_v2(path.c_str(), &db_, flags | SQLITE_OPEN_FULLMUTEX, nullptr) != SQLITE_OK) {
    const std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw std::runtime_error("cannot open results database '" + path + "': " + msg);
  }
  sqlite3_busy_timeout(db_, 120000);  // ms: a second writer waits up to 2 minutes
  try {
    if (!read_only) {
      exec("PRAGMA journal_mode=WAL");
      exec("PRAGMA synchronous=NORMAL");
    }
    exec("PRAGMA foreign_keys=ON");
    Stmt v(db_, "PRAGMA user_version");
    v.step();
    const long long ver = v.i64(0);
    if (ver != 0 && ver != kSchemaVersion)
      throw std::runtime_error("results database '" + path + "' has schema version " + std::to_string(ver) +
                               ", this areabench writes version " + std::to_string(kSchemaVersion));
    if (!read_only) {
      exec("BEGIN IMMEDIATE");
      exec(kSchema);
      exec("PRAGMA user_version=" + std::to_string(kSchemaVersion));
      exec("COMMIT");
    } else if (ver == 0) {
      throw std::invalid_argument("'" + path + "' is not an areabench results database (no schema)");
    }
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

Database::~Database() {
  if (db_) sqlite3_close(db_);
}

void Database::exec(const std::string& sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    std::string m = err ? err : "unknown error";
    sqlite3_free(err);
    throw std::runtime_error("sqlite (" + path_ + "): " + m);
  }
}

long long Database::add_experiment(const ExperimentContext& c, const Suite& s, int jobs, int ranks) {
  Transaction t(*this);
  Stmt q(db_, "INSERT INTO experiments(suite, suite_file, suite_seed, git_commit, build_type, compiler, host, cpu,"
              " cores, date, command, jobs, ranks) VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?)");
  q.bind(1, s.name).bind(2, s.file).bind(3, static_cast<long long>(s.seed)).bind(4, c.git_commit).bind(5, c.build_type)
      .bind(6, c.compiler).bind(7, c.host).bind(8, c.cpu).bind(9, c.cores).bind(10, c.date_utc).bind(11, c.command)
      .bind(12, jobs).bind(13, ranks);
  q.step();
  const long long id = sqlite3_last_insert_rowid(db_);
  t.commit();
  return id;
}

long long Database::ensure_instance(const SuiteInstance& si) {
  const Instance& I = si.instance;
  {
    Stmt q(db_, "SELECT id FROM instances WHERE content_hash = ?");
    q.bind(1, I.content_hash);
    if (q.step()) return q.i64(0);
  }
  Transaction t(*this);
  Stmt q(db_, "INSERT INTO instances(name, content_hash, source, nodes, arcs, paths, stages, levels, svp_points,"
              " max_range_m, json) VALUES (?,?,?,?,?,?,?,?,?,?,?)");
  q.bind(1, I.name).bind(2, I.content_hash).bind(3, si.source);
  try {
    const PathGraph g(I);
    q.bind(4, g.node_count()).bind(5, g.arc_count()).bind(6, g.path_count().str()).bind(7, g.stages())
        .bind(8, static_cast<int>(g.levels_m().size()));
  } catch (const std::exception&) {
    q.null(4).null(5).null(6).bind(7, I.stages()).null(8);
  }
  q.bind(9, static_cast<int>(I.svp.sigma_m_s.v.size())).bind(10, I.section.max_range_m).bind(11, I.raw_json);
  q.step();
  const long long id = sqlite3_last_insert_rowid(db_);
  t.commit();
  return id;
}

long long Database::ensure_solver(const std::string& spec) {
  {
    Stmt q(db_, "SELECT id FROM solver_configs WHERE spec = ?");
    q.bind(1, spec);
    if (q.step()) return q.i64(0);
  }
  const Spec s = parse_spec(spec);
  Transaction t(*this);
  Stmt q(db_, "INSERT INTO solver_configs(spec, name, params) VALUES (?,?,?)");
  q.bind(1, spec).bind(2, s.name).bind(3, json(s.values).dump());
  q.step();
  const long long id = sqlite3_last_insert_rowid(db_);
  t.commit();
  return id;
}

std::set<std::string> Database::finished_keys() {
  std::set<std::string> k;
  Stmt q(db_, "SELECT run_key FROM runs");
  while (q.step()) k.insert(q.text(0));
  return k;
}

void Database::insert_run(const RunIds& ids, const RunSpec& spec, const SuiteSolver& sv, const RunResult& r) {
  Transaction t(*this);
  Stmt q(db_, "INSERT INTO runs(run_key, experiment_id, instance_id, problem, solver_id, repetition, seed, time_limit_s,"
              " max_evaluations, status, message, wall_s, cpu_s, evaluations, segment_evaluations, path_json, params_json,"
              " stats_json, objective, objective_value, unit, sense, started, finished, rank)"
              " VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
  q.bind(1, spec.key).bind(2, ids.experiment).bind(3, ids.instance).bind(4, spec.problem).bind(5, ids.solver)
      .bind(6, spec.repetition).bind(7, static_cast<long long>(spec.seed)).bind(8, sv.budget.time_limit_s)
      .bind(9, sv.budget.max_evaluations).bind(10, r.status).bind(11, r.message).bind(12, r.wall_s).bind(13, r.cpu_s)
      .bind(14, r.evaluations).bind(15, r.segment_evaluations);
  if (r.path_m.empty()) q.null(16);
  else q.bind(16, json(r.path_m).dump());
  if (r.params.empty()) q.null(17);
  else q.bind(17, json(r.params).dump());
  q.bind(18, json(r.stats).dump()).bind(19, r.objective);
  if (r.has_value()) q.bind(20, r.value());
  else q.null(20);
  q.bind(21, r.unit).bind(22, r.sense).bind(23, r.started).bind(24, r.finished).bind(25, r.rank);
  q.step();
  const long long run_id = sqlite3_last_insert_rowid(db_);
  Stmt ov(db_, "INSERT OR REPLACE INTO objective_values(run_id, objective, value, unit) VALUES (?,?,?,?)");
  for (const auto& o : r.objectives) {
    ov.bind(1, run_id).bind(2, o.name).bind(3, o.value).bind(4, o.unit);
    ov.step();
    ov.reset();
  }
  Stmt pg(db_, "INSERT INTO progress(run_id, seq, time_s, evaluations, best_value) VALUES (?,?,?,?,?)");
  for (size_t i = 0; i < r.progress.size(); ++i) {
    const auto& e = r.progress[i];
    pg.bind(1, run_id).bind(2, static_cast<long long>(i)).bind(3, e.elapsed_s).bind(4, e.evaluations).bind(5, e.best_value);
    pg.step();
    pg.reset();
  }
  t.commit();
}

bool RunFilter::matches(const StoredRun& r) const {
  auto any = [](const auto& list, auto pred) {
    if (list.empty()) return true;
    for (const auto& x : list)
      if (pred(x)) return true;
    return false;
  };
  return any(instances, [&](const std::string& s) { return s == r.instance || (!s.empty() && r.instance_hash.rfind(s, 0) == 0); }) &&
         any(solvers, [&](const std::string& s) { return s == r.solver || s == r.solver.substr(0, r.solver.find(':')); }) &&
         any(problems, [&](const std::string& s) { return s == r.problem; }) &&
         any(experiments, [&](long long e) { return e == r.experiment_id; });
}

std::vector<StoredExperiment> load_experiments(Database& db) {
  std::vector<StoredExperiment> out;
  Stmt q(db.handle(), "SELECT id, suite, suite_file, suite_seed, git_commit, build_type, compiler, host, cpu, cores, date,"
                      " command, jobs, ranks FROM experiments ORDER BY id");
  while (q.step()) {
    StoredExperiment e;
    e.id = q.i64(0);
    e.suite = q.text(1);
    e.suite_file = q.text(2);
    e.suite_seed = q.i64(3);
    e.git_commit = q.text(4);
    e.build_type = q.text(5);
    e.compiler = q.text(6);
    e.host = q.text(7);
    e.cpu = q.text(8);
    e.cores = static_cast<int>(q.i64(9));
    e.date = q.text(10);
    e.command = q.text(11);
    e.jobs = static_cast<int>(q.i64(12));
    e.ranks = static_cast<int>(q.i64(13));
    out.push_back(std::move(e));
  }
  return out;
}

std::vector<StoredRun> load_runs(Database& db, const RunFilter& filter) {
  std::vector<StoredRun> out;
  std::map<long long, size_t> by_id;
  {
    Stmt q(db.handle(),
           "SELECT r.id, i.name, i.content_hash, i.source, i.json, i.id, r.problem, s.spec, r.repetition, r.seed, r.status,"
           " r.message, r.wall_s, r.cpu_s, r.evaluations, r.path_json, r.objective, r.unit, r.sense, r.objective_value,"
           " i.nodes, i.arcs, i.stages, i.levels, i.svp_points, i.paths, r.experiment_id, r.time_limit_s, r.max_evaluations"
           " FROM runs r JOIN instances i ON i.id = r.instance_id JOIN solver_configs s ON s.id = r.solver_id"
           " ORDER BY i.id, r.problem, s.id, r.repetition, r.id");
    while (q.step()) {
      StoredRun s;
      s.id = q.i64(0);
      s.instance = q.text(1);
      s.instance_hash = q.text(2);
      s.instance_source = q.text(3);
      s.instance_json = q.text(4);
      s.instance_id = q.i64(5);
      s.problem = q.text(6);
      s.solver = q.text(7);
      s.repetition = static_cast<int>(q.i64(8));
      s.seed = q.i64(9);
      s.status = q.text(10);
      s.message = q.text(11);
      s.wall_s = q.dbl(12);
      s.cpu_s = q.dbl(13);
      s.evaluations = q.i64(14);
      if (!q.is_null(15)) s.path_m = json::parse(q.text(15)).get<std::vector<double>>();
      s.objective = q.text(16);
      s.unit = q.text(17);
      s.sense = q.text(18);
      s.has_value = !q.is_null(19);
      s.value = q.dbl(19);
      s.nodes = q.i64(20);
      s.arcs = q.i64(21);
      s.stages = q.i64(22);
      s.levels = q.i64(23);
      s.svp_points = q.i64(24);
      s.paths = q.text(25);
      s.experiment_id = q.i64(26);
      if (!q.is_null(27)) s.time_limit_s = q.dbl(27);
      if (!q.is_null(28)) s.max_evaluations = q.i64(28);
      if (!filter.matches(s)) continue;
      by_id[s.id] = out.size();
      out.push_back(std::move(s));
    }
  }
  {
    Stmt q(db.handle(), "SELECT run_id, objective, value, unit FROM objective_values ORDER BY rowid");
    while (q.step()) {
      auto it = by_id.find(q.i64(0));
      if (it != by_id.end()) out[it->second].objectives.push_back({q.text(1), q.dbl(2), q.text(3)});
    }
  }
  {
    Stmt q(db.handle(), "SELECT run_id, time_s, evaluations, best_value FROM progress ORDER BY run_id, seq");
    while (q.step()) {
      auto it = by_id.find(q.i64(0));
      if (it != by_id.end()) out[it->second].progress.push_back({q.dbl(1), q.i64(2), q.dbl(3)});
    }
  }
  return out;
}

}  // namespace areabench::runner
