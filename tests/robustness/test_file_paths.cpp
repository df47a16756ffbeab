// Output and input paths (issue 22, classes 1, 4, 7 and 9): every writer refuses a symbolic link,
// FIFO, folder or device at its path (exit 2, naming the kind; the thing is left as it was), and a
// missing folder; every whole-file reader refuses a device, FIFO or folder at once and a file above
// AREABENCH_MAX_INPUT_MB; a damaged, read-only or full results database is exit 2 naming the file;
// a file-size limit never kills a command; user names reach Markdown escaped.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>

#include "robust_helpers.hpp"

namespace areabench::robust {
namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

void exec_sql(const std::string& db, const std::string& sql, const std::vector<std::string>& binds = {}) {
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &h), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(h, sql.c_str(), -1, &st, nullptr), SQLITE_OK) << sqlite3_errmsg(h);
  for (size_t i = 0; i < binds.size(); ++i) sqlite3_bind_text(st, static_cast<int>(i + 1), binds[i].c_str(), -1, SQLITE_TRANSIENT);
  EXPECT_EQ(sqlite3_step(st), SQLITE_DONE) << sqlite3_errmsg(h);
  sqlite3_finalize(st);
  sqlite3_close(h);
}

// lstat's file type, 0 when nothing is there.
mode_t type_of(const std::string& p) {
  struct stat st {};
  return ::lstat(p.c_str(), &st) == 0 ? (st.st_mode & S_IFMT) : 0;
}

struct Hostile {
  std::string path, word;  // the word the refusal must contain
  mode_t type;
};

// In `dir`: victim.txt ("keep me") and, pointing at it or standing for it, a symbolic link, a
// dangling link, a FIFO, a folder and (as root) a character device like /dev/null.
std::vector<Hostile> hostile_paths(const std::string& dir) {
  write_file(dir + "/victim.txt", "keep me");
  std::vector<Hostile> h;
  fs::create_symlink(dir + "/victim.txt", dir + "/link");
  h.push_back({dir + "/link", "symbolic link", S_IFLNK});
  fs::create_symlink(dir + "/nowhere/x", dir + "/dangling");
  h.push_back({dir + "/dangling", "symbolic link", S_IFLNK});
  EXPECT_EQ(::mkfifo((dir + "/fifo").c_str(), 0644), 0);
  h.push_back({dir + "/fifo", "FIFO", S_IFIFO});
  fs::create_directory(dir + "/folder");
  h.push_back({dir + "/folder", "folder", S_IFDIR});
  if (::geteuid() == 0 && ::mknod((dir + "/null-dev").c_str(), S_IFCHR | 0666, makedev(1, 3)) == 0)
    h.push_back({dir + "/null-dev", "character device", S_IFCHR});
  return h;
}

// Each refusal: exit 2 in <= 2 s naming the path and its kind, nothing replaced, no "(Success)".
void expect_refused_everywhere(const std::string& dir, const std::string& what,
                               const std::function<CliRun(const std::string&)>& run) {
  for (const auto& h : hostile_paths(dir)) {
    SCOPED_TRACE(what + " -> " + h.path);
    const CliRun r = run(h.path);
    EXPECT_EQ(refused_cleanly(r, h.path, h.word), "");
    EXPECT_EQ(r.out.find("(Success)"), std::string::npos) << r.out;
    EXPECT_EQ(type_of(h.path), h.type) << "replaced";
  }
  EXPECT_EQ(read_file(dir + "/victim.txt"), "keep me");
  EXPECT_FALSE(fs::exists(dir + "/nowhere"));
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << "temporary left: " << e.path();
}

std::string tiny_suite(const std::string& dir) {
  const std::string f = dir + "/tiny.json";
  write_file(f, R"({"name": "tiny", "instances": [")" + source_path("instances/fig7-10.json") +
                    R"("], "solvers": ["yoyo", "predetermined"]})");
  return f;
}

