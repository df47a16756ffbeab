#include "areabench/runner/database.hpp"

#include <sqlite3.h>

#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <signal.h>
#include <unistd.h>

#include <cerrno>

#include "areabench/errors.hpp"
#include "areabench/graph.hpp"
#include "areabench/instance.hpp"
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
  date TEXT, command TEXT, jobs INTEGER, ranks INTEGER, load_avg TEXT);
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
  started TEXT, finished TEXT, rank INTEGER, solution_json TEXT, study_json TEXT);
CREATE TABLE IF NOT EXISTS claims (
  run_key TEXT PRIMARY KEY, host TEXT NOT NULL, pid INTEGER NOT NULL, claimed TEXT NOT NULL);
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

namespace {

// The tables this program owns; a database holding any other table belongs to someone else.
const std::set<std::string> kTables = {"experiments", "instances", "solver_configs", "runs", "objective_values",
                                       "progress", "claims"};

// Version 1 -> 2: runs.solution_json (the full Solution) and the claims table.
const char* kMigrate1to2 = R"SQL(
ALTER TABLE runs ADD COLUMN solution_json TEXT;
CREATE TABLE IF NOT EXISTS claims (
  run_key TEXT PRIMARY KEY, host TEXT NOT NULL, pid INTEGER NOT NULL, claimed TEXT NOT NULL);
)SQL";

// experiments.load_avg (the 1-, 5- and 15-minute load averages when the run started, for the
// report's provenance) is an additive column: added to a database that lacks it, read as "" there.
bool has_column(sqlite3* db, const std::string& table, const std::string& column) {
  Stmt q(db, ("PRAGMA table_info(" + table + ")").c_str());
  while (q.step())
    if (q.text(1) == column) return true;
  return false;
}

std::string host_name() {
  char buf[256] = {0};
  if (gethostname(buf, sizeof buf - 1) != 0) return "?";
  return buf;
}

}  // namespace

