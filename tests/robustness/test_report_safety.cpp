// The report (issue 8, classes 1 and 7): nothing from the database reaches a shell or runs inside
// gnuplot; --out takes any folder name and refuses a file; two instances with one name get two
// sets of figures.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cstdlib>
#include <filesystem>
#include <set>
#include <nlohmann/json.hpp>

#include "robust_helpers.hpp"

namespace areabench::robust {
namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

bool have_gnuplot() { return fs::exists("/usr/bin/gnuplot") || std::getenv("AREABENCH_GNUPLOT"); }

void exec(const std::string& db, const std::string& sql, const std::vector<std::string>& binds = {}) {
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &h), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(h, sql.c_str(), -1, &st, nullptr), SQLITE_OK) << sqlite3_errmsg(h);
  for (size_t i = 0; i < binds.size(); ++i)
    sqlite3_bind_text(st, static_cast<int>(i + 1), binds[i].c_str(), -1, SQLITE_TRANSIENT);
  EXPECT_EQ(sqlite3_step(st), SQLITE_DONE) << sqlite3_errmsg(h);
  sqlite3_finalize(st);
  sqlite3_close(h);
}

std::string small_db(const std::string& dir) {
  const std::string suite = dir + "/suite.json", db = dir + "/db.sqlite";
  write_file(suite, R"({"name": "rep", "instances": [")" + source_path("instances/fig7-10.json") +
                        R"("], "solvers": ["yoyo", "predetermined"]})");
  const CliRun r = cli({"run", suite, "--db", db});
  EXPECT_EQ(r.code, 0) << r.out;
  return db;
}

TEST(ReportSafety, HostileNamesRunNothing) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not installed";
  const std::string dir = temp_dir("inject");
  const std::string db = small_db(dir);
  const std::string m1 = dir + "/pwned-newline", m2 = dir + "/pwned-backquote", m3 = dir + "/pwned-spec";
  // Names as a foreign or older writer might have stored them (validate refuses these now).
  exec(db, "UPDATE instances SET name = ?", {"evil'\"\nsystem 'touch " + m1 + "'\n`touch " + m2 + "` @x \\"});
  exec(db, "UPDATE solver_configs SET spec = spec || ? WHERE spec = 'yoyo'", {"`touch " + m3 + "`'\"\n!touch " + m3});
  const std::string out = dir + "/report";
  const CliRun r = cli({"report", "--db", db, "--out", out}, 120);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_FALSE(fs::exists(m1));
  EXPECT_FALSE(fs::exists(m2));
  EXPECT_FALSE(fs::exists(m3));
  EXPECT_TRUE(fs::exists(out + "/index.html"));
  int svg = 0;
  for (const auto& e : fs::directory_iterator(out)) svg += e.path().extension() == ".svg";
  EXPECT_GE(svg, 4);
}

TEST(ReportSafety, OutPathsWithQuotesSpacesAndFiles) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not installed";
  const std::string dir = temp_dir("outpath");
  const std::string db = small_db(dir);
  const std::string odd = dir + "/it's rep $(touch x) `y`";
  const CliRun ok = cli({"report", "--db", db, "--out", odd}, 120);
  EXPECT_EQ(ok.code, 0) << ok.out;
  EXPECT_TRUE(fs::exists(odd + "/index.html"));
  EXPECT_FALSE(fs::exists(dir + "/x"));
  const std::string file = dir + "/a-file";
  write_file(file, "keep me");
  const CliRun onto = cli({"report", "--db", db, "--out", file});
  EXPECT_EQ(refused_cleanly(onto, file, ""), "");
  EXPECT_EQ(read_file(file), "keep me");
  const CliRun under = cli({"report", "--db", db, "--out", file + "/sub"});
  EXPECT_EQ(refused_cleanly(under, file, ""), "");
}

// A link planted at a figure's file (NAME.svg, which gnuplot would have opened and written through)
// is refused like every other output path: exit 2, the link and its target untouched, and no
// gnuplot temporary left in the folder.
TEST(ReportSafety, LinkAtAFigureIsRefusedNotWrittenThrough) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not installed";
  const std::string dir = temp_dir("svglink");
  const std::string db = small_db(dir);
  const std::string first = dir + "/first";
  ASSERT_EQ(cli({"report", "--db", db, "--out", first}, 120).code, 0);
  std::string figure;
  for (const auto& e : fs::directory_iterator(first))
    if (e.path().extension() == ".svg") figure = e.path().filename().string();
  ASSERT_FALSE(figure.empty());
  const std::string out = dir + "/second", victim = dir + "/victim.txt";
  fs::create_directory(out);
  write_file(victim, "keep me");
  fs::create_symlink(victim, out + "/" + figure);
  const CliRun r = cli({"report", "--db", db, "--out", out}, 120);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("symbolic link"), std::string::npos) << r.out;
  EXPECT_EQ(read_file(victim), "keep me");
  EXPECT_TRUE(fs::is_symlink(out + "/" + figure));
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_EQ(e.path().filename().string().rfind(".figure-", 0), std::string::npos) << e.path();
}

TEST(ReportSafety, SameNameDifferentContentNeverOverwrites) {
  const std::string dir = temp_dir("samename");
  json a = json::parse(read_file(source_path("instances/fig7-10.json")), nullptr, true, true);
  json b = a;
  b["svp"]["Lr_m"] = b["svp"]["Lr_m"].get<double>() / 2;  // same name, other content
  write_file(dir + "/a.json", a.dump());
  write_file(dir + "/b.json", b.dump());
  const std::string suite = dir + "/suite.json", db = dir + "/db.sqlite";
  write_file(suite, R"({"name": "twins", "instances": [")" + dir + "/a.json\", \"" + dir + R"(/b.json"], "solvers": ["yoyo"]})");
  ASSERT_EQ(cli({"run", suite, "--db", db}).code, 0);
  const CliRun cmp = cli({"compare", "--db", db, "--format", "json"});
  ASSERT_EQ(cmp.code, 0) << cmp.out;
  const json c = json::parse(cmp.out);
  std::set<std::string> names;
  for (const auto& g : c.at("groups")) names.insert(g.at("instance").get<std::string>());
  EXPECT_EQ(names.size(), 2u) << cmp.out;  // "fig7-10 [hash8]" twice, disambiguated
  for (const auto& n : names) EXPECT_NE(n.find("fig7-10 ["), std::string::npos) << n;
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not installed";
  const std::string out = dir + "/report";
  const CliRun r = cli({"report", "--db", db, "--out", out, "--figures", "all"}, 120);
  ASSERT_EQ(r.code, 0) << r.out;
  int maps = 0;  // one sigma map print figure per (instance, problem) group
  for (const auto& e : fs::directory_iterator(out))
    maps += e.path().extension() == ".svg" && e.path().filename().string().find("-sigma") != std::string::npos;
  EXPECT_EQ(maps, 2);
}

}  // namespace
}  // namespace areabench::robust
