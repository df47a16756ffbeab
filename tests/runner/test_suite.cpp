// Suite parsing, bad suite files (exit 2 naming file and field), seeds, and the instance generator.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "areabench/errors.hpp"
#include "areabench/graph.hpp"
#include "areabench/registry.hpp"
#include "areabench/runner/generate.hpp"
#include "areabench/runner/significance.hpp"
#include "areabench/runner/suite.hpp"
#include "report_scaling.hpp"
#include "test_helpers.hpp"

namespace areabench::runner {
namespace {

using test::cli;
using test::instance_path;

const std::string kInstances = std::string(AREABENCH_SOURCE_DIR) + "/instances";

TEST(Suite, ParsesFilesGlobsGeneratedWildcardAndOverrides) {
  const std::string text = R"({
    // comments are allowed
    "name": "t", "seed": 42, "repetitions": 3,
    "budget": {"time_s": 4, "evaluations": 1000},
    "instances": ["fig7-10.json", "sm*.json", "fig7-10.json", {"generate": "shelf", "count": 2, "seed": 9}],
    "solvers": ["*", {"spec": "exhaustive:max_paths=1e7", "repetitions": 1, "budget": {"time_s": 2, "hard_limit_s": 5}},
                "yoyo"]
  })";
  const Suite s = parse_suite(text, kInstances + "/suite.json");
  EXPECT_EQ(s.name, "t");
  EXPECT_EQ(s.seed, 42u);
  ASSERT_EQ(s.instances.size(), 4u);  // the duplicate fig7-10 is dropped
  EXPECT_EQ(s.instances[0].instance.name, "fig7-10");
  EXPECT_EQ(s.instances[1].instance.name, "small");
  EXPECT_EQ(s.instances[2].source, "generate:shelf/9/0");
  EXPECT_EQ(s.problems, std::vector<std::string>{"svp_path"});
  // Every registered solver once; exhaustive with its override (default max_paths dropped).
  ASSERT_EQ(s.solvers.size(), solver_registry().all().size());
  std::set<std::string> specs;
  for (const auto& v : s.solvers) {
    specs.insert(v.spec);
    if (v.spec == "exhaustive") {
      EXPECT_EQ(v.repetitions, 1);
      EXPECT_DOUBLE_EQ(v.budget.time_limit_s, 2);
      EXPECT_EQ(v.budget.max_evaluations, 1000);
      EXPECT_DOUBLE_EQ(v.hard_limit_s, 5);
    } else {
      // The suite's repetitions apply to stochastic solvers; a deterministic one runs once.
      EXPECT_EQ(v.repetitions, deterministic_solver(v.spec) ? 1 : 3) << v.spec;
      EXPECT_DOUBLE_EQ(v.budget.time_limit_s, 4);
      EXPECT_DOUBLE_EQ(v.hard_limit_s, 2 * 4 + 30);
    }
  }
  for (const auto& info : solver_registry().all()) EXPECT_TRUE(specs.count(info.name)) << info.name;

  // "*" runs a solver only where it takes the problem's decision spaces (svp_path: graph paths and
  // continuous depths); the explicitly named yoyo and exhaustive run anyway.
  const auto runs = expand_runs(s);
  size_t expected = 0, skipped = 0;
  for (const auto& v : s.solvers) {
    const bool takes = solver_takes_problem(solver_registry().get(v.spec), problem_registry().get("svp_path"));
    EXPECT_EQ(v.wildcard, v.spec != "exhaustive" && v.spec != "yoyo") << v.spec;
    (takes || !v.wildcard ? expected : skipped) += v.repetitions * s.instances.size();
  }
  EXPECT_EQ(runs.size(), expected);
  EXPECT_GT(skipped, 0u);  // the yoyo_params and adaptive_routing solvers
  std::set<std::string> keys;
  for (const auto& r : runs) {
    keys.insert(r.key);
    EXPECT_EQ(r.seed, run_seed(42, s.instances[r.instance].instance.content_hash, s.solvers[r.solver].spec, r.repetition));
    EXPECT_LT(r.seed, 1ull << 63);
  }
  EXPECT_EQ(keys.size(), runs.size());
}

