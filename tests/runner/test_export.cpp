// export runs (csv, IOHanalyzer CSV, OMPL benchmark database) and the compare filters: written
// from a hand-made database and read back value by value.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>

#include "areabench/errors.hpp"
#include "areabench/runner/compare.hpp"
#include "areabench/runner/database.hpp"
#include "areabench/runner/export.hpp"
#include "test_helpers.hpp"

namespace areabench::runner {
namespace {

// Values that only survive a round trip at full precision (17 significant digits).
const double kV1 = 0.1 + 0.2;                // 0.30000000000000004
const double kV2 = 1234.5678901234567;
const double kV3 = 1e-7 / 3;

struct Db {
  std::string dir, path;
  std::unique_ptr<Database> db;
  long long exp = 0, a = 0, b = 0, s1 = 0, s2 = 0;
  int n = 0;
  Db() {
    dir = test::temp_dir("export");
    path = dir + "/db.sqlite";
    db = std::make_unique<Database>(path);
    Suite suite;
    suite.name = "hand";
    suite.seed = 7;
    ExperimentContext c;
    c.git_commit = "0123456789abcdef0123456789abcdef01234567";
    c.host = "testhost";
    c.date_utc = "2026-12-16T12:00:00Z";
    exp = db->add_experiment(c, suite, 1, 1);
    SuiteInstance A, B;
    A.instance = test::named_instance("A");
    B.instance = test::named_instance("B");
    a = db->ensure_instance(A);
    b = db->ensure_instance(B);
    s1 = db->ensure_solver("lookback:n=2");
    s2 = db->ensure_solver("ga:pop=40");
  }
  void run(long long inst, long long solver, int rep, const std::string& status, double value, bool has_value,
           std::vector<ProgressEvent> progress = {}, long long evals = 10) {
    RunSpec spec;
    spec.problem = "svp_path";
    spec.repetition = rep;
    spec.seed = 100 + n;
    spec.key = "run" + std::to_string(n++);
    SuiteSolver sv;
    sv.budget.time_limit_s = 5;
    RunResult r;
    r.status = status_from_string(status);
    r.wall_s = 0.25 * n;
    r.cpu_s = 0.2 * n;
    r.evaluations = evals;
    r.objective = "svp_variance";
    r.unit = "(m/s)^2*m^2";
    r.sense = Sense::Maximize;
    if (has_value) {
      r.objectives = {{"svp_variance.reduction", value, "(m/s)^2*m^2"}};
      r.path_m = {5, 15.125, kV1};
    }
    r.progress = std::move(progress);
    db->insert_run({exp, inst, solver}, spec, sv, r);
  }
};

std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string cell;
  bool quoted = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') cell += '"', ++i;
      else if (c == '"') quoted = false;
      else cell += c;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      row.push_back(cell), cell.clear();
    } else if (c == '\n') {
      row.push_back(cell), cell.clear();
      rows.push_back(row), row.clear();
    } else {
      cell += c;
    }
  }
  return rows;
}

std::map<std::string, size_t> header(const std::vector<std::string>& h) {
  std::map<std::string, size_t> m;
  for (size_t i = 0; i < h.size(); ++i) m[h[i]] = i;
  return m;
}

void fill(Db& d) {
  d.run(d.a, d.s1, 0, "feasible", kV1, true, {{0.01, 0, 0.1}, {0.02, 4, kV1}});
  d.run(d.a, d.s1, 1, "feasible", kV2, true, {{0.5, 3, 7}, {0.5, 3, kV2}}, 30);  // two improvements at one time stamp
  d.run(d.a, d.s2, 0, "timeout", kV3, true);                                      // no progress recorded
  d.run(d.b, d.s2, 0, "unsupported", 0, false);
}