// A results database with two runs (shared by the tests of this file; built once).
const std::string& shared_db() {
  static const std::string db = [] {
    const std::string dir = temp_dir("paths-db");
    const std::string p = dir + "/results.sqlite";
    const CliRun r = cli({"run", tiny_suite(dir), "--db", p});
    EXPECT_EQ(r.code, 0) << r.out;
    return p;
  }();
  return db;
}

// A copy without WAL (VACUUM INTO writes an ordinary database file).
std::string copy_db(const std::string& dir, const std::string& name = "copy.sqlite") {
  const std::string p = dir + "/" + name;
  exec_sql(shared_db(), "VACUUM INTO '" + p + "'");
  return p;
}

const std::string kRamIn = std::string(AREABENCH_SOURCE_DIR) + "/tests/pe/data/ram.in";
const std::string kFig = source_path("instances/fig7-10.json");

std::string solution_file(const std::string& dir) {
  const CliRun r = cli({"solve", kFig, "--solver", "yoyo", "--json"});
  EXPECT_EQ(r.code, 0) << r.out;
  const std::string f = dir + "/solution.json";
  write_file(f, r.out.substr(r.out.find('{')));
  return f;
}

TEST(OutputPaths, ExportWaypointsAndRamIn) {
  const std::string dir = temp_dir("out-export");
  const std::string sol = solution_file(dir);
  expect_refused_everywhere(dir, "export waypoints", [&](const std::string& p) {
    return cli({"export", "waypoints", kFig, "--solution", sol, "--out", p});
  });
  const std::string d2 = temp_dir("out-ramin");
  expect_refused_everywhere(d2, "export ram-in", [&](const std::string& p) { return cli({"export", "ram-in", kFig, "--out", p}); });
  // A regular file is replaced, a new name created; a missing folder is refused.
  write_file(dir + "/plain.csv", "old");
  EXPECT_EQ(cli({"export", "waypoints", kFig, "--solution", sol, "--out", dir + "/plain.csv"}).code, 0);
  EXPECT_NE(read_file(dir + "/plain.csv"), "old");
  const CliRun missing = cli({"export", "waypoints", kFig, "--solution", sol, "--out", dir + "/no/such/w.csv"});
  EXPECT_EQ(refused_cleanly(missing, dir + "/no/such", "existing folder"), "");
  EXPECT_FALSE(fs::exists(dir + "/no"));
}

TEST(OutputPaths, TlLineGridAndOut) {
  const std::string d1 = temp_dir("out-tl-line");
  expect_refused_everywhere(d1, "tl --line", [&](const std::string& p) { return cli({"tl", "--ram-in", kRamIn, "--line", p}); });
  const std::string d2 = temp_dir("out-tl-grid");
  expect_refused_everywhere(d2, "tl --grid", [&](const std::string& p) {
    return cli({"tl", "--ram-in", kRamIn, "--line", d2 + "/ok.line", "--grid", p});
  });
  EXPECT_FALSE(fs::exists(d2 + "/ok.line"));  // refused before the PE ran
  const std::string d3 = temp_dir("out-tl-json");
  expect_refused_everywhere(d3, "tl --out", [&](const std::string& p) { return cli({"tl", kFig, "--out", p}); });
  const CliRun missing = cli({"tl", "--ram-in", kRamIn, "--line", d3 + "/none/tl.line"});
  EXPECT_EQ(refused_cleanly(missing, d3 + "/none", "existing folder"), "");
}