TEST(Suite, DeterministicSolversRunOnceUnlessTheirEntrySetsRepetitions) {
  EXPECT_TRUE(deterministic_solver("exhaustive"));
  EXPECT_TRUE(deterministic_solver("lookback:n=2"));
  EXPECT_TRUE(deterministic_solver("yoyo"));
  EXPECT_FALSE(deterministic_solver("ga"));
  EXPECT_FALSE(deterministic_solver("local:method=anneal"));
  EXPECT_FALSE(deterministic_solver("no_such_solver"));
  const Suite s = parse_suite(R"({"repetitions": 5, "instances": ["fig7-10.json"],
    "solvers": ["yoyo", "ga", {"spec": "exhaustive", "repetitions": 4}, {"spec": "*", "exclude": ["ga", "yoyo", "exhaustive"]}]})",
                              kInstances + "/suite.json");
  std::map<std::string, int> reps;
  for (const auto& v : s.solvers) reps[v.spec] = v.repetitions;
  EXPECT_EQ(reps.at("yoyo"), 1);
  EXPECT_EQ(reps.at("ga"), 5);
  EXPECT_EQ(reps.at("exhaustive"), 4);  // its own "repetitions" wins
  EXPECT_EQ(reps.at("greedy"), 1);      // from the wildcard
  EXPECT_EQ(reps.at("ompl"), 5);
  size_t runs = 0;
  for (const auto& v : s.solvers)
    if (!v.wildcard || solver_takes_problem(solver_registry().get(v.spec), problem_registry().get("svp_path"))) runs += v.repetitions;
  EXPECT_EQ(expand_runs(s).size(), runs);
  // A suite that sets no "repetitions": 10 runs per stochastic solver (issue 14), still 1 for a
  // deterministic one.
  const Suite d = parse_suite(R"({"instances": ["fig7-10.json"], "solvers": ["yoyo", "ga"]})", kInstances + "/suite.json");
  std::map<std::string, int> dreps;
  for (const auto& v : d.solvers) dreps[v.spec] = v.repetitions;
  EXPECT_EQ(dreps.at("ga"), 10);
  EXPECT_EQ(dreps.at("yoyo"), 1);
  EXPECT_EQ(expand_runs(d).size(), 11u);
}

TEST(Suite, WildcardSkipsSolversOfOtherDecisionSpacesExplicitOnesRun) {
  // Two problems of different decision spaces: svp_path (graph path, continuous depths) and
  // yoyo_params (integer/real parameters). grid is named: it runs on both (and answers
  // unsupported on the path problem); through "*" lattice runs on yoyo_params only, lookback on
  // svp_path only, and kernel_q (policies) on neither.
  const Suite s = parse_suite(R"({"instances": ["fig7-10.json"], "problems": ["svp_path", "yoyo_params"],
    "solvers": ["*", "grid"]})",
                              kInstances + "/suite.json");
  std::map<std::string, std::set<std::string>> on;  // solver -> problems it runs on
  for (const auto& r : expand_runs(s)) on[s.solvers[r.solver].spec].insert(r.problem);
  EXPECT_EQ(on["grid"], (std::set<std::string>{"svp_path", "yoyo_params"}));
  EXPECT_EQ(on["lattice"], std::set<std::string>{"yoyo_params"});
  EXPECT_EQ(on["lookback"], std::set<std::string>{"svp_path"});
  EXPECT_EQ(on.count("kernel_q"), 0u);
  bool listed = false;  // still a solver of the suite, with no run
  for (const auto& v : s.solvers) listed = listed || v.spec == "kernel_q";
  EXPECT_TRUE(listed);
  // Every wildcard solver takes some space of each problem it runs on.
  for (const auto& r : expand_runs(s)) {
    const SuiteSolver& v = s.solvers[r.solver];
    if (v.wildcard) {
      EXPECT_TRUE(solver_takes_problem(solver_registry().get(v.spec), problem_registry().get(r.problem))) << v.spec;
    }
  }
}

