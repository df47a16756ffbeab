// The typed figures of yoyo_params runs (param_study.hpp, runs.study_json): what the database holds
// equals the grid the solver scored, the tracks are the runs' own, old result keys still read, and
// the report's yoyo section draws those numbers.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "areabench/runner/database.hpp"
#include "areabench/runner/param_study.hpp"
#include "test_helpers.hpp"

namespace areabench::runner {
namespace {

TEST(ParamStudy, LegacyResultKeysReadBack) {
  const std::map<std::string, double> stats = {{"f(p=20,gamma=0.5)", 10.5}, {"se(p=20,gamma=0.5)", 0.25},
                                               {"dse(p=20,gamma=0.5)", 0},  {"f(p=10,gamma=inf)", 12},
                                               {"se(p=30,gamma=1)", 1},     {"generations", 3}};
  const ParamStudy s = study_from_legacy_stats(stats);
  ASSERT_EQ(s.points.size(), 2u);  // an se without its f is no point
  EXPECT_EQ(s.variables, (std::vector<std::string>{"p", "gamma"}));
  EXPECT_EQ(s.points[0].x, (std::vector<double>{10, HUGE_VAL}));
  EXPECT_EQ(s.points[0].f, 12);
  EXPECT_TRUE(std::isnan(s.points[0].se));
  EXPECT_EQ(s.points[1].x, (std::vector<double>{20, 0.5}));
  EXPECT_EQ(s.points[1].f, 10.5);
  EXPECT_EQ(s.points[1].se, 0.25);
  EXPECT_EQ(s.points[1].dse, 0);
  EXPECT_EQ(find_point(s, {20, 0.5 + 1e-12}), &s.points[1]);
  EXPECT_EQ(find_point(s, {20, 0.6}), nullptr);
  EXPECT_TRUE(study_from_legacy_stats({{"generations", 3}}).empty());
}

TEST(ParamStudy, JsonRoundTripKeepsInfinityAndMissingFigures) {
  ParamStudy s;
  s.variables = {"p", "gamma"};
  s.points.push_back({{20, HUGE_VAL}, 3.5, std::nan(""), 0.125});
  s.tracks.push_back({"gamma=inf", {20, HUGE_VAL}, 0, {{{0, 5}}, {{100, 80}}}, {{{0, 5, 1500.25}}, {{50, 40, std::nan("")}}}});
  const ParamStudy b = study_from_json(study_to_json(s));
  ASSERT_EQ(b.points.size(), 1u);
  EXPECT_EQ(b.points[0].x[1], HUGE_VAL);
  EXPECT_EQ(b.points[0].f, 3.5);
  EXPECT_TRUE(std::isnan(b.points[0].se));
  EXPECT_EQ(b.points[0].dse, 0.125);
  ASSERT_EQ(b.tracks.size(), 1u);
  EXPECT_EQ(b.tracks[0].label, "gamma=inf");
  EXPECT_EQ(b.tracks[0].params[1], HUGE_VAL);
  EXPECT_EQ(b.tracks[0].vertices_m[1][1], 80);
  EXPECT_EQ(b.tracks[0].samples[0][2], 1500.25);
  EXPECT_TRUE(std::isnan(b.tracks[0].samples[1][2]));
  EXPECT_EQ(study_to_json(ParamStudy{}), "");
  EXPECT_THROW(study_from_json("{\"points\": 3}"), std::runtime_error);
}

// A grid and an NLopt run of yoyo_params (cheap SVP evaluator, 3 truths): the database's typed grid
// equals the one each solver wrote into its result keys, point for point; the tracks are those of
// the solution, the empirical pair and gamma = inf; the report's yoyo section draws the same cells.
TEST(ParamStudy, YoyoGridInTheDatabaseEqualsTheSolversGrid) {
  const std::string dir = test::temp_dir("param-study");
  test::write_file(dir + "/suite.json", R"({"seed": 2, "repetitions": 1, "budget": {"time_s": 30}, "instances": [")" +
                                             test::instance_path("mb06-b5.json") +
                                             R"("], "problems": ["yoyo_params:evaluator=svp,truths=3"], "solvers": ["grid", "nlopt_gamma"]})");
  ASSERT_EQ(test::cli("run '" + dir + "/suite.json' --db '" + dir + "/db.sqlite'").code, 0);
  std::vector<StoredRun> runs;
  {
    Database db(dir + "/db.sqlite", true);
    runs = load_runs(db);
  }
  ASSERT_EQ(runs.size(), 2u);
  size_t grid_points = 0;
  for (const auto& r : runs) {
    SCOPED_TRACE(r.solver);
    const ParamStudy keys = study_from_legacy_stats(r.stats);  // the solver's own record of its grid
    ASSERT_GE(keys.points.size(), 4u);
    ASSERT_EQ(r.study.points.size(), keys.points.size());
    for (const auto& k : keys.points) {
      const ScoredPoint* q = find_point(r.study, k.x);
      ASSERT_NE(q, nullptr) << k.x[0] << ", " << k.x[1];
      EXPECT_EQ(q->f, k.f);
      EXPECT_EQ(q->se, k.se);
      EXPECT_NEAR(q->dse, k.dse, 1e-9 * std::abs(k.dse));
    }
    // The solution is the best point the solver scored (on the validation stream; the run's value
    // is the problem's report on the test stream, another number).
    double fmin = HUGE_VAL;
    for (const auto& q : r.study.points) fmin = std::min(fmin, q.f);
    ASSERT_NE(find_point(r.study, r.params), nullptr);
    EXPECT_EQ(find_point(r.study, r.params)->f, fmin);
    ASSERT_EQ(r.study.tracks.size(), 3u);
    EXPECT_EQ(r.study.tracks[0].label, "solution");
    EXPECT_EQ(r.study.tracks[0].params, r.params);
    EXPECT_EQ(r.study.tracks[1].params, (std::vector<double>{20, 0.5}));  // the instance's empirical pair
    EXPECT_EQ(r.study.tracks[2].params[1], HUGE_VAL);
    for (const auto& t : r.study.tracks) {
      ASSERT_GE(t.vertices_m.size(), 2u);
      EXPECT_EQ(t.vertices_m.front()[0], 0);
      EXPECT_NEAR(t.vertices_m.back()[0], 10000, 1e-6);  // mb06-b5: a 10 km section
      ASSERT_FALSE(t.samples.empty());
      EXPECT_LE(t.samples.size(), static_cast<size_t>(kMaxTrackSamples));
      for (const auto& q : t.samples) EXPECT_GT(q[2], 1400);  // measured sound speed, m/s
    }
    if (r.solver == "grid") grid_points = r.study.points.size();
  }
  // The report draws the grid run's points as the heat map's cells, one per point.
  ASSERT_EQ(test::cli("report --db '" + dir + "/db.sqlite' --out '" + dir + "/out'").code, 0);
  const std::string js = test::read_file(dir + "/out/data/report-data.js");
  const auto data = nlohmann::json::parse(js.substr(js.find('{'), js.rfind('}') - js.find('{') + 1));
  bool drawn = false;
  for (const auto& s : data["sections"])
    if (s["id"].get<std::string>().rfind("yoyo-", 0) == 0) {
      ASSERT_EQ(s["charts"].size(), 2u);
      EXPECT_EQ(s["charts"][0]["cells"].size(), grid_points);
      EXPECT_EQ(s["charts"][1]["series"].size(), 3u);  // grid optimum, empirical, gamma = inf
      drawn = true;
    }
  EXPECT_TRUE(drawn);

  // A database written before runs.study_json (the column dropped): the grid comes from the legacy
  // result keys, equal to the typed one; no tracks, so the report draws the heat map alone.
  std::filesystem::copy_file(dir + "/db.sqlite", dir + "/old.sqlite");
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open((dir + "/old.sqlite").c_str(), &h), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(h, "ALTER TABLE runs DROP COLUMN study_json", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(h);
  std::vector<StoredRun> old;
  {
    Database db(dir + "/old.sqlite", true);
    old = load_runs(db);
  }
  ASSERT_EQ(old.size(), runs.size());
  for (size_t i = 0; i < old.size(); ++i) {
    ASSERT_EQ(old[i].study.points.size(), runs[i].study.points.size());
    for (const auto& q : old[i].study.points) EXPECT_EQ(find_point(runs[i].study, q.x)->f, q.f);
    EXPECT_TRUE(old[i].study.tracks.empty());
  }
  ASSERT_EQ(test::cli("report --db '" + dir + "/old.sqlite' --out '" + dir + "/out-old'").code, 0);
  const std::string js_old = test::read_file(dir + "/out-old/data/report-data.js");
  const auto data_old = nlohmann::json::parse(js_old.substr(js_old.find('{'), js_old.rfind('}') - js_old.find('{') + 1));
  bool drawn_old = false;
  for (const auto& s : data_old["sections"])
    if (s["id"].get<std::string>().rfind("yoyo-", 0) == 0) {
      ASSERT_EQ(s["charts"].size(), 1u);
      EXPECT_EQ(s["charts"][0]["cells"].size(), grid_points);
      drawn_old = true;
    }
  EXPECT_TRUE(drawn_old);

  // A damaged study (not JSON; a number past the double range; the wrong type) is bad input:
  // exit 2 naming the database, the column and the run, never a crash or a half-read grid.
  for (const char* junk : {"{not json", R"({"variables":["p"],"points":[{"x":[1e999],"f":1,"se":1,"dse":1}],"tracks":[]})",
                           R"({"variables":"p","points":[],"tracks":[]})"}) {
    SCOPED_TRACE(junk);
    const std::string bad = dir + "/bad.sqlite";
    std::filesystem::remove(bad);
    std::filesystem::copy_file(dir + "/db.sqlite", bad);
    sqlite3* b = nullptr;
    ASSERT_EQ(sqlite3_open(bad.c_str(), &b), SQLITE_OK);
    sqlite3_stmt* st = nullptr;
    ASSERT_EQ(sqlite3_prepare_v2(b, "UPDATE runs SET study_json = ? WHERE id = (SELECT min(id) FROM runs)", -1, &st, nullptr),
              SQLITE_OK);
    sqlite3_bind_text(st, 1, junk, -1, SQLITE_TRANSIENT);
    ASSERT_EQ(sqlite3_step(st), SQLITE_DONE);
    sqlite3_finalize(st);
    sqlite3_close(b);
    const auto r = test::cli("compare --db '" + bad + "'");
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("runs.study_json (run id"), std::string::npos) << r.output;
  }
}