TEST(OutputPaths, DatabaseExportsAndCompare) {
  const std::string db = shared_db();
  for (const char* format : {"csv", "ompl"}) {
    const std::string d = temp_dir(std::string("out-runs-") + format);
    expect_refused_everywhere(d, std::string("export runs ") + format, [&](const std::string& p) {
      return cli({"export", "runs", "--db", db, "--format", format, "--out", p});
    });
  }
  const std::string d = temp_dir("out-compare");
  expect_refused_everywhere(d, "compare --out", [&](const std::string& p) { return cli({"compare", "--db", db, "--out", p}); });
  const CliRun missing = cli({"export", "runs", "--db", db, "--format", "ompl", "--out", d + "/none/o.db"});
  EXPECT_EQ(refused_cleanly(missing, d + "/none", "existing folder"), "");
  const CliRun ok = cli({"export", "runs", "--db", db, "--format", "ompl", "--out", d + "/o.db"});
  EXPECT_EQ(ok.code, 0) << ok.out;
  EXPECT_EQ(type_of(d + "/o.db"), static_cast<mode_t>(S_IFREG));
}

TEST(OutputPaths, GenerateFolder) {
  const std::string dir = temp_dir("out-generate");
  for (const auto& h : hostile_paths(dir)) {
    if (h.type == S_IFDIR || h.type == S_IFLNK) continue;  // a folder, or a link to one, is a folder
    const CliRun r = cli({"generate", "shelf", "--count", "1", "--out", h.path});
    EXPECT_EQ(refused_cleanly(r, h.path, h.word), "");
    EXPECT_EQ(type_of(h.path), h.type);
  }
  const CliRun deep = cli({"generate", "shelf", "--out", dir + "/a/b/c"});
  EXPECT_EQ(refused_cleanly(deep, dir + "/a/b/c", "parent"), "");
  EXPECT_FALSE(fs::exists(dir + "/a"));
  // A file of the batch that is a link: refused before any file is written.
  fs::create_directory(dir + "/batch");
  fs::create_symlink(dir + "/victim.txt", dir + "/batch/shelf-1-001.json");
  const CliRun link = cli({"generate", "shelf", "--count", "2", "--out", dir + "/batch"});
  EXPECT_EQ(refused_cleanly(link, dir + "/batch/shelf-1-001.json", "symbolic link"), "");
  EXPECT_FALSE(fs::exists(dir + "/batch/shelf-1-000.json"));
  EXPECT_EQ(read_file(dir + "/victim.txt"), "keep me");
}

TEST(InputFiles, DevicesFifosAndFoldersAreRefusedAtOnce) {
  const std::string dir = temp_dir("in-special");
  ASSERT_EQ(::mkfifo((dir + "/fifo").c_str(), 0644), 0);
  fs::create_directory(dir + "/folder");
  const std::string sol = solution_file(dir);
  for (const std::string& bad : {std::string("/dev/zero"), dir + "/fifo", dir + "/folder"}) {
    SCOPED_TRACE(bad);
    const std::vector<std::vector<std::string>> cmds = {
        {"validate", bad},
        {"run", bad, "--db", dir + "/r.sqlite"},
        {"tl", "--ram-in", bad, "--line", dir + "/tl.line"},
        {"export", "waypoints", kFig, "--solution", bad},
        {"export", "ram-in", kFig, "--field", "posterior", "--solution", sol, "--data", bad, "--out", dir + "/r.in"},
        {"route", "--policy", bad},
    };
    for (const auto& args : cmds) {
      const CliRun r = cli(args, 10, 1024);
      EXPECT_EQ(refused_cleanly(r, bad, "regular file"), "") << args[0];
    }
  }
  EXPECT_FALSE(fs::exists(dir + "/tl.line"));
}

TEST(InputFiles, SizeCap) {
  const std::string dir = temp_dir("in-cap");
  const std::string big = dir + "/big.json";
  write_file(big, R"({"name": "x")" + std::string(3 * 1024 * 1024, ' ') + "}");
  const CliRun r = cli({"validate", big}, 10, 1024, {"AREABENCH_MAX_INPUT_MB=2"});
  EXPECT_EQ(refused_cleanly(r, big, "AREABENCH_MAX_INPUT_MB"), "");
  EXPECT_NE(r.out.find("at most 2 MB"), std::string::npos) << r.out;
  const CliRun bad = cli({"validate", big}, 10, 1024, {"AREABENCH_MAX_INPUT_MB=abc"});
  EXPECT_EQ(refused_cleanly(bad, "", "AREABENCH_MAX_INPUT_MB"), "");
}

