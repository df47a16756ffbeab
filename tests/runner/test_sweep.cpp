// Sweeps: isolation (a throwing, a crashing and a budget-ignoring solver do not stop the sweep),
// database schema and contents, resume after SIGKILL, MPI against serial.
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <thread>

#include "areabench/registry.hpp"
#include "areabench/runner/database.hpp"
#include "areabench/runner/sweep.hpp"
#include "test_helpers.hpp"

namespace areabench::runner {
namespace {

using test::instance_path;

// Test-only solvers, registered in this binary only.
class MisbehavingSolver : public Solver {
 public:
  explicit MisbehavingSolver(std::string mode) : mode_(std::move(mode)) {}
  std::string name() const override { return "test_" + mode_; }
  bool supports(const Problem& p) const override { return p.has_space(DecisionSpace::GraphPath); }
  SolveSummary solve(Problem&, const SolveOptions&) override {
    if (mode_ == "throw") throw std::runtime_error("deliberate test failure");
    if (mode_ == "crash") std::abort();
    std::this_thread::sleep_for(std::chrono::seconds(60));  // "hang": ignores every budget
    return {};
  }

 private:
  std::string mode_;
};

void register_test_solvers() {
  static bool done = false;
  if (done) return;
  done = true;
  for (const char* m : {"throw", "crash", "hang"})
    solver_registry().add({std::string("test_") + m, "test-only misbehaving solver", {DecisionSpace::GraphPath}, {},
                           [m](const Params&) { return std::make_unique<MisbehavingSolver>(m); }});
}

struct Row {
  std::string status, path, message;
  long long seed = 0;
  double value = 0;
  bool has_value = false;
};
std::map<std::string, Row> runs_by_key(const std::string& db_path) {
  std::map<std::string, Row> out;
  sqlite3* db = nullptr;
  sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(db, "SELECT run_key, status, seed, path_json, objective_value, message FROM runs", -1, &s, nullptr);
  while (sqlite3_step(s) == SQLITE_ROW) {
    Row r;
    r.status = reinterpret_cast<const char*>(sqlite3_column_text(s, 1));
    r.seed = sqlite3_column_int64(s, 2);
    if (auto t = sqlite3_column_text(s, 3)) r.path = reinterpret_cast<const char*>(t);
    r.has_value = sqlite3_column_type(s, 4) != SQLITE_NULL;
    r.value = sqlite3_column_double(s, 4);
    if (auto t = sqlite3_column_text(s, 5)) r.message = reinterpret_cast<const char*>(t);
    out[reinterpret_cast<const char*>(sqlite3_column_text(s, 0))] = r;
  }
  sqlite3_finalize(s);
  sqlite3_close(db);
  return out;
}
long long scalar(const std::string& db_path, const std::string& sql) {
  sqlite3* db = nullptr;
  sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* s = nullptr;
  long long v = -1;
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr) == SQLITE_OK && sqlite3_step(s) == SQLITE_ROW) v = sqlite3_column_int64(s, 0);
  sqlite3_finalize(s);
  sqlite3_close(db);
  return v;
}

TEST(Sweep, FailingSolversDoNotStopTheSweep) {
  register_test_solvers();
  const std::string dir = test::temp_dir("failing");
  const std::string text = R"({"seed": 3, "instances": [")" + instance_path("fig7-10.json") + R"("],
    "solvers": ["yoyo", "test_throw", "test_crash", {"spec": "test_hang", "budget": {"time_s": 0.2, "hard_limit_s": 1.5}},
                "exhaustive"]})";
  const Suite suite = parse_suite(text, dir + "/suite.json");
  SweepOptions o;
  o.db_path = dir + "/db.sqlite";
  std::ostringstream log;
  o.log = &log;
  o.jobs = 2;
  const auto t0 = std::chrono::steady_clock::now();
  const SweepSummary s = run_suite(suite, o);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(s.executed, 5);
  EXPECT_LT(wall, 20.0);  // the hanging solver was killed at its 1.5 s hard limit, not after 60 s
  std::map<std::string, Row> by_solver;
  for (auto& [k, r] : runs_by_key(o.db_path)) by_solver[k.substr(k.find("|svp_path|") + 10, k.find("|t=") - k.find("|svp_path|") - 10)] = r;
  ASSERT_EQ(by_solver.size(), 5u) << log.str();
  EXPECT_EQ(by_solver["yoyo"].status, "feasible");
  EXPECT_EQ(by_solver["test_throw"].status, "error");
  EXPECT_NE(by_solver["test_throw"].message.find("deliberate test failure"), std::string::npos);
  EXPECT_EQ(by_solver["test_crash"].status, "error");
  EXPECT_NE(by_solver["test_crash"].message.find("signal 6"), std::string::npos) << by_solver["test_crash"].message;
  EXPECT_EQ(by_solver["test_hang"].status, "timeout");
  EXPECT_NE(by_solver["test_hang"].message.find("hard limit"), std::string::npos);
  EXPECT_EQ(by_solver["exhaustive"].status, "optimal");
  EXPECT_TRUE(by_solver["exhaustive"].has_value);
  // In-process mode guards exceptions too.
  const Suite s2 = parse_suite(R"({"instances": [")" + instance_path("fig7-10.json") + R"("], "solvers": ["test_throw", "yoyo"]})",
                               dir + "/suite2.json");
  o.db_path = dir + "/db2.sqlite";
  o.isolate = false;
  EXPECT_EQ(run_suite(s2, o).executed, 2);
  EXPECT_EQ(scalar(o.db_path, "SELECT count(*) FROM runs WHERE status = 'error'"), 1);
  EXPECT_EQ(scalar(o.db_path, "SELECT count(*) FROM runs WHERE status = 'feasible'"), 1);
}