Database::Database(const std::string& path, bool read_only) : path_(path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(path, ec) && !fs::is_regular_file(path, ec))
    throw std::invalid_argument("results database '" + path + "' is not a regular file");
  if (read_only) {
    if (!fs::is_regular_file(path, ec))
      throw std::invalid_argument("results database '" + path + "' does not exist (run `areabench run SUITE --db " + path + "` first)");
  } else {
    const auto parent = fs::path(path).parent_path();
    if (!parent.empty()) fs::create_directories(parent);
  }
  // Read-only: a WAL database in a folder we cannot write (no -shm can be created) opens only as
  // immutable; try the normal read-only open first, then that.
  auto open = [&](const std::string& uri, int flags) {
    const int rc = sqlite3_open_v2(uri.c_str(), &db_, flags | SQLITE_OPEN_URI | SQLITE_OPEN_FULLMUTEX, nullptr);
    if (rc != SQLITE_OK) {
      const std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
      sqlite3_close(db_);
      db_ = nullptr;
      throw std::invalid_argument("cannot open results database '" + path + "': " + msg);
    }
    sqlite3_extended_result_codes(db_, 1);
  };
  std::string uri_path;  // percent-encode what a file: URI treats specially
  for (char c : path) {
    if (c == '%' || c == '?' || c == '#') {
      uri_path += fmt::format("%{:02X}", static_cast<unsigned char>(c));
    } else {
      uri_path += c;
    }
  }
  const std::string base = "file:" + uri_path;
  open(read_only ? base + "?mode=ro" : base, read_only ? SQLITE_OPEN_READONLY : (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE));
  sqlite3_busy_timeout(db_, 120000);  // ms: a second writer waits up to 2 minutes
  try {
    // The first read of the header: "file is not a database" shows up here.
    long long ver = 0;
    std::set<std::string> tables;
    auto read_header = [&] {
      tables.clear();
      Stmt v(db_, "PRAGMA user_version");
      v.step();
      ver = v.i64(0);
      Stmt t(db_, "SELECT name FROM sqlite_master WHERE type = 'table' AND name NOT LIKE 'sqlite_%'");
      while (t.step()) tables.insert(t.text(0));
    };
    try {
      read_header();
    } catch (const std::exception&) {
      const int code = sqlite3_extended_errcode(db_);
      if (read_only && (code & 0xff) == SQLITE_CANTOPEN) {  // WAL without a writable -shm
        sqlite3_close(db_);
        db_ = nullptr;
        open(base + "?mode=ro&immutable=1", SQLITE_OPEN_READONLY);
        read_header();
      } else if ((code & 0xff) == SQLITE_NOTADB) {
        throw std::invalid_argument("'" + path + "' is not an SQLite database (expected an areabench results database)");
      } else {
        throw;
      }
    }
    std::string foreign;
    for (const auto& t : tables)
      if (!kTables.count(t)) foreign += (foreign.empty() ? "" : ", ") + t;
    if (!foreign.empty())
      throw std::invalid_argument("'" + path + "' is an SQLite database of another program (tables: " + foreign +
                                  "); areabench adds its tables only to a new or an areabench database");
    if (ver == 0 && !tables.empty())
      throw std::invalid_argument("'" + path + "' has areabench-like tables but no schema version (PRAGMA user_version = 0)");
    if (ver != 0 && ver != 1 && ver != kSchemaVersion)
      throw std::invalid_argument("results database '" + path + "' has schema version " + std::to_string(ver) +
                                  "; this areabench reads and writes version " + std::to_string(kSchemaVersion) +
                                  " (and upgrades version 1)");
    if (read_only && ver == 0)
      throw std::invalid_argument("'" + path + "' is not an areabench results database (empty: no schema)");
    if (ver != 0) {  // a dropped table is reported on open, not as an SQL error later
      std::string missing;
      for (const auto& t : kTables)
        if (!tables.count(t) && !(t == "claims" && ver == 1)) missing += (missing.empty() ? "" : ", ") + t;
      if (!missing.empty())
        throw std::invalid_argument("results database '" + path + "' lacks the table(s) " + missing +
                                    " of schema version " + std::to_string(ver) + " (the database was edited or damaged)");
    }
    // Damaged pages are reported on open, not half-way through compare.
    {
      Stmt qc(db_, "PRAGMA quick_check(5)");
      std::string problems;
      while (qc.step())
        if (qc.text(0) != "ok") problems += (problems.empty() ? "" : "; ") + qc.text(0);
      if (!problems.empty())
        throw std::invalid_argument("results database '" + path + "' is damaged (PRAGMA quick_check: " + problems + ")");
    }
    exec("PRAGMA foreign_keys=ON");
    if (!read_only && sqlite3_db_readonly(db_, "main") == 1)  // SQLite fell back to read-only
      throw std::invalid_argument("results database '" + path +
                                  "': expected a writable file, it is read-only (file mode, a read-only mount or chattr +i)");
    if (!read_only) {
      exec("PRAGMA journal_mode=WAL");
      exec("PRAGMA synchronous=NORMAL");
      Transaction t(*this);
      Stmt v(db_, "PRAGMA user_version");  // again, under the write lock: another process may have migrated
      v.step();
      const long long now = v.i64(0);
      if (now == 0) {
        exec(kSchema);
      } else if (now == 1) {
        exec(kMigrate1to2);
      }
      if (!has_column(db_, "experiments", "load_avg")) exec("ALTER TABLE experiments ADD COLUMN load_avg TEXT");
      // runs.study_json (param_study.hpp: the typed grid and tracks of yoyo_params runs), additive.
      if (!has_column(db_, "runs", "study_json")) exec("ALTER TABLE runs ADD COLUMN study_json TEXT");
      exec("PRAGMA user_version=" + std::to_string(kSchemaVersion));
      t.commit();
      version_ = kSchemaVersion;
    } else {
      version_ = static_cast<int>(ver);
    }
  } catch (const std::runtime_error& e) {
    const int code = sqlite3_extended_errcode(db_) & 0xff;
    sqlite3_close(db_);
    db_ = nullptr;
    if (code == SQLITE_NOTADB)
      throw std::invalid_argument("'" + path + "' is not an SQLite database (expected an areabench results database)");
    if (code == SQLITE_CORRUPT)
      throw std::invalid_argument("results database '" + path + "' is damaged: " + e.what());
    throw;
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
    const std::string m = err ? err : "unknown error";
    sqlite3_free(err);
    sqlite_error(db_, sql, m.c_str());
  }
}

