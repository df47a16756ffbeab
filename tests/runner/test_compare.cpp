// compare on a hand-made database: known means, standard deviations, gaps, win rates, profiles, ECDF.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "areabench/runner/compare.hpp"
#include "areabench/runner/database.hpp"
#include "test_helpers.hpp"

namespace areabench::runner {
namespace {

struct Maker {
  Database& db;
  Database::RunIds ids;
  int n = 0;
  void run(long long inst, long long solver, int rep, const std::string& status, double value, bool has_value, double wall,
           std::vector<ProgressEvent> progress = {}, std::map<std::string, double> stats = {}) {
    RunSpec spec;
    spec.problem = "svp_path";
    spec.repetition = rep;
    spec.seed = 100 + n;
    spec.key = "run" + std::to_string(n++);
    SuiteSolver sv;
    RunResult r;
    r.status = areabench::status_from_string(status);
    r.wall_s = wall;
    r.cpu_s = wall;
    r.evaluations = 10;
    r.objective = "svp_variance";
    r.unit = "(m/s)^2*m^2";
    r.sense = areabench::Sense::Maximize;
    if (has_value) {
      r.objectives = {{"svp_variance.reduction", value, "(m/s)^2*m^2"}, {"svp_variance.reduction_percent", value / 2, "%"}};
      r.path_m = {5, 15};
    }
    r.progress = std::move(progress);
    r.stats = std::move(stats);
    Database::RunIds i = ids;
    i.instance = inst;
    i.solver = solver;
    db.insert_run(i, spec, sv, r);
  }
};

using test::named_instance;

// A database with one instance "A" and two solvers, "bnb" and "s2".
struct BoundDb {
  std::string dir;
  Database db;
  long long a = 0, s1 = 0, s2 = 0;
  Maker m;
  explicit BoundDb(const std::string& tag)
      : dir(test::temp_dir(tag)), db(dir + "/db.sqlite"), m{db, {0, 0, 0}} {
    Suite suite;
    m.ids.experiment = db.add_experiment(ExperimentContext{}, suite, 1, 1);
    SuiteInstance A;
    A.instance = named_instance("A");
    a = db.ensure_instance(A);
    s1 = db.ensure_solver("bnb");
    s2 = db.ensure_solver("s2");
  }
};

// A run that certifies a bound (bnb on timeout: stats "bound") gives the group its tightest
// proven bound and the reference's gap to it, in the markdown and the JSON.
TEST(Compare, ProvenBoundFromRunsThatCertifyOne) {
  BoundDb d("compare-bound");
  d.m.run(d.a, d.s1, 0, "timeout", 95, true, 1, {}, {{"bound", 125}});
  d.m.run(d.a, d.s1, 1, "timeout", 96, true, 1, {}, {{"bound", 120}});
  d.m.run(d.a, d.s2, 0, "feasible", 100, true, 1, {}, {{"bound", 90}});
  d.m.run(d.a, d.s2, 1, "error", 0, false, 1, {}, {{"bound", 50}});  // an error run certifies nothing
  const Comparison C = compare(load_runs(d.db));
  ASSERT_EQ(C.groups.size(), 1u);
  const CompareGroup& G = C.groups[0];
  // Runs certify their own bounds; compare takes the tightest (90), even below the best run (100):
  // then the reference lies beyond it and its gap to the bound is negative.
  ASSERT_TRUE(G.has_bound);
  EXPECT_DOUBLE_EQ(G.bound, 90);
  EXPECT_NE(G.bound_source.find("s2 (run "), std::string::npos) << G.bound_source;
  EXPECT_DOUBLE_EQ(G.reference, 100);
  EXPECT_DOUBLE_EQ(G.reference_gap_to_bound, (90.0 - 100.0) / 90.0);
  const nlohmann::json j = nlohmann::json::parse(format_json(C));
  EXPECT_DOUBLE_EQ(j["groups"][0]["bound"].get<double>(), 90);
  EXPECT_NE(format_markdown(C).find("Proven upper bound on the graph-path optimum: 90"), std::string::npos);
}

TEST(Compare, ValidBoundGivesTheReferencesDistanceToTheOptimum) {
  BoundDb d("compare-bound2");
  d.m.run(d.a, d.s1, 0, "timeout", 95, true, 1, {}, {{"bound", 125}});
  d.m.run(d.a, d.s1, 1, "timeout", 96, true, 1, {}, {{"bound", 120}});
  d.m.run(d.a, d.s2, 0, "feasible", 100, true, 1);
  const CompareGroup G = compare(load_runs(d.db)).groups.at(0);
  ASSERT_TRUE(G.has_bound);
  EXPECT_DOUBLE_EQ(G.bound, 120);  // the tightest upper bound
  EXPECT_DOUBLE_EQ(G.reference_gap_to_bound, 20.0 / 120.0);
  BoundDb none("compare-bound3");  // no run certifies a bound
  none.m.run(none.a, none.s2, 0, "feasible", 100, true, 1);
  EXPECT_FALSE(compare(load_runs(none.db)).groups.at(0).has_bound);
}

TEST(Compare, HandMadeDatabase) {
  const std::string dir = test::temp_dir("compare");
  Database db(dir + "/db.sqlite");
  Suite suite;
  suite.name = "hand";
  const long long exp = db.add_experiment(ExperimentContext{}, suite, 1, 1);
  SuiteInstance A, B;
  A.instance = named_instance("A", R"([{"objective": "svp_variance", "value": 100}])");
  B.instance = named_instance("B");
  const long long a = db.ensure_instance(A), b = db.ensure_instance(B);
  EXPECT_EQ(db.ensure_instance(A), a);  // idempotent
  const long long s1 = db.ensure_solver("s1"), s2 = db.ensure_solver("s2");
  Maker m{db, {exp, 0, 0}};
  m.run(a, s1, 0, "feasible", 90, true, 1, {{0.5, 3, 70}, {1.0, 6, 90}});
  m.run(a, s1, 1, "feasible", 80, true, 3);
  m.run(a, s2, 0, "optimal", 100, true, 10);
  m.run(a, s2, 1, "feasible", 95, true, 10);
  m.run(b, s1, 0, "optimal", 50, true, 4);
  m.run(b, s2, 0, "feasible", 40, true, 1);
  m.run(b, s2, 1, "error", 0, false, 1);

  CompareOptions o;
  o.solved_gap = 0.03;
  o.target_gaps = {0.1, 0.0};
  const Comparison C = compare(load_runs(db), o);
  ASSERT_EQ(C.groups.size(), 2u);
  ASSERT_EQ(C.solvers, (std::vector<std::string>{"s1", "s2"}));
  const CompareGroup& GA = C.groups[0];
  const CompareGroup& GB = C.groups[1];
  EXPECT_EQ(GA.reference_source, "best_known");
  EXPECT_DOUBLE_EQ(GA.reference, 100);
  EXPECT_EQ(GB.reference_source, "optimal run");
  EXPECT_DOUBLE_EQ(GB.reference, 50);

  const CompareCell& a1 = C.cells[GA.cells[0]];
  EXPECT_EQ(a1.solver, "s1");
  ASSERT_EQ(a1.objectives.size(), 2u);
  EXPECT_EQ(a1.objectives[0].name, "svp_variance.reduction");
  EXPECT_DOUBLE_EQ(a1.objectives[0].mean, 85);
  EXPECT_NEAR(a1.objectives[0].sd, std::sqrt(50.0), 1e-12);
  EXPECT_DOUBLE_EQ(a1.objectives[1].mean, 42.5);
  EXPECT_NEAR(a1.gap_mean, 0.15, 1e-12);
  EXPECT_NEAR(a1.gap_sd, std::sqrt(0.005), 1e-12);
  EXPECT_NEAR(a1.gap_best, 0.10, 1e-12);
  EXPECT_DOUBLE_EQ(a1.wall_mean, 2);
  EXPECT_NEAR(a1.wall_sd, std::sqrt(2.0), 1e-12);
  const CompareCell& a2 = C.cells[GA.cells[1]];
  EXPECT_DOUBLE_EQ(a2.objectives[0].mean, 97.5);
  EXPECT_NEAR(a2.gap_mean, 0.025, 1e-12);
  EXPECT_EQ(a2.statuses.at("optimal"), 1);
  EXPECT_EQ(a2.statuses.at("feasible"), 1);
  const CompareCell& b2 = C.cells[GB.cells[1]];
  EXPECT_EQ(b2.runs, 2);
  EXPECT_EQ(b2.with_value, 1);
  EXPECT_EQ(b2.statuses.at("error"), 1);
  EXPECT_NEAR(b2.gap_mean, 0.2, 1e-12);

  // Win rates over cross pairs: A: s1 loses 4 of 4; B: s1 beats 40 and the valueless run.
  for (const auto& w : C.win_rates) {
    if (w.a == "s1") {
      EXPECT_EQ(w.wins, 2);
      EXPECT_EQ(w.losses, 4);
      EXPECT_NEAR(w.rate(), 1.0 / 3, 1e-12);
    } else {
      EXPECT_NEAR(w.rate(), 2.0 / 3, 1e-12);
    }
  }
  // Quality profile: A ratios s1 1 + 12.5/97.5, s2 1; B ratios s1 1, s2 1 + 10/50.
  const Curve1D& q1 = C.quality_profile[0];
  const Curve1D& q2 = C.quality_profile[1];
  EXPECT_DOUBLE_EQ(q1.at(1.0), 0.5);
  EXPECT_DOUBLE_EQ(q1.at(1.128), 0.5);
  EXPECT_DOUBLE_EQ(q1.at(1.1283), 1.0);
  ASSERT_EQ(q1.points.size(), 2u);
  EXPECT_NEAR(q1.points[1].first, 1 + 12.5 / 97.5, 1e-12);
  EXPECT_DOUBLE_EQ(q2.at(1.0), 0.5);
  EXPECT_DOUBLE_EQ(q2.at(1.19), 0.5);
  EXPECT_DOUBLE_EQ(q2.at(1.2), 1.0);
  // Time profile (solved: mean gap <= 3%): A solved by s2 only, B by s1 only.
  EXPECT_DOUBLE_EQ(C.time_profile[0].at(1.0), 0.5);
  EXPECT_DOUBLE_EQ(C.time_profile[0].at(1e9), 0.5);
  EXPECT_DOUBLE_EQ(C.time_profile[1].at(1.0), 0.5);
  // ECDF of s1: 3 runs x 2 targets; hits at 1.0 s (gap 10%) and 4.0 s (B, both targets).
  const Curve1D& e1 = C.ecdf[0];
  EXPECT_DOUBLE_EQ(e1.at(0.99), 0.0);
  EXPECT_DOUBLE_EQ(e1.at(1.0), 1.0 / 6);
  EXPECT_DOUBLE_EQ(e1.at(4.0), 0.5);
  EXPECT_DOUBLE_EQ(e1.at(1e9), 0.5);

  // The formats carry the same numbers; the CLI prints them.
  const auto j = nlohmann::json::parse(format_json(C));
  EXPECT_DOUBLE_EQ(j["groups"][0]["solvers"][0]["objectives"][0]["mean"].get<double>(), 85);
  EXPECT_DOUBLE_EQ(j["groups"][0]["reference"].get<double>(), 100);
  const std::string csv = format_csv(C);
  // Full precision: the shortest text that reads back to the same double (sd = √50, gap 0.15).
  const std::string row = "A,svp_path,s1,2,2,feasible:2,100,best_known,svp_variance.reduction,(m/s)^2*m^2,2,85,";
  const size_t at = csv.find(row);
  ASSERT_NE(at, std::string::npos) << csv;
  char* end = nullptr;
  const double sd = std::strtod(csv.c_str() + at + row.size(), &end);
  EXPECT_EQ(sd, a1.objectives[0].sd) << csv;
  EXPECT_EQ(std::strtod(end + 1, nullptr), a1.gap_mean) << csv;
  const std::string md = format_markdown(C);
  EXPECT_NE(md.find("| `s1` | 2 | feasible:2 | 85 ± 7.07 | 15% ± 7.07% | 10% |"), std::string::npos) << md;
  const auto r = test::cli("compare --db '" + dir + "/db.sqlite' --format json");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(nlohmann::json::parse(r.output)["groups"][1]["reference_source"], "optimal run");
  EXPECT_EQ(test::cli("compare --db '" + dir + "/none.sqlite'").code, 2);
}

TEST(Compare, RunBeyondTheOptimumBecomesTheReference) {
  const std::string dir = test::temp_dir("compare-beyond");
  Database db(dir + "/db.sqlite");
  Suite suite;
  const long long exp = db.add_experiment(ExperimentContext{}, suite, 1, 1);
  SuiteInstance A;
  A.instance = named_instance("A");
  const long long a = db.ensure_instance(A);
  const long long graph = db.ensure_solver("graph"), cont = db.ensure_solver("continuous");
  Maker m{db, {exp, 0, 0}};
  m.run(a, graph, 0, "optimal", 50, true, 1);   // the graph optimum
  m.run(a, cont, 0, "feasible", 55, true, 1);   // off-graph depths do better
  m.run(a, cont, 1, "unsupported", 0, false, 0);  // no contest: not counted in win rates
  const Comparison C = compare(load_runs(db));
  ASSERT_EQ(C.win_rates.size(), 2u);
  for (const auto& w : C.win_rates) EXPECT_EQ(w.wins + w.losses + w.ties, 1) << w.a;
  ASSERT_EQ(C.groups.size(), 1u);
  EXPECT_DOUBLE_EQ(C.groups[0].reference, 55);
  EXPECT_EQ(C.groups[0].reference_source, "best run (beats the optimal run)");
  EXPECT_NEAR(C.cells[C.groups[0].cells[0]].gap_mean, 5.0 / 55, 1e-12);
  EXPECT_DOUBLE_EQ(C.cells[C.groups[0].cells[1]].gap_mean, 0);
}

TEST(Compare, EcdfOverEvaluationsWithLogSpacedTargets) {
  const std::vector<double> T = ecdf_gap_targets();
  ASSERT_EQ(T.size(), 82u);  // 10^0 .. 10^-8 in tenths of a decade, and 0
  EXPECT_DOUBLE_EQ(T.front(), 1.0);
  EXPECT_NEAR(T[80], 1e-8, 1e-22);
  EXPECT_EQ(T.back(), 0.0);
  for (size_t k = 1; k <= 80; ++k) EXPECT_NEAR(T[k - 1] / T[k], std::pow(10.0, 0.1), 1e-12) << k;

  const std::string dir = test::temp_dir("compare-ecdf-evals");
  Database db(dir + "/db.sqlite");
  Suite suite;
  const long long exp = db.add_experiment(ExperimentContext{}, suite, 1, 1);
  SuiteInstance A;
  A.instance = named_instance("A", R"([{"objective": "svp_variance", "value": 100}])");
  const long long a = db.ensure_instance(A);
  const long long s1 = db.ensure_solver("s1"), s2 = db.ensure_solver("s2");
  Maker m{db, {exp, 0, 0}};
  // s1 improves to gaps 50 %, 10 %, 1 %, 0 at 1, 10, 100, 1000 evaluations.
  m.run(a, s1, 0, "optimal", 100, true, 1, {{0.1, 1, 50}, {0.2, 10, 90}, {0.3, 100, 99}, {0.4, 1000, 100}});
  // s2 has no progress events: its final value (gap 10 %) counts at its 10 evaluations.
  m.run(a, s2, 0, "feasible", 90, true, 1);
  m.run(a, s2, 1, "unsupported", 0, false, 0);  // excluded
  const Comparison C = compare(load_runs(db));
  ASSERT_EQ(C.ecdf_evaluations.size(), 2u);
  const Curve1D& e1 = C.ecdf_evaluations[0];
  const Curve1D& e2 = C.ecdf_evaluations[1];
  EXPECT_EQ(e1.solver, "s1");
  // Targets met: gap 50 % meets 10^-0.0 .. 10^-0.3 (4), 10 % meets k <= 10 (11), 1 % k <= 20 (21), 0 all 82.
  EXPECT_DOUBLE_EQ(e1.at(0.5), 0.0);
  EXPECT_DOUBLE_EQ(e1.at(1), 4.0 / 82);
  EXPECT_DOUBLE_EQ(e1.at(9), 4.0 / 82);
  EXPECT_DOUBLE_EQ(e1.at(10), 11.0 / 82);
  EXPECT_DOUBLE_EQ(e1.at(100), 21.0 / 82);
  EXPECT_DOUBLE_EQ(e1.at(999), 21.0 / 82);
  EXPECT_DOUBLE_EQ(e1.at(1000), 1.0);
  EXPECT_DOUBLE_EQ(e2.at(9), 0.0);
  EXPECT_DOUBLE_EQ(e2.at(10), 11.0 / 82);
  EXPECT_DOUBLE_EQ(e2.at(1e12), 11.0 / 82);
  // The time ECDF (default 4 targets) is unchanged beside it: s1 reaches 10 % at 0.2 s.
  EXPECT_DOUBLE_EQ(C.ecdf[0].at(0.2), 1.0 / 4);

  const auto j = nlohmann::json::parse(format_json(C));
  ASSERT_EQ(j["ecdf_evaluation_targets"].size(), 82u);
  ASSERT_EQ(j["ecdf_evaluations"].size(), 2u);
  EXPECT_EQ(j["ecdf_evaluations"][0]["solver"], "s1");
  ASSERT_EQ(j["ecdf_evaluations"][0]["points"].size(), 4u);
  EXPECT_DOUBLE_EQ(j["ecdf_evaluations"][0]["points"][1][0].get<double>(), 10);
  EXPECT_DOUBLE_EQ(j["ecdf_evaluations"][0]["points"][1][1].get<double>(), 11.0 / 82);
  const std::string md = format_markdown(C);
  EXPECT_NE(md.find("ECDF of evaluations to reach target gaps"), std::string::npos) << md;
  EXPECT_NE(md.find("| `s1` | 0.134 | 0.256 | 1 |"), std::string::npos) << md;
}

}  // namespace
}  // namespace areabench::runner