TEST(Sweep, DatabaseSchemaAndContents) {
  const std::string dir = test::temp_dir("schema");
  const std::string text = R"({"seed": 11, "repetitions": 2, "instances": [")" + instance_path("fig7-10.json") + R"("],
    "solvers": [{"spec": "exhaustive", "repetitions": 2}, {"spec": "yoyo", "repetitions": 2}]})";
  const Suite suite = parse_suite(text, dir + "/suite.json");
  SweepOptions o;
  o.db_path = dir + "/sub/db.sqlite";  // parent folders are created
  std::ostringstream log;
  o.log = &log;
  ASSERT_EQ(run_suite(suite, o).executed, 4);
  const std::string& db = o.db_path;
  for (const char* t : {"experiments", "instances", "solver_configs", "runs", "objective_values", "progress"})
    EXPECT_EQ(scalar(db, std::string("SELECT count(*) FROM sqlite_master WHERE type='table' AND name='") + t + "'"), 1) << t;
  EXPECT_EQ(scalar(db, "PRAGMA user_version"), kSchemaVersion);
  EXPECT_EQ(scalar(db, "SELECT count(*) FROM experiments WHERE suite_seed = 11 AND git_commit <> '' AND build_type <> '' "
                       "AND compiler <> '' AND host <> '' AND date LIKE '20%' AND command LIKE '%test_runner%'"), 1);
  // Fig. 7-10 figures: 17 nodes, 46 arcs, 139 paths, 4 stages, 4 levels.
  EXPECT_EQ(scalar(db, "SELECT count(*) FROM instances WHERE name='fig7-10' AND nodes=17 AND arcs=46 AND paths='139' "
                       "AND stages=4 AND levels=4"), 1);
  EXPECT_EQ(scalar(db, "SELECT count(*) FROM solver_configs"), 2);
  EXPECT_EQ(scalar(db, "SELECT count(*) FROM runs"), 4);
  // Exhaustive: optimal, 139 evaluations, the best of the progress curve equals the stored value.
  EXPECT_EQ(scalar(db, "SELECT count(*) FROM runs r JOIN solver_configs s ON s.id = r.solver_id WHERE s.spec='exhaustive' "
                       "AND r.status='optimal' AND r.evaluations=139 AND r.cpu_s > 0 AND r.wall_s > 0"), 2);
  EXPECT_EQ(scalar(db, "SELECT count(*) FROM runs r WHERE abs(r.objective_value - (SELECT max(best_value) FROM progress p "
                       "WHERE p.run_id = r.id)) > 1e-9 * abs(r.objective_value)"), 0);
  // Progress is non-decreasing for the maximized objective.
  EXPECT_EQ(scalar(db, "SELECT count(*) FROM progress a JOIN progress b ON a.run_id=b.run_id AND b.seq=a.seq+1 "
                       "WHERE b.best_value < a.best_value OR b.time_s < a.time_s"), 0);
  // Objective values recomputed by problem->report(): five figures per run (reduction, prior_total,
  // unresolved_total, posterior_total, reduction_percent), the primary equals runs.objective_value.
  EXPECT_EQ(scalar(db, "SELECT count(*) FROM objective_values"), 20);
  EXPECT_EQ(scalar(db, "SELECT count(*) FROM runs r JOIN objective_values v ON v.run_id=r.id AND v.objective='svp_variance.reduction' "
                       "WHERE v.value = r.objective_value AND v.unit = '(m/s)^2*m^2'"), 4);
  auto problem = make_problem("svp_path", suite.instances[0].instance);
  Database d(db, true);
  for (const auto& r : load_runs(d)) {
    Solution sol;
    sol.depths_m = r.path_m;
    EXPECT_NEAR(problem->report(sol).front().value, r.value, 1e-9 * r.value);
    EXPECT_EQ(static_cast<std::uint64_t>(r.seed), run_seed(11, suite.instances[0].instance.content_hash, r.solver, r.repetition));
  }
  // Re-running resumes: nothing to do, no new experiment.
  EXPECT_EQ(run_suite(suite, o).executed, 0);
  EXPECT_EQ(scalar(db, "SELECT count(*) FROM experiments"), 1);
  sqlite3* h = nullptr;
  sqlite3_open(db.c_str(), &h);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(h, "PRAGMA journal_mode", -1, &st, nullptr);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(st, 0)), "wal");
  sqlite3_finalize(st);
  sqlite3_close(h);
}