TEST(Export, RunsCsvRoundTripsEveryDouble) {
  Db d;
  fill(d);
  const auto runs = load_runs(*d.db);
  const Comparison cmp = compare(runs);
  const auto rows = parse_csv(format_runs_csv(runs, &cmp));
  ASSERT_EQ(rows.size(), 5u);
  auto h = header(rows[0]);
  ASSERT_TRUE(h.count("value") && h.count("gap") && h.count("path_m") && h.count("wall_s"));
  EXPECT_EQ(std::strtod(rows[1][h["value"]].c_str(), nullptr), kV1);
  EXPECT_EQ(std::strtod(rows[2][h["value"]].c_str(), nullptr), kV2);
  EXPECT_EQ(std::strtod(rows[3][h["value"]].c_str(), nullptr), kV3);
  EXPECT_EQ(rows[1][h["path_m"]], "5;15.125;0.30000000000000004");
  // Group A's reference is its best run (kV2): gap of run 1 = (kV2 - kV1)/kV2 exactly as compare computes it.
  EXPECT_EQ(std::strtod(rows[1][h["gap"]].c_str(), nullptr), relative_gap(kV1, kV2, Sense::Maximize));
  EXPECT_EQ(rows[2][h["gap"]], "0");
  EXPECT_EQ(rows[4][h["status"]], "unsupported");
  EXPECT_EQ(rows[4][h["value"]], "");
  EXPECT_EQ(rows[1][h["time_limit_s"]], "5");
  EXPECT_EQ(rows[1][h["solver"]], "lookback:n=2");
}

TEST(Export, IohAnalyzerCsv) {
  Db d;
  fill(d);
  const auto rows = parse_csv(format_iohanalyzer_csv(load_runs(*d.db)));
  ASSERT_FALSE(rows.empty());
  auto h = header(rows[0]);
  for (const char* col : {"function_id", "algorithm_id", "dimension", "run_id", "evaluations", "raw_y"})
    ASSERT_TRUE(h.count(col)) << col;
  // Run 1: improvements at 0 (placed at evaluation 1) and 4, then the end at 10 evaluations.
  // Run 2: both improvements at evaluation 3, end at 30. Run 3: only its end. Run 4 has no value.
  std::vector<std::vector<std::string>> body(rows.begin() + 1, rows.end());
  ASSERT_EQ(body.size(), 3u + 3u + 1u);
  auto at = [&](size_t i, const char* col) { return body[i][h[col]]; };
  EXPECT_EQ(at(0, "function_id"), "A/svp_path");
  EXPECT_EQ(at(0, "algorithm_id"), "lookback:n=2");
  EXPECT_EQ(at(0, "run_id"), "1");
  EXPECT_EQ(at(0, "evaluations"), "1");
  EXPECT_EQ(at(1, "evaluations"), "4");
  EXPECT_EQ(std::strtod(at(1, "raw_y").c_str(), nullptr), kV1);
  EXPECT_EQ(at(2, "evaluations"), "10");
  EXPECT_EQ(std::strtod(at(2, "raw_y").c_str(), nullptr), kV1);
  EXPECT_EQ(at(3, "run_id"), "2");
  EXPECT_EQ(at(5, "evaluations"), "30");
  EXPECT_EQ(std::strtod(at(5, "raw_y").c_str(), nullptr), kV2);
  EXPECT_EQ(at(6, "algorithm_id"), "ga:pop=40");
  EXPECT_EQ(at(6, "run_id"), "1");
  EXPECT_EQ(std::strtod(at(6, "raw_y").c_str(), nullptr), kV3);
  for (size_t i = 1; i < body.size(); ++i) {
    if (at(i, "run_id") == at(i - 1, "run_id") && at(i, "algorithm_id") == at(i - 1, "algorithm_id")) {
      EXPECT_GE(std::stoll(at(i, "evaluations")), std::stoll(at(i - 1, "evaluations")));
    }
  }
}

TEST(Export, IohAnalyzerRefusesMixedSenses) {
  Db d;
  fill(d);
  auto runs = load_runs(*d.db);
  runs[1].sense = Sense::Minimize;
  EXPECT_THROW(format_iohanalyzer_csv(runs), std::invalid_argument);
}