// An external solver (the ask-tell pipe's (1+1)-ES) writes no result keys: its study comes from
// the problem all the same, one point per distinct (p, gamma) it had scored.
TEST(ParamStudy, AnExternalSolverGetsItsStudyFromTheProblem) {
  const std::string dir = test::temp_dir("param-study-external");
  test::write_file(dir + "/suite.json", R"({"seed": 1, "repetitions": 1, "budget": {"time_s": 20, "evaluations": 12}, "instances": [")" +
                                             test::instance_path("mb06-b5.json") +
                                             R"("], "problems": ["yoyo_params:evaluator=svp,truths=3"], "solvers": [{"external": )"
                                             R"({"name": "one_plus_one_es", "version": "1", "command": ["/usr/bin/python3", ")" +
                                             std::string(AREABENCH_SOURCE_DIR) + R"(/examples/pipe/one_plus_one_es.py"]}}]})");
  ASSERT_EQ(test::cli("run '" + dir + "/suite.json' --db '" + dir + "/db.sqlite'").code, 0);
  Database db(dir + "/db.sqlite", true);
  const std::vector<StoredRun> runs = load_runs(db);
  ASSERT_EQ(runs.size(), 1u);
  const StoredRun& r = runs[0];
  ASSERT_TRUE(r.has_value) << r.message;
  EXPECT_TRUE(study_from_legacy_stats(r.stats).empty());
  ASSERT_GE(r.study.points.size(), 2u);
  EXPECT_LE(r.study.points.size(), 12u);  // at most the evaluation budget
  ASSERT_NE(find_point(r.study, r.params), nullptr);
  ASSERT_EQ(r.study.tracks.size(), 3u);
  EXPECT_EQ(r.study.tracks[0].params, r.params);
}