// A suite of deterministic runs of a few tenths of a second each.
std::string resume_suite(const std::string& dir) {
  const std::string file = dir + "/resume.json";
  test::write_file(file, R"({"name": "resume", "seed": 2,
    "instances": [")" + instance_path("small.json") + R"(", ")" + instance_path("fig7-10.json") + R"("],
    "solvers": [{"spec": "exhaustive", "repetitions": 6}, "yoyo", "predetermined"]})");
  return file;
}

TEST(Sweep, ResumeAfterSigkillGivesTheSameRuns) {
  const std::string dir = test::temp_dir("resume");
  const std::string suite = resume_suite(dir);
  const std::string ref_db = dir + "/ref.sqlite", db = dir + "/killed.sqlite";
  const auto ref = test::cli("run '" + suite + "' --db '" + ref_db + "'");
  ASSERT_EQ(ref.code, 0) << ref.output;
  const auto expected = runs_by_key(ref_db);
  ASSERT_EQ(expected.size(), 16u);

  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    freopen("/dev/null", "w", stdout);
    freopen("/dev/null", "w", stderr);
    execl(AREABENCH_CLI, AREABENCH_CLI, "run", suite.c_str(), "--db", db.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Kill it once a few runs are in the database (well before the end).
  long long n = 0;
  for (int i = 0; i < 600 && n < 3; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (std::filesystem::exists(db)) n = scalar(db, "SELECT count(*) FROM runs");
  }
  kill(pid, SIGKILL);
  int st = 0;
  waitpid(pid, &st, 0);
  ASSERT_TRUE(WIFSIGNALED(st)) << "the sweep finished before it could be killed";
  const long long partial = scalar(db, "SELECT count(*) FROM runs");
  EXPECT_GE(partial, 3);
  EXPECT_LT(partial, 16);
  const auto again = test::cli("run '" + suite + "' --db '" + db + "'");
  ASSERT_EQ(again.code, 0) << again.output;
  EXPECT_NE(again.output.find(std::to_string(partial) + " skipped"), std::string::npos) << again.output;
  const auto got = runs_by_key(db);
  ASSERT_EQ(got.size(), expected.size());
  for (const auto& [k, e] : expected) {
    ASSERT_TRUE(got.count(k)) << k;
    const Row& g = got.at(k);
    EXPECT_EQ(g.status, e.status) << k;
    EXPECT_EQ(g.seed, e.seed) << k;
    EXPECT_EQ(g.path, e.path) << k;
    EXPECT_DOUBLE_EQ(g.value, e.value) << k;
  }
  EXPECT_EQ(scalar(db, "SELECT count(*) FROM experiments"), 2);
}

TEST(Sweep, MpiTwoRanksEqualsSerial) {
  if (std::system("command -v mpirun > /dev/null 2>&1") != 0) GTEST_SKIP() << "mpirun not installed";
  const std::string dir = test::temp_dir("mpi");
  const std::string suite = resume_suite(dir);
  const std::string serial = dir + "/serial.sqlite", mpi = dir + "/mpi.sqlite";
  ASSERT_EQ(test::cli("run '" + suite + "' --db '" + serial + "'").code, 0);
  const std::string cmd = "mpirun --oversubscribe --allow-run-as-root -np 2 '" + std::string(AREABENCH_CLI) + "' run '" + suite +
                          "' --db '" + mpi + "' > '" + dir + "/mpi.log' 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << test::read_file(dir + "/mpi.log");
  const auto a = runs_by_key(serial), b = runs_by_key(mpi);
  ASSERT_EQ(a.size(), 16u);
  ASSERT_EQ(b.size(), a.size());
  for (const auto& [k, e] : a) {
    ASSERT_TRUE(b.count(k)) << k;
    EXPECT_EQ(b.at(k).status, e.status) << k;
    EXPECT_EQ(b.at(k).seed, e.seed) << k;
    EXPECT_EQ(b.at(k).path, e.path) << k;
    EXPECT_DOUBLE_EQ(b.at(k).value, e.value) << k;
  }
  EXPECT_GE(scalar(mpi, "SELECT count(*) FROM runs WHERE rank = 1"), 1);  // the worker rank did run some
  EXPECT_EQ(scalar(mpi, "SELECT ranks FROM experiments"), 2);
}

}  // namespace
}  // namespace areabench::runner