TEST(Suite, BundledSuitesParse) {
  const Suite d = load_suite(kInstances + "/suites/default.json");
  size_t bundled = 0;  // instance files beside the suites folder; the schema file is skipped
  for (const auto& e : std::filesystem::directory_iterator(kInstances))
    bundled += e.path().extension() == ".json" && e.path().filename().string().find(".schema.") == std::string::npos;
  EXPECT_GE(bundled, 5u);
  EXPECT_EQ(d.instances.size(), bundled);
  EXPECT_EQ(d.problems, (std::vector<std::string>{"svp_path", "linear_tl_path"}));
  EXPECT_GE(d.solvers.size(), solver_registry().all().size());
  for (const char* f : {"smoke.json", "generated.json", "thesis.json", "families.json", "proofs.json", "routing-family.json",
                        "yoyo-family.json"}) EXPECT_FALSE(expand_runs(load_suite(kInstances + "/suites/" + f)).empty()) << f;
}

// The long-sections suite (issue 25 item 6): the five North Sea files x five solvers on svp_path,
// and each file is a point of one family series, so the report's scaling section fits it.
TEST(Suite, LongSectionsAreAFamilySeriesOfTheReport) {
  const Suite s = load_suite(kInstances + "/suites/long-sections.json");
  ASSERT_EQ(s.instances.size(), 5u);
  EXPECT_EQ(expand_runs(s).size(), 25u);
  std::set<std::string> families;
  std::vector<StoredRun> runs;
  for (const auto& si : s.instances) {
    StoredRun r;
    r.instance_source = si.source;
    r.instance_hash = si.source;
    r.instance = std::filesystem::path(si.source).stem().string();
    families.insert(instance_family(r));
    const int km = std::stoi(r.instance.substr(r.instance.rfind('-') + 1));
    r.problem = "svp_path", r.solver = "lookback", r.status = SolveStatus::Feasible;
    r.nodes = 6 * km + 2;                       // what validate reports: 62 .. 1202
    r.cpu_s = 0.02 * km, r.evaluations = 4 * km;  // linear in the length
    runs.push_back(r);
  }
  EXPECT_EQ(families, (std::set<std::string>{"northsea-10", "northsea-25", "northsea-50", "northsea-100", "northsea-200"}));
  const std::vector<ScalingFit> fits = scaling_fits(runs);
  ASSERT_EQ(fits.size(), 1u);
  EXPECT_EQ(fits[0].series, "northsea");
  EXPECT_EQ(fits[0].points.size(), 5u);
  ASSERT_TRUE(fits[0].cpu.valid);
  EXPECT_NEAR(fits[0].cpu.slope, 1.0, 0.02);  // cpu ∝ km, nodes ≈ 6 km
  // Only a "families" folder and a SERIES-<digits> stem make a family; anything else is bundled.
  for (const char* src : {"instances/mb06-b5.json", "x/families/notes.json", "x/families/a-1b.json", "x/families/-5.json",
                          "x/family/a-5.json", "x/families/a-5.txt"}) {
    StoredRun r;
    r.instance_source = src;
    EXPECT_EQ(instance_family(r), "bundled") << src;
  }
  StoredRun g;
  g.instance_source = "generate:size-3/1/4";
  EXPECT_EQ(instance_family(g), "size-3");
}

TEST(Suite, SeedsDependOnEveryPart) {
  const auto a = run_seed(1, "abc", "ga", 0);
  EXPECT_EQ(a, run_seed(1, "abc", "ga", 0));
  EXPECT_NE(a, run_seed(2, "abc", "ga", 0));
  EXPECT_NE(a, run_seed(1, "abd", "ga", 0));
  EXPECT_NE(a, run_seed(1, "abc", "ga:x=1", 0));
  EXPECT_NE(a, run_seed(1, "abc", "ga", 1));
}