struct Sql {
  sqlite3* db = nullptr;
  explicit Sql(const std::string& path) { EXPECT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK); }
  ~Sql() { sqlite3_close(db); }
  std::vector<std::vector<std::string>> rows(const std::string& q) {
    std::vector<std::vector<std::string>> out;
    sqlite3_stmt* s = nullptr;
    EXPECT_EQ(sqlite3_prepare_v2(db, q.c_str(), -1, &s, nullptr), SQLITE_OK) << q << ": " << sqlite3_errmsg(db);
    while (sqlite3_step(s) == SQLITE_ROW) {
      std::vector<std::string> r;
      for (int c = 0; c < sqlite3_column_count(s); ++c) {
        const unsigned char* t = sqlite3_column_text(s, c);
        r.push_back(t ? reinterpret_cast<const char*>(t) : "NULL");
      }
      out.push_back(r);
    }
    sqlite3_finalize(s);
    return out;
  }
  std::vector<std::string> columns(const std::string& table) {
    std::vector<std::string> c;
    for (const auto& r : rows("PRAGMA table_info(" + table + ")")) c.push_back(r[1]);
    return c;
  }
  double real(const std::string& q) {
    sqlite3_stmt* s = nullptr;
    sqlite3_prepare_v2(db, q.c_str(), -1, &s, nullptr);
    double v = std::nan("");
    if (sqlite3_step(s) == SQLITE_ROW) v = sqlite3_column_double(s, 0);
    sqlite3_finalize(s);
    return v;
  }
};

TEST(Export, OmplBenchmarkDatabase) {
  Db d;
  fill(d);
  const std::string out = d.dir + "/sub/benchmark.db";
  // The output-path policy (areabench/fileio.hpp): a missing folder is refused, not created.
  EXPECT_THROW(write_ompl_benchmark_db(load_runs(*d.db), load_experiments(*d.db), out), areabench::InputError);
  EXPECT_FALSE(std::filesystem::exists(d.dir + "/sub"));
  std::filesystem::create_directory(d.dir + "/sub");
  write_ompl_benchmark_db(load_runs(*d.db), load_experiments(*d.db), out);
  Sql q(out);
  // Planner Arena reads these tables; the first twelve experiments columns are its fixed ones
  // (more would be shown as problem parameters), runs start with the three ids, progress with runid, time.
  EXPECT_EQ(q.columns("experiments"), (std::vector<std::string>{"id", "name", "totaltime", "timelimit", "memorylimit", "runcount",
                                                                 "version", "hostname", "cpuinfo", "date", "seed", "setup"}));
  const auto rc = q.columns("runs");
  ASSERT_GE(rc.size(), 4u);
  EXPECT_EQ(std::vector<std::string>(rc.begin(), rc.begin() + 4), (std::vector<std::string>{"id", "experimentid", "plannerid", "time"}));
  const auto pc = q.columns("progress");
  EXPECT_EQ(std::vector<std::string>(pc.begin(), pc.begin() + 2), (std::vector<std::string>{"runid", "time"}));
  EXPECT_EQ(q.columns("plannerConfigs"), (std::vector<std::string>{"id", "name", "settings"}));
  EXPECT_EQ(q.columns("enums"), (std::vector<std::string>{"name", "value", "description"}));

  const auto exps = q.rows("SELECT name, version, hostname, seed, runcount, timelimit FROM experiments ORDER BY id");
  ASSERT_EQ(exps.size(), 2u);  // (A, svp_path), (B, svp_path)
  EXPECT_EQ(exps[0][0], "A / svp_path");
  EXPECT_EQ(exps[0][1].rfind("areabench ", 0), 0u);
  EXPECT_NE(exps[0][1].find("0123456789ab"), std::string::npos);
  EXPECT_EQ(exps[0][2], "testhost");
  EXPECT_EQ(exps[0][3], "7");
  EXPECT_EQ(exps[0][4], "2");
  EXPECT_EQ(exps[0][5], "5.0");
  EXPECT_EQ(q.rows("SELECT name FROM plannerConfigs ORDER BY id"),
            (std::vector<std::vector<std::string>>{{"lookback:n=2"}, {"ga:pop=40"}}));
  EXPECT_EQ(q.real("SELECT best_cost FROM runs WHERE areabench_run_id = 1"), kV1);
  EXPECT_EQ(q.real("SELECT best_cost FROM runs WHERE areabench_run_id = 2"), kV2);
  EXPECT_EQ(q.real("SELECT gap FROM runs WHERE areabench_run_id = 2"), 0.0);
  EXPECT_EQ(q.rows("SELECT solved, best_cost FROM runs WHERE areabench_run_id = 4"), (std::vector<std::vector<std::string>>{{"0", "NULL"}}));
  // status is an ENUM column resolved through the enums table.
  EXPECT_EQ(q.rows("SELECT e.description FROM runs r JOIN enums e ON e.name = 'status' AND e.value = r.status ORDER BY r.id"),
            (std::vector<std::vector<std::string>>{{"feasible"}, {"feasible"}, {"timeout"}, {"unsupported"}}));
  // Progress: run 1 keeps both events, run 2's two events at t = 0.5 s collapse to the later one.
  EXPECT_EQ(q.rows("SELECT count(*) FROM progress p JOIN runs r ON r.id = p.runid WHERE r.areabench_run_id = 1")[0][0], "2");
  EXPECT_EQ(q.real("SELECT p.best_cost FROM progress p JOIN runs r ON r.id = p.runid WHERE r.areabench_run_id = 2"), kV2);
  // Rewriting replaces the file (atomic rename), no leftovers.
  write_ompl_benchmark_db(load_runs(*d.db), load_experiments(*d.db), out);
  Sql q2(out);
  EXPECT_EQ(q2.rows("SELECT count(*) FROM runs")[0][0], "4");
}

