// The results database (issue 8, class 6): concurrent runners never collide, compare/report only
// read, foreign or damaged files are refused (exit 2, never changed), the schema is versioned and
// runs.solution_json holds the whole solution.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "areabench/runner/database.hpp"
#include "areabench/solution.hpp"
#include "robust_helpers.hpp"

namespace areabench::robust {
namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

long long scalar(const std::string& db, const std::string& sql) {
  sqlite3* h = nullptr;
  sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* st = nullptr;
  long long v = -1;
  if (sqlite3_prepare_v2(h, sql.c_str(), -1, &st, nullptr) == SQLITE_OK && sqlite3_step(st) == SQLITE_ROW)
    v = sqlite3_column_int64(st, 0);
  sqlite3_finalize(st);
  sqlite3_close(h);
  return v;
}

void exec(const std::string& db, const std::string& sql) {
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &h), SQLITE_OK);
  char* err = nullptr;
  EXPECT_EQ(sqlite3_exec(h, sql.c_str(), nullptr, nullptr, &err), SQLITE_OK) << (err ? err : "");
  sqlite3_free(err);
  sqlite3_close(h);
}

// 16 runs of a few tenths of a second each.
std::string suite_file(const std::string& dir) {
  const std::string f = dir + "/suite.json";
  write_file(f, R"({"name": "db", "seed": 5, "instances": [")" + source_path("instances/small.json") + R"(", ")" +
                    source_path("instances/fig7-10.json") +
                    R"("], "solvers": [{"spec": "exhaustive", "repetitions": 6}, "yoyo", "predetermined"]})");
  return f;
}

std::string tiny_suite(const std::string& dir) {
  const std::string f = dir + "/tiny.json";
  write_file(f, R"({"name": "tiny", "instances": [")" + source_path("instances/fig7-10.json") + R"("], "solvers": ["yoyo"]})");
  return f;
}