long long Database::add_experiment(const ExperimentContext& c, const Suite& s, int jobs, int ranks) {
  Transaction t(*this);
  Stmt q(db_, "INSERT INTO experiments(suite, suite_file, suite_seed, git_commit, build_type, compiler, host, cpu,"
              " cores, date, command, jobs, ranks, load_avg) VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
  q.bind(1, s.name).bind(2, s.file).bind(3, static_cast<long long>(s.seed)).bind(4, c.git_commit).bind(5, c.build_type)
      .bind(6, c.compiler).bind(7, c.host).bind(8, c.cpu).bind(9, c.cores).bind(10, c.date_utc).bind(11, c.command)
      .bind(12, jobs).bind(13, ranks).bind(14, c.load_avg);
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

std::map<std::string, std::pair<std::string, std::string>> Database::recorded_runs() {
  std::map<std::string, std::pair<std::string, std::string>> k;
  Stmt q(db_, "SELECT run_key, status, message FROM runs");
  while (q.step()) k[q.text(0)] = {q.text(1), q.text(2)};
  return k;
}

bool should_retry(const std::string& status, const std::string& message, const RetryPolicy& policy) {
  if (status == kEnvErrorStatus) return true;
  if (!policy.errors) return false;
  return status == to_string(SolveStatus::Error) ||
         (status == to_string(SolveStatus::Timeout) && message.find(kSetupKilledNote) != std::string::npos);
}

namespace {
// The recorded row of `key`, if any: true and its status and message.
bool recorded(Database& d, const std::string& key, std::string& status, std::string& message) {
  Stmt q(d.handle(), "SELECT status, message FROM runs WHERE run_key = ?");
  q.bind(1, key);
  if (!q.step()) return false;
  status = q.text(0);
  message = q.text(1);
  return true;
}
}  // namespace

bool Database::insert_run(const RunIds& ids, const RunSpec& spec, const SuiteSolver& sv, const RunResult& r,
                          const RetryPolicy& retry) {
  Transaction t(*this);
  {
    std::string status, message;
    if (recorded(*this, spec.key, status, message)) {
      if (!should_retry(status, message, retry)) return false;
      Stmt del(db_, "DELETE FROM runs WHERE run_key = ?");  // cascades to objective_values, progress
      del.bind(1, spec.key);
      del.step();
    }
  }
  Stmt q(db_, "INSERT INTO runs(run_key, experiment_id, instance_id, problem, solver_id, repetition, seed, time_limit_s,"
              " max_evaluations, status, message, wall_s, cpu_s, evaluations, segment_evaluations, path_json, params_json,"
              " stats_json, objective, objective_value, unit, sense, started, finished, rank, solution_json, study_json)"
              " VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?) ON CONFLICT(run_key) DO NOTHING");
  q.bind(1, spec.key).bind(2, ids.experiment).bind(3, ids.instance).bind(4, spec.problem).bind(5, ids.solver)
      .bind(6, spec.repetition).bind(7, static_cast<long long>(spec.seed)).bind(8, sv.budget.time_limit_s)
      .bind(9, sv.budget.max_evaluations).bind(10, status_text(r.status, r.env_error)).bind(11, r.message).bind(12, r.wall_s).bind(13, r.cpu_s)
      .bind(14, r.evaluations).bind(15, r.segment_evaluations);
  if (r.path_m.empty()) q.null(16);
  else q.bind(16, json(r.path_m).dump());
  if (r.params.empty()) q.null(17);
  else q.bind(17, json(r.params).dump());
  q.bind(18, json(r.stats).dump()).bind(19, r.objective);
  if (r.has_value()) q.bind(20, r.value());
  else q.null(20);
  q.bind(21, r.unit).bind(22, std::string(to_string(r.sense))).bind(23, r.started).bind(24, r.finished).bind(25, r.rank);
  if (r.solution_json.empty()) q.null(26);
  else q.bind(26, r.solution_json);
  const std::string study = study_to_json(r.study);
  if (study.empty()) q.null(27);
  else q.bind(27, study);
  q.step();
  if (sqlite3_changes(db_) == 0) return false;  // another process recorded this run first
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
  Stmt rel(db_, "DELETE FROM claims WHERE run_key = ?");
  rel.bind(1, spec.key);
  rel.step();
  t.commit();
  return true;
}

bool Database::claim(const std::string& run_key, const RetryPolicy& retry) {
  static const std::string host = host_name();
  const long long pid = static_cast<long long>(getpid());
  Transaction t(*this);
  {
    std::string status, message;
    if (recorded(*this, run_key, status, message) && !should_retry(status, message, retry))
      return false;  // finished (by another process since we looked)
  }
  {
    Stmt q(db_, "SELECT host, pid FROM claims WHERE run_key = ?");
    q.bind(1, run_key);
    if (q.step()) {
      const std::string h = q.text(0);
      const long long p = q.i64(1);
      if (h == host && p == pid) return true;
      // A claim of a live process (or of another host, which we cannot check) stands; a claim
      // of a dead process on this host (killed runner) is taken over.
      if (h != host || ::kill(static_cast<pid_t>(p), 0) == 0 || errno == EPERM) return false;
    }
  }
  Stmt q(db_, "INSERT OR REPLACE INTO claims(run_key, host, pid, claimed) VALUES (?,?,?,?)");
  q.bind(1, run_key).bind(2, host).bind(3, pid).bind(4, now_utc_iso());
  q.step();
  t.commit();
  return true;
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
  const bool load = has_column(db.handle(), "experiments", "load_avg");
  const std::string sql = std::string("SELECT id, suite, suite_file, suite_seed, git_commit, build_type, compiler, host, cpu,"
                                      " cores, date, command, jobs, ranks") +
                          (load ? ", load_avg" : "") + " FROM experiments ORDER BY id";
  Stmt q(db.handle(), sql.c_str());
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
    if (load) e.load_avg = q.text(14);
    out.push_back(std::move(e));
  }
  return out;
}

std::vector<StoredRun> load_runs(Database& db, const RunFilter& filter) {
  std::vector<StoredRun> out;
  std::map<long long, size_t> by_id;
  {
    const std::string sql =
           "SELECT r.id, i.name, i.content_hash, i.source, i.json, i.id, r.problem, s.spec, r.repetition, r.seed, r.status,"
           " r.message, r.wall_s, r.cpu_s, r.evaluations, r.path_json, r.objective, r.unit, r.sense, r.objective_value,"
           " i.nodes, i.arcs, i.stages, i.levels, i.svp_points, i.paths, r.experiment_id, r.time_limit_s, r.max_evaluations,"
           " r.params_json, r.stats_json, " +
           std::string(db.version() >= 2 ? "r.solution_json" : "NULL") + ", " +
           std::string(has_column(db.handle(), "runs", "study_json") ? "r.study_json" : "NULL") +
           " FROM runs r JOIN instances i ON i.id = r.instance_id JOIN solver_configs s ON s.id = r.solver_id"
           " ORDER BY i.id, r.problem, s.id, r.repetition, r.id";
    Stmt q(db.handle(), sql.c_str());
    // A stored JSON column of this row, or InputError naming the row (an edited or damaged database).
    auto stored = [&](int col, const char* column, json::value_t type) {
      json j = json::parse(q.text(col), nullptr, false);
      if (j.is_null()) return json(type);
      if (j.is_discarded() || j.type() != type)
        throw InputError(db.path(), std::string("runs.") + column + " (run id " + std::to_string(q.i64(0)) + ")",
                         std::string("the JSON ") + (type == json::value_t::array ? "array" : "object") +
                             " areabench stores there (the database was edited or damaged), got '" + q.text(col).substr(0, 60) + "'");
      return j;
    };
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
      s.status = parse_status_text(q.text(10), s.env_error);
      s.message = q.text(11);
      s.wall_s = q.dbl(12);
      s.cpu_s = q.dbl(13);
      s.evaluations = q.i64(14);
      if (!q.is_null(15)) {
        for (const auto& v : stored(15, "path_json", json::value_t::array)) {
          if (!v.is_number())
            throw InputError(db.path(), "runs.path_json (run id " + std::to_string(s.id) + ")", "an array of depths (numbers, m)");
          s.path_m.push_back(v.get<double>());
        }
      }
      s.objective = q.text(16);
      s.unit = q.text(17);
      s.sense = sense_from_string(q.text(18));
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
      if (!q.is_null(29)) {  // JSON has no inf: a null element (gamma = inf) comes back as +inf
        const json pj = stored(29, "params_json", json::value_t::array);
        for (const auto& v : pj) s.params.push_back(v.is_number() ? v.get<double>() : HUGE_VAL);
      }
      if (!q.is_null(30)) {
        const json sj = stored(30, "stats_json", json::value_t::object);
        for (const auto& [k, v] : sj.items()) s.stats[k] = v.is_number() ? v.get<double>() : std::nan("");
      }
      s.solution_json = q.text(31);
      if (!q.is_null(32)) {
        try {
          s.study = study_from_json(q.text(32));
        } catch (const std::runtime_error& e) {
          throw InputError(db.path(), "runs.study_json (run id " + std::to_string(s.id) + ")",
                           std::string("the study JSON areabench stores there (the database was edited or damaged): ") + e.what());
        }
      } else {
        s.study = study_from_legacy_stats(s.stats);  // a run recorded before study_json
      }
      if (!filter.matches(s)) continue;
      by_id[s.id] = out.size();
      out.push_back(std::move(s));
    }
  }
  // One parse per stored instance; names shared by different contents are disambiguated.
  std::map<long long, std::shared_ptr<const Instance>> parsed;
  std::map<std::string, std::set<std::string>> hashes_of;
  for (auto& r : out) {
    hashes_of[r.instance].insert(r.instance_hash);
    auto it = parsed.find(r.instance_id);
    if (it == parsed.end()) {
      std::shared_ptr<const Instance> p;
      try {
        p = std::make_shared<const Instance>(parse_instance(r.instance_json, r.instance_source));
      } catch (const std::exception& e) {
        throw InputError(db.path(), "instances.json (instance '" + r.instance + "', " + r.instance_hash + ")",
                         std::string("a stored instance that loads: ") + e.what());
      }
      it = parsed.emplace(r.instance_id, std::move(p)).first;
    }
    r.parsed = it->second;
  }
  for (auto& r : out)
    if (hashes_of[r.instance].size() > 1) r.instance += " [" + r.instance_hash.substr(0, 8) + "]";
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