TEST(Suite, CanonicalSpecsDropDefaults) {
  EXPECT_EQ(canonical_solver_spec("exhaustive:max_paths=1e7"), "exhaustive");
  EXPECT_EQ(canonical_solver_spec("exhaustive:max_paths=5000"), "exhaustive:max_paths=5000");
  EXPECT_THROW(canonical_solver_spec("no_such_solver"), std::invalid_argument);
  EXPECT_THROW(canonical_solver_spec("exhaustive:bogus=1"), std::invalid_argument);
}

struct BadCase {
  std::string body;
  const char* field;     // expected in the message
  const char* expected;  // expected in the message
};

TEST(Suite, BadSuiteFilesExitTwoNamingFileAndField) {
  const std::string dir = test::temp_dir("bad-suites");
  const BadCase cases[] = {
      {R"({"instances": ["x.json"], "solvers": ["yoyo"]})", "instances[0]", "does not exist"},
      {R"({"instances": ["nomatch*.json"], "solvers": ["yoyo"]})", "instances[0]", "matches none"},
      {R"({"instances": [")" + instance_path("small.json") + R"("], "solvers": ["nosuch"]})", "solvers[0]", "unknown solver 'nosuch'"},
      {R"({"instances": [")" + instance_path("small.json") + R"("], "solvers": ["exhaustive:depth=3"]})", "solvers[0]", "depth"},
      {R"({"instances": [")" + instance_path("small.json") + R"("], "solvers": ["yoyo"], "budget": {"time_s": -1}})", "budget.time_s", "positive"},
      {R"({"instances": [")" + instance_path("small.json") + R"("], "solvers": ["yoyo"], "repetitons": 2})", "repetitons", "unknown"},
      {R"({"instances": [{"generate": "reef", "count": 2}], "solvers": ["yoyo"]})", "instances[0].generate", "shelf"},
      {R"({"instances": [")" + instance_path("small.json") + R"("], "solvers": []})", "solvers", "at least one"},
      {R"({"instances": [")" + instance_path("small.json") + R"("]})", "solvers", "missing"},
      {R"({"instances": [")" + instance_path("small.json") + R"("], "solvers": ["yoyo"], "problems": ["nope"]})", "problems[0]", "unknown problem"},
      {R"({"instances": [")" + instance_path("small.json") + R"(", "solvers": ["yoyo"]})", "(document)", "valid JSON"},
  };
  int i = 0;
  for (const auto& c : cases) {
    const std::string file = dir + "/bad" + std::to_string(i++) + ".json";
    test::write_file(file, c.body);
    const auto r = cli("run '" + file + "' --db '" + dir + "/db.sqlite'");
    EXPECT_EQ(r.code, 2) << c.body << "\n" << r.output;
    EXPECT_NE(r.output.find(file), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(c.field), std::string::npos) << "field " << c.field << " in: " << r.output;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << "'" << c.expected << "' in: " << r.output;
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/db.sqlite"));  // nothing written for a bad suite
}

TEST(Generate, DeterministicValidAndVaried) {
  const std::string a = generate_instance("shelf", 5, 0), b = generate_instance("shelf", 5, 0);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, generate_instance("shelf", 5, 1));
  EXPECT_NE(a, generate_instance("shelf", 6, 0));
  EXPECT_THROW(generate_instance("reef", 1, 0), std::invalid_argument);
  std::set<double> thermocline_drop, lr;
  for (const char* fam : {"shelf", "flat"})
    for (int i = 0; i < 8; ++i) {
      const Instance inst = parse_instance(generate_instance(fam, 11, i), "gen");
      const PathGraph g(inst);
      EXPECT_GE(g.stages(), 4);
      EXPECT_LE(g.stages(), 10);
      EXPECT_GE(g.levels_m().size(), 2u);
      EXPECT_FALSE(g.path_count() == BigCount(0));
      // Plausible ocean: the prior mean is a sea-water sound speed and σ is positive and bounded.
      EXPECT_GT(inst.svp.mean_m_s.v.minCoeff(), 1400);
      EXPECT_LT(inst.svp.mean_m_s.v.maxCoeff(), 1560);
      EXPECT_GT(inst.svp.sigma_m_s.v.maxCoeff(), 0.1);
      EXPECT_LT(inst.svp.sigma_m_s.v.maxCoeff(), 30);
      EXPECT_GE(inst.svp.Lr_m, 300);
      EXPECT_LE(inst.svp.Lr_m, 2000);
      lr.insert(inst.svp.Lr_m);
      if (std::string(fam) == "flat") EXPECT_DOUBLE_EQ(inst.section.seabed_depth(0), inst.section.seabed_depth(inst.section.max_range_m));
      else EXPECT_GT(inst.section.seabed_depth(inst.section.max_range_m), inst.section.seabed_depth(0));
    }
  EXPECT_GT(lr.size(), 8u);  // parameters actually vary
}