TEST(RunnerDb, TwoRunnersOnOneDatabaseNeverCollide) {
  const std::string dir = temp_dir("concurrent");
  const std::string suite = suite_file(dir), db = dir + "/db.sqlite";
  pid_t pids[2];
  for (auto& pid : pids) {
    pid = fork();
    if (pid == 0) {
      freopen((dir + "/log" + std::to_string(getpid())).c_str(), "w", stdout);
      freopen((dir + "/err" + std::to_string(getpid())).c_str(), "w", stderr);
      execl(AREABENCH_CLI, AREABENCH_CLI, "run", suite.c_str(), "--db", db.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
  }
  for (pid_t pid : pids) {
    int st = 0;
    waitpid(pid, &st, 0);
    EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << "a runner failed: "
                                                     << read_file(dir + "/err" + std::to_string(pid));
  }
  EXPECT_EQ(scalar(db, "SELECT count(*) FROM runs"), 16);
  EXPECT_EQ(scalar(db, "SELECT count(DISTINCT run_key) FROM runs"), 16);
  EXPECT_EQ(scalar(db, "SELECT count(*) FROM claims"), 0);
  // No experiment row without runs.
  EXPECT_EQ(scalar(db, "SELECT count(*) FROM experiments e WHERE NOT EXISTS (SELECT 1 FROM runs r WHERE r.experiment_id = e.id)"), 0);
  EXPECT_GE(scalar(db, "SELECT count(*) FROM experiments"), 1);
  // A third runner finds everything done and leaves no trace.
  const CliRun again = cli({"run", suite, "--db", db});
  EXPECT_EQ(again.code, 0) << again.out;
  EXPECT_NE(again.out.find("16 skipped"), std::string::npos) << again.out;
  EXPECT_EQ(scalar(db, "SELECT count(*) FROM experiments e WHERE NOT EXISTS (SELECT 1 FROM runs r WHERE r.experiment_id = e.id)"), 0);
}

TEST(RunnerDb, SchemaVersionAndSolutionJson) {
  const std::string dir = temp_dir("schema");
  const std::string db = dir + "/db.sqlite";
  const CliRun r = cli({"run", suite_file(dir), "--db", db});
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(scalar(db, "PRAGMA user_version"), runner::kSchemaVersion);
  EXPECT_EQ(scalar(db, "SELECT count(*) FROM runs WHERE objective_value IS NOT NULL AND solution_json IS NULL"), 0);
  runner::Database d(db, true);
  int checked = 0;
  for (const auto& s : runner::load_runs(d)) {
    if (s.path_m.empty()) continue;
    const Solution sol = solution_from_json(s.solution_json);
    EXPECT_EQ(sol.depths_m, s.path_m) << s.solver;
    ++checked;
  }
  EXPECT_EQ(checked, 16);
}

TEST(RunnerDb, VersionOneIsReadAndUpgraded) {
  const std::string dir = temp_dir("v1");
  const std::string db = dir + "/db.sqlite", tiny = tiny_suite(dir);
  ASSERT_EQ(cli({"run", tiny, "--db", db}).code, 0);
  exec(db, "ALTER TABLE runs DROP COLUMN solution_json; DROP TABLE claims; PRAGMA user_version = 1;");
  const CliRun cmp = cli({"compare", "--db", db, "--format", "csv"});
  EXPECT_EQ(cmp.code, 0) << cmp.out;
  EXPECT_EQ(scalar(db, "PRAGMA user_version"), 1);  // compare only reads
  ASSERT_EQ(cli({"run", tiny, "--db", db}).code, 0);
  EXPECT_EQ(scalar(db, "PRAGMA user_version"), runner::kSchemaVersion);
  EXPECT_EQ(scalar(db, "SELECT count(*) FROM pragma_table_info('runs') WHERE name = 'solution_json'"), 1);
}

TEST(RunnerDb, ForeignOrBrokenFilesAreRefusedAndLeftAlone) {
  const std::string dir = temp_dir("foreign");
  const std::string tiny = tiny_suite(dir);
  // Not SQLite at all.
  const std::string text = dir + "/notes.sqlite";
  write_file(text, std::string(5000, 'x'));
  for (const auto& args : std::vector<std::vector<std::string>>{{"run", tiny, "--db", text},
                                                                {"compare", "--db", text},
                                                                {"report", "--db", text, "--out", dir + "/rep"}}) {
    const CliRun r = cli(args);
    EXPECT_EQ(refused_cleanly(r, text, ""), "") << args[0];
    EXPECT_NE(r.out.find("not an SQLite database"), std::string::npos) << r.out;
  }
  EXPECT_EQ(read_file(text), std::string(5000, 'x'));
  // Another program's SQLite database: refused, no table added.
  const std::string other = dir + "/other.sqlite";
  exec(other, "CREATE TABLE customers(id INTEGER PRIMARY KEY, name TEXT); INSERT INTO customers(name) VALUES ('a');");
  for (const auto& args : std::vector<std::vector<std::string>>{{"run", tiny, "--db", other}, {"compare", "--db", other}}) {
    const CliRun r = cli(args);
    EXPECT_EQ(refused_cleanly(r, other, ""), "") << args[0];
    EXPECT_NE(r.out.find("customers"), std::string::npos) << r.out;
  }
  EXPECT_EQ(scalar(other, "SELECT count(*) FROM sqlite_master WHERE type = 'table'"), 1);
  // Another schema version.
  const std::string future = dir + "/future.sqlite";
  ASSERT_EQ(cli({"run", tiny, "--db", future}).code, 0);
  exec(future, "PRAGMA user_version = 99");
  for (const auto& args : std::vector<std::vector<std::string>>{{"run", tiny, "--db", future}, {"compare", "--db", future}}) {
    const CliRun r = cli(args);
    EXPECT_EQ(refused_cleanly(r, future, ""), "") << args[0];
    EXPECT_NE(r.out.find("schema version 99"), std::string::npos) << r.out;
  }
  // A folder or a missing file where the database should be.
  EXPECT_EQ(refused_cleanly(cli({"compare", "--db", dir}), dir, ""), "");
  EXPECT_EQ(refused_cleanly(cli({"compare", "--db", dir + "/missing.sqlite"}), dir + "/missing.sqlite", ""), "");
}

TEST(RunnerDb, DamagedPagesAreNoticedOnOpen) {
  const std::string dir = temp_dir("corrupt");
  const std::string db = dir + "/db.sqlite";
  ASSERT_EQ(cli({"run", suite_file(dir), "--db", db}).code, 0);
  exec(db, "PRAGMA wal_checkpoint(TRUNCATE); PRAGMA journal_mode = DELETE;");
  const auto size = fs::file_size(db);
  ASSERT_GT(size, 4 * 4096u);
  {
    std::fstream f(db, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(size / 2));
    const std::string junk(4096, '\x5a');
    f.write(junk.data(), static_cast<std::streamsize>(junk.size()));
  }
  for (const auto& args : std::vector<std::vector<std::string>>{{"compare", "--db", db}, {"run", suite_file(dir), "--db", db}}) {
    const CliRun r = cli(args);
    EXPECT_EQ(refused_cleanly(r, db, ""), "") << args[0];
    EXPECT_TRUE(r.out.find("damaged") != std::string::npos || r.out.find("malformed") != std::string::npos) << r.out;
  }
}

TEST(RunnerDb, CompareAndReportOnlyRead) {
  const std::string dir = temp_dir("ro");
  const std::string db = dir + "/db.sqlite";
  ASSERT_EQ(cli({"run", tiny_suite(dir), "--db", db}).code, 0);
  exec(db, "PRAGMA wal_checkpoint(TRUNCATE); PRAGMA journal_mode = DELETE;");
  const std::string before = read_file(db);
  fs::permissions(db, fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
  const CliRun r = cli({"compare", "--db", db, "--format", "json"});
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(read_file(db), before);
  EXPECT_FALSE(fs::exists(db + "-wal"));
  EXPECT_FALSE(fs::exists(db + "-journal"));
}

}  // namespace
}  // namespace areabench::robust
