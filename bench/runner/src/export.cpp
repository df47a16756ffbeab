#include "areabench/runner/export.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

#include "areabench/errors.hpp"
#include "areabench/fileio.hpp"
#include "areabench/params.hpp"
#include "areabench/solver.hpp"
#include "areabench/version.hpp"
#include "sqlite_stmt.hpp"

namespace areabench::runner {

using json = nlohmann::json;

std::string full_precision(double v) { return std::isfinite(v) ? fmt::format("{}", v) : ""; }

namespace {

std::string csv(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string join_path(const std::vector<double>& z) {
  std::string o;
  for (double v : z) o += (o.empty() ? "" : ";") + full_precision(v);
  return o;
}

// Group reference per (instance, problem) from a comparison, if any.
const CompareGroup* group_of(const Comparison* c, const StoredRun& r) {
  if (!c) return nullptr;
  for (const auto& g : c->groups)
    if (g.instance == r.instance && g.problem == r.problem) return &g;
  return nullptr;
}

void exec(sqlite3* db, const std::string& sql) {
  char* err = nullptr;
  if (sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string m = err ? err : "unknown error";
    sqlite3_free(err);
    sqlite_error(db, sql, m.c_str());
  }
}

// OMPL's benchmark schema, as scripts/ompl_benchmark_statistics.py creates it (OMPL 1.5+), with
// the run and progress properties areabench records. Planner Arena treats the first three
// columns of runs as ids, the first two of progress as id and time, and every experiments column
// after the twelfth as a problem parameter, so experiments gets none.
const char* kOmplSchema = R"SQL(
CREATE TABLE experiments (id INTEGER PRIMARY KEY AUTOINCREMENT, name VARCHAR(512), totaltime REAL, timelimit REAL,
  memorylimit REAL, runcount INTEGER, version VARCHAR(128), hostname VARCHAR(1024), cpuinfo TEXT, date DATETIME,
  seed VARCHAR(24), setup TEXT);
CREATE TABLE plannerConfigs (id INTEGER PRIMARY KEY AUTOINCREMENT, name VARCHAR(512) NOT NULL, settings TEXT);
CREATE TABLE enums (name VARCHAR(512), value INTEGER, description TEXT, PRIMARY KEY (name, value));
CREATE TABLE runs (id INTEGER PRIMARY KEY AUTOINCREMENT, experimentid INTEGER, plannerid INTEGER,
  time REAL, solved BOOLEAN, status ENUM, best_cost REAL, gap REAL, cpu_time REAL, evaluations INTEGER,
  seed INTEGER, repetition INTEGER, areabench_run_id INTEGER,
  FOREIGN KEY (experimentid) REFERENCES experiments(id) ON DELETE CASCADE,
  FOREIGN KEY (plannerid) REFERENCES plannerConfigs(id) ON DELETE CASCADE);
CREATE TABLE progress (runid INTEGER, time REAL, best_cost REAL, gap REAL, evaluations INTEGER,
  PRIMARY KEY (runid, time), FOREIGN KEY (runid) REFERENCES runs(id) ON DELETE CASCADE);
)SQL";

constexpr SolveStatus kStatuses[] = {SolveStatus::Optimal, SolveStatus::Feasible, SolveStatus::Timeout,
                                     SolveStatus::Unsupported, SolveStatus::Invalid, SolveStatus::Error};

int status_value(const std::string& s) {
  for (size_t i = 0; i < std::size(kStatuses); ++i)
    if (s == to_string(kStatuses[i])) return static_cast<int>(i);
  return static_cast<int>(std::size(kStatuses)) - 1;  // error, env-error (OMPL knows no such status)
}

}  // namespace

std::string format_runs_csv(const std::vector<StoredRun>& runs, const Comparison* cmp) {
  std::ostringstream out;
  out << "run_id,experiment_id,instance,instance_hash,problem,solver,repetition,seed,status,objective,unit,sense,value";
  if (cmp) out << ",reference,gap";
  out << ",wall_s,cpu_s,evaluations,time_limit_s,max_evaluations,path_m,message\n";
  for (const auto& r : runs) {
    out << r.id << "," << r.experiment_id << "," << csv(r.instance) << "," << r.instance_hash << "," << csv(r.problem) << ","
        << csv(r.solver) << "," << r.repetition << "," << r.seed << "," << status_text(r.status, r.env_error) << "," << csv(r.objective) << ","
        << csv(r.unit) << "," << to_string(r.sense) << "," << (r.has_value ? full_precision(r.value) : "");
    if (cmp) {
      const CompareGroup* g = group_of(cmp, r);
      const bool ref = g && g->has_reference;
      out << "," << (ref ? full_precision(g->reference) : "") << ","
          << (ref && r.has_value ? full_precision(relative_gap(r.value, g->reference, g->sense)) : "");
    }
    out << "," << full_precision(r.wall_s) << "," << full_precision(r.cpu_s) << "," << r.evaluations << ","
        << full_precision(r.time_limit_s) << "," << r.max_evaluations << "," << join_path(r.path_m) << "," << csv(r.message)
        << "\n";
  }
  return out.str();
}

std::string format_iohanalyzer_csv(const std::vector<StoredRun>& runs) {
  std::set<std::string> senses;
  for (const auto& r : runs)
    if (r.has_value) senses.insert(to_string(r.sense));
  if (senses.size() > 1)
    throw std::invalid_argument("export runs --format iohanalyzer: the runs mix maximised and minimised objectives; "
                                "IOHanalyzer takes one direction per data set (select runs with --problem)");
  std::ostringstream out;
  out << "function_id,algorithm_id,dimension,run_id,evaluations,raw_y,time_s,instance,problem,objective,unit,areabench_run_id\n";
  std::map<std::pair<std::string, std::string>, int> next_run;  // (function, algorithm) -> run number
  for (const auto& r : runs) {
    if (!r.has_value) continue;  // no solution (unsupported, error): IOHanalyzer has no value to show
    const std::string fid = r.instance + "/" + r.problem;
    const int run = ++next_run[{fid, r.solver}];
    const std::string fixed = csv(fid) + "," + csv(r.solver) + "," + std::to_string(r.stages) + "," + std::to_string(run) + ",";
    const std::string tail = "," + csv(r.instance) + "," + csv(r.problem) + "," + csv(r.objective) + "," + csv(r.unit) + "," +
                             std::to_string(r.id) + "\n";
    // The evaluation counter starts at 1 and never decreases; an improvement reported before
    // the first counted evaluation (e.g. a start path) is placed at evaluation 1.
    long long last = 0;
    for (const auto& e : r.progress) {
      const long long ev = std::max({1LL, last, e.evaluations});
      out << fixed << ev << "," << full_precision(e.best_value) << "," << full_precision(e.elapsed_s) << tail;
      last = ev;
    }
    // The run's end: its budget use and the recorded value (as the objective code scored it).
    const long long end = std::max({1LL, last, r.evaluations});
    if (r.progress.empty() || end > last || r.progress.back().best_value != r.value)
      out << fixed << end << "," << full_precision(r.value) << "," << full_precision(r.wall_s) << tail;
  }
  return out.str();
}

void write_ompl_benchmark_db(const std::vector<StoredRun>& runs, const std::vector<StoredExperiment>& experiments,
                             const std::string& path) {
  // The output-path policy of areabench/fileio.hpp: SQLite fills the temporary, commit() renames it.
  AtomicOutput out(path, "--out");
  const std::string& tmp = out.temp_path();
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(tmp.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) != SQLITE_OK) {
    const std::string m = db ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    throw InputError(path, "--out", "cannot create the SQLite database: " + m);
  }
  try {
    exec(db, "PRAGMA foreign_keys = ON");
    exec(db, "BEGIN");
    exec(db, kOmplSchema);
    {
      Stmt e(db, "INSERT INTO enums(name, value, description) VALUES ('status', ?, ?)");
      for (size_t i = 0; i < std::size(kStatuses); ++i) {
        e.bind(1, static_cast<int>(i)).bind(2, std::string(to_string(kStatuses[i])));
        e.step();
        e.reset();
      }
    }
    std::map<long long, const StoredExperiment*> exp_by_id;
    for (const auto& e : experiments) exp_by_id[e.id] = &e;
    const Comparison cmp = compare(runs);
    // One OMPL experiment per (areabench experiment, instance, problem): Planner Arena's
    // "motion planning problem" is the experiment name, its "version" the areabench build.
    std::map<std::tuple<long long, std::string, std::string>, std::vector<const StoredRun*>> groups;
    for (const auto& r : runs) groups[{r.experiment_id, r.instance, r.problem}].push_back(&r);
    std::map<std::string, long long> planner_id;
    Stmt ins_exp(db, "INSERT INTO experiments(name, totaltime, timelimit, memorylimit, runcount, version, hostname, cpuinfo,"
                     " date, seed, setup) VALUES (?,?,?,?,?,?,?,?,?,?,?)");
    Stmt ins_pl(db, "INSERT INTO plannerConfigs(name, settings) VALUES (?,?)");
    Stmt ins_run(db, "INSERT INTO runs(experimentid, plannerid, time, solved, status, best_cost, gap, cpu_time, evaluations,"
                     " seed, repetition, areabench_run_id) VALUES (?,?,?,?,?,?,?,?,?,?,?,?)");
    Stmt ins_pg(db, "INSERT OR REPLACE INTO progress(runid, time, best_cost, gap, evaluations) VALUES (?,?,?,?,?)");
    for (const auto& [key, rs] : groups) {
      const auto& [exp_id, instance, problem] = key;
      const StoredExperiment* E = exp_by_id.count(exp_id) ? exp_by_id[exp_id] : nullptr;
      double total = 0, limit = 0;
      int reps = 0;
      for (const auto* r : rs) {
        total += r->wall_s;
        if (std::isfinite(r->time_limit_s)) limit = std::max(limit, r->time_limit_s);
        reps = std::max(reps, r->repetition + 1);
      }
      const std::string commit = E ? E->git_commit : std::string("unknown");
      const std::string setup = "areabench instance '" + instance + "' (" + rs.front()->instance_source + ", content hash " +
                                rs.front()->instance_hash + "), problem " + problem + ", objective " + rs.front()->objective +
                                " (" + rs.front()->unit + ", " + to_string(rs.front()->sense) + "); best_cost is that objective, gap its "
                                "fraction to the reference (0 best)" + (E ? "; suite " + E->suite + " (" + E->suite_file + ")" : "");
      ins_exp.bind(1, instance + " / " + problem).bind(2, total).bind(3, limit).bind(4, 0.0).bind(5, reps)
          .bind(6, std::string("areabench ") + kVersion + " " + commit.substr(0, 12))
          .bind(7, E ? E->host : std::string()).bind(8, E ? E->cpu : std::string()).bind(9, E ? E->date : std::string())
          .bind(10, E ? std::to_string(E->suite_seed) : std::string("0")).bind(11, setup);
      ins_exp.step();
      ins_exp.reset();
      const long long eid = sqlite3_last_insert_rowid(db);
      const CompareGroup* G = group_of(&cmp, *rs.front());
      for (const auto* r : rs) {
        auto pit = planner_id.find(r->solver);
        if (pit == planner_id.end()) {
          const Spec sp = parse_spec(r->solver);
          ins_pl.bind(1, r->solver).bind(2, json(sp.values).dump());
          ins_pl.step();
          ins_pl.reset();
          pit = planner_id.emplace(r->solver, sqlite3_last_insert_rowid(db)).first;
        }
        const bool ref = G && G->has_reference;
        ins_run.bind(1, eid).bind(2, pit->second).bind(3, r->wall_s).bind(4, r->has_value ? 1 : 0)
            .bind(5, status_value(to_string(r->status)));
        if (r->has_value) ins_run.bind(6, r->value);
        else ins_run.null(6);
        if (r->has_value && ref) ins_run.bind(7, relative_gap(r->value, G->reference, G->sense));
        else ins_run.null(7);
        ins_run.bind(8, r->cpu_s).bind(9, r->evaluations).bind(10, r->seed).bind(11, r->repetition).bind(12, r->id);
        ins_run.step();
        ins_run.reset();
        const long long rid = sqlite3_last_insert_rowid(db);
        // Two improvements at the same time stamp keep the later (better) one: (runid, time) is the key.
        for (const auto& e : r->progress) {
          ins_pg.bind(1, rid).bind(2, e.elapsed_s).bind(3, e.best_value);
          if (ref) ins_pg.bind(4, relative_gap(e.best_value, G->reference, G->sense));
          else ins_pg.null(4);
          ins_pg.bind(5, e.evaluations);
          ins_pg.step();
          ins_pg.reset();
        }
      }
    }
    exec(db, "COMMIT");
  } catch (const std::exception&) {
    const int code = sqlite3_extended_errcode(db) & 0xff;
    const std::string msg = sqlite3_errmsg(db);
    sqlite3_close(db);
    // A full disk or a file-size limit: the output's fault, not ours (the temporary is removed).
    if (code == SQLITE_FULL || code == SQLITE_IOERR || code == SQLITE_CANTOPEN || code == SQLITE_READONLY)
      throw InputError(path, "--out", "cannot write the SQLite database (sqlite: " + msg +
                                          "; a full disk or a file-size limit?); nothing was replaced");
    throw;
  } catch (...) {
    sqlite3_close(db);
    throw;
  }
  sqlite3_close(db);
  out.commit();
}

}  // namespace areabench::runner