TEST(Generate, CliWritesFilesThatValidate) {
  const std::string dir = test::temp_dir("generate");
  const auto r = cli("generate shelf --count 3 --seed 7 --out '" + dir + "'");
  ASSERT_EQ(r.code, 0) << r.output;
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    ++n;
    const auto v = cli("validate '" + e.path().string() + "'");
    EXPECT_EQ(v.code, 0) << v.output;
    EXPECT_NE(v.output.find("valid instance"), std::string::npos) << v.output;
  }
  EXPECT_EQ(n, 3);
  EXPECT_EQ(cli("generate reef --count 1 --out '" + dir + "'").code, 2);
}


// Graded families: each family point fixes its knob; every member resolves its thermocline.
TEST(Generate, GradedFamiliesHoldTheirKnobAndResolveTheThermocline) {
  const auto fams = generator_families();
  for (const char* f : {"size-1", "size-5", "corr-1", "corr-5", "thermo-1", "bathy-seamount", "noise-4"})
    EXPECT_NE(std::find(fams.begin(), fams.end(), f), fams.end()) << f;
  const double size_target[] = {3, 5, 7, 9.5, 12};
  for (int g = 1; g <= 5; ++g)
    for (int i = 0; i < 3; ++i) {
      const Instance inst = parse_instance(generate_instance("size-" + std::to_string(g), 2, i), "gen");
      const double l10 = std::log10(std::stod(PathGraph(inst).path_count().str()));
      EXPECT_NEAR(l10, size_target[g - 1], 0.5) << "size-" << g << " member " << i;
    }
  const double lr[] = {0.25, 0.5, 1, 2, 4};
  for (int g = 1; g <= 5; ++g) {
    const Instance inst = parse_instance(generate_instance("corr-" + std::to_string(g), 2, 0), "gen");
    EXPECT_NEAR(inst.svp.Lr_m / inst.graph.stage_spacing_m, lr[g - 1], 0.02) << "corr-" << g;
  }
  const double rw[] = {0.01, 0.04, 0.16, 0.64};
  for (int g = 1; g <= 4; ++g)
    EXPECT_DOUBLE_EQ(parse_instance(generate_instance("noise-" + std::to_string(g), 2, 0), "gen").svp.noise_variance, rw[g - 1]);
  // Seamount: the seabed rises mid-section and the AUV's levels stay above its top.
  const Instance sm = parse_instance(generate_instance("bathy-seamount", 2, 0), "gen");
  double top = 1e9;
  for (double r = 0; r <= sm.section.max_range_m; r += 50) top = std::min(top, sm.section.seabed_depth(r));
  EXPECT_LT(top, sm.section.seabed_depth(0) - 5);
  EXPECT_LE(sm.auv.depth_max_m + sm.auv.seabed_clearance_m, top);
  // Resolution: the thinnest thermoclines (half a level spacing) still have >= 90 % of their σ peak
  // on the grid, and the file says so.
  for (int i = 0; i < 4; ++i) {
    const std::string text = generate_instance("thermo-1", 3, i);
    EXPECT_NE(text.find("the grid catches"), std::string::npos);
    const auto at = text.find("the grid catches ");
    const int pct = std::stoi(text.substr(at + 17));
    EXPECT_GE(pct, 90) << text.substr(at, 40);
  }
}

}  // namespace
}  // namespace areabench::runner