TEST(ResultsDatabase, DroppedTableAndJunkJsonAreBadInput) {
  const std::string dir = temp_dir("db-damaged");
  const std::string dropped = copy_db(dir);
  exec_sql(dropped, "DROP TABLE progress");
  for (const std::vector<std::string>& args : {std::vector<std::string>{"compare", "--db", dropped},
                                               {"export", "runs", "--db", dropped, "--format", "csv"}}) {
    const CliRun r = cli(args);
    EXPECT_EQ(refused_cleanly(r, dropped, "progress"), "") << args[0];
  }
  for (const char* column : {"path_json", "params_json", "stats_json"}) {
    SCOPED_TRACE(column);
    const std::string d = temp_dir(std::string("db-junk-") + column);
    const std::string junk = copy_db(d);
    exec_sql(junk, std::string("UPDATE runs SET ") + column + " = '{not json'");
    const CliRun r = cli({"compare", "--db", junk});
    EXPECT_EQ(refused_cleanly(r, junk, column), "");
  }
}

TEST(ResultsDatabase, ReadOnlyOrImmutableIsBadInput) {
  const std::string dir = temp_dir("db-readonly");
  const std::string db = copy_db(dir);
  const std::string suite = tiny_suite(dir);
  bool immutable = false;
  if (::geteuid() == 0) immutable = std::system(("chattr +i '" + db + "' 2>/dev/null").c_str()) == 0;
  if (!immutable) {
    if (::geteuid() == 0) GTEST_SKIP() << "root without chattr +i on this file system: permissions do not bind root";
    fs::permissions(db, fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
  }
  const CliRun r = cli({"run", suite, "--db", db});
  if (immutable) (void)std::system(("chattr -i '" + db + "'").c_str());
  EXPECT_EQ(refused_cleanly(r, db, "read-only"), "");
}

TEST(ResultsDatabase, FileSizeLimitIsAMessageNotASignal) {
  const std::string dir = temp_dir("db-fsize");
  // A new database under `ulimit -f` 8 KB: the schema does not fit; exit 2 with the reason.
  const CliRun fresh = cli({"run", tiny_suite(dir), "--db", dir + "/new.sqlite"}, 60, 4096, {"RLIMIT_FSIZE=8192"});
  EXPECT_EQ(fresh.signal, 0) << fresh.out;
  EXPECT_EQ(refused_cleanly(fresh, dir + "/new.sqlite", "file-size limit"), "");
  // An existing database that fills up part-way through a suite: every run recorded before is
  // kept, the one being recorded is rolled back, the file still opens.
  const std::string db = copy_db(dir);
  const std::string suite = dir + "/more.json";
  write_file(suite, R"({"name": "more", "seed": 3, "instances": [")" + source_path("instances/small.json") + "\", \"" + kFig +
                        R"("], "solvers": [{"spec": "exhaustive", "repetitions": 6}, "yoyo", "predetermined"]})");
  const auto size = fs::file_size(db);
  const CliRun r = cli({"run", suite, "--db", db}, 90, 4096, {"RLIMIT_FSIZE=" + std::to_string(size + 16384)});
  EXPECT_EQ(r.signal, 0) << r.out;
  if (r.code != 0) {
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(r.out.find(db), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("file-size limit"), std::string::npos) << r.out;
  }
  const CliRun after = cli({"export", "runs", "--db", db, "--format", "csv"});
  EXPECT_EQ(after.code, 0) << after.out;
  EXPECT_GE(std::count(after.out.begin(), after.out.end(), '\n'), 3) << after.out;  // header + the 2 runs it had
  // A file writer under the same limit: exit 2, nothing left behind.
  // (from a copy without WAL: reading a WAL database needs a 32 KB -shm file, above this limit)
  const CliRun ompl = cli({"export", "runs", "--db", copy_db(dir, "plain.sqlite"), "--format", "ompl", "--out", dir + "/o.db"}, 20, 4096,
                          {"RLIMIT_FSIZE=4096"});
  EXPECT_EQ(ompl.signal, 0) << ompl.out;
  EXPECT_EQ(refused_cleanly(ompl, dir + "/o.db", "--out"), "");
  EXPECT_FALSE(fs::exists(dir + "/o.db"));
  const CliRun tl = cli({"tl", "--ram-in", kRamIn, "--line", dir + "/tl.line"}, 30, 4096, {"RLIMIT_FSIZE=1024"});
  EXPECT_EQ(tl.signal, 0) << tl.out;
  EXPECT_EQ(tl.code, 2) << tl.out;
  EXPECT_NE(tl.out.find("file-size limit"), std::string::npos) << tl.out;
  EXPECT_EQ(tl.out.find("(Success)"), std::string::npos) << tl.out;
  EXPECT_FALSE(fs::exists(dir + "/tl.line"));
}