TEST(Export, RunFilters) {
  Db d;
  fill(d);
  RunFilter f;
  f.solvers = {"lookback"};  // bare name: every lookback configuration
  EXPECT_EQ(load_runs(*d.db, f).size(), 2u);
  f.solvers = {"ga:pop=40"};
  EXPECT_EQ(load_runs(*d.db, f).size(), 2u);
  f.instances = {"B"};
  EXPECT_EQ(load_runs(*d.db, f).size(), 1u);
  f = {};
  f.instances = {test::named_instance("A").content_hash.substr(0, 8)};  // a hash prefix
  EXPECT_EQ(load_runs(*d.db, f).size(), 3u);
  f = {};
  f.experiments = {d.exp + 1};
  EXPECT_TRUE(load_runs(*d.db, f).empty());
}

TEST(Export, CliCompareAndExport) {
  Db d;
  fill(d);
  const std::string out = d.dir + "/cmp.csv";
  auto r = test::cli("compare --db " + d.path + " --format csv --runs --instance A --solver lookback --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  const auto rows = parse_csv(test::read_file(out));
  ASSERT_EQ(rows.size(), 3u);  // header + the two lookback runs on A
  EXPECT_EQ(std::strtod(rows[2][header(rows[0])["value"]].c_str(), nullptr), kV2);
  r = test::cli("compare --db " + d.path + " --format md --runs");
  EXPECT_EQ(r.code, 2) << r.output;
  r = test::cli("compare --db " + d.path + " --instance nosuch");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("filters"), std::string::npos) << r.output;
  r = test::cli("export runs --db " + d.path + " --format iohanalyzer --experiment " + std::to_string(d.exp));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("function_id,algorithm_id,dimension,run_id,evaluations,raw_y"), std::string::npos);
  r = test::cli("export runs --db " + d.path + " --format ompl");
  EXPECT_EQ(r.code, 2) << r.output;  // an SQLite file needs --out
  r = test::cli("export runs --db " + d.path + " --format ompl --out " + d.dir + "/b.db");
  EXPECT_EQ(r.code, 0) << r.output;
  r = test::cli("export runs --db " + d.path + " --format xml");
  EXPECT_EQ(r.code, 2);
}

}  // namespace
}  // namespace areabench::runner