// The yoyo sections follow report --family-figures like the maps: the first member of a generated
// family by default, every member with -1.
TEST(ParamStudy, YoyoSectionsFollowFamilyFigures) {
  const std::string dir = test::temp_dir("param-study-family");
  test::write_file(dir + "/suite.json", R"({"seed": 1, "repetitions": 1, "instances": [{"generate": "size-1", "count": 3, "seed": 2}],)"
                                        R"( "problems": ["yoyo_params:evaluator=svp,truths=2"], "solvers": ["grid"]})");
  ASSERT_EQ(test::cli("run '" + dir + "/suite.json' --db '" + dir + "/db.sqlite'").code, 0);
  auto yoyo_sections = [&](const std::string& out, const std::string& extra) {
    EXPECT_EQ(test::cli("report --db '" + dir + "/db.sqlite' --out '" + dir + "/" + out + "' " + extra).code, 0);
    const std::string js = test::read_file(dir + "/" + out + "/data/report-data.js");
    const auto data = nlohmann::json::parse(js.substr(js.find('{'), js.rfind('}') - js.find('{') + 1));
    int n = 0;
    for (const auto& s : data["sections"]) n += s["id"].get<std::string>().rfind("yoyo-", 0) == 0;
    return n;
  };
  EXPECT_EQ(yoyo_sections("out", ""), 1);
  EXPECT_EQ(yoyo_sections("all", "--family-figures -1"), 3);
}

}  // namespace
}  // namespace areabench::runner