TEST(Messages, MarkdownEscapesUserNames) {
  const std::string dir = temp_dir("md-escape");
  const std::string db = copy_db(dir);
  exec_sql(db, "UPDATE instances SET name = ?", {"<script>alert(1)</script> | a&b"});
  const std::string out = dir + "/cmp.md";
  const CliRun r = cli({"compare", "--db", db, "--format", "md", "--out", out});
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string md = read_file(out);
  EXPECT_EQ(md.find("<script"), std::string::npos) << md;
  EXPECT_NE(md.find("&lt;script&gt;alert(1)&lt;/script&gt; \\| a&amp;b"), std::string::npos) << md;
}

TEST(Messages, SeedRangeEndsAtTheTrueMaximum) {
  const CliRun over = cli({"solve", kFig, "--solver", "yoyo", "--seed", "9223372036854775808"});
  EXPECT_EQ(refused_cleanly(over, "", "--seed"), "");
  EXPECT_NE(over.out.find("9223372036854775807]"), std::string::npos) << over.out;
  EXPECT_EQ(cli({"solve", kFig, "--solver", "yoyo", "--seed", "9223372036854775807"}).code, 0);
  const CliRun param = cli({"evaluate", kFig, "--problem", "yoyo_params:seed=9223372036854775808", "--params", "p=20,gamma=0.5"});
  EXPECT_EQ(param.code, 2) << param.out;
  EXPECT_EQ(param.out.find("9223372036854775808]"), std::string::npos) << param.out;
  EXPECT_NE(param.out.find("9223372036854775807]"), std::string::npos) << param.out;
  const CliRun list = cli({"list", "problems", "--json"});
  ASSERT_EQ(list.code, 0);
  EXPECT_EQ(list.out.find("9223372036854775808"), std::string::npos);
  EXPECT_EQ(list.out.find("9.223372036854776e+18"), std::string::npos);
}

TEST(Messages, CacheFolderWithoutParentIsRefused) {
  const std::string dir = temp_dir("cache-dir");
  const std::string cache = dir + "/a/b/c";
  std::string path;
  const json sol = json::parse(read_file(solution_file(dir)));
  for (const auto& z : sol["path_m"]) path += (path.empty() ? "" : ",") + z.dump();
  const CliRun r = cli({"evaluate", kFig, "--path", path, "--objective", "linear_tl"}, 30, 4096,
                       {"AREABENCH_CACHE_DIR=" + cache});
  EXPECT_EQ(refused_cleanly(r, cache, "AREABENCH_CACHE_DIR"), "");
  EXPECT_FALSE(fs::exists(dir + "/a"));
}

}  // namespace
}  // namespace areabench::robust
