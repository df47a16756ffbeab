// Issue 22, items 2, 4, 6 and 8 (the verdict half): one validation (validate_instance,
// protocol/include/areabench/protocol.hpp) gives every command the verdict of `validate`; an instance
// without a feasible path or with a PE / TL set-up the objectives would refuse is exit 2 from
// every command, never a signal or an "optimal" empty path; problem and objective options are
// refused before anything is allocated when their Monte-Carlo work or memory is beyond the limits;
// `validate` warns (stderr and `validate --json` "warnings") about a one-path graph and an SVP grid
// that stops well above the seabed.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "areabench/errors.hpp"
#include "areabench/protocol.hpp"
#include "areabench/runner/execute.hpp"
#include "robust_helpers.hpp"

namespace areabench::robust {
namespace {

using json = nlohmann::json;

json bundled(const std::string& name) {
  return json::parse(read_file(source_path("instances/" + name)), nullptr, true, /*ignore_comments=*/true);
}

std::string write_json(const json& d, const std::string& tag) {
  const std::string f = temp_dir(tag) + "/" + tag + ".json";
  write_file(f, d.dump(2));
  return f;
}

// small.json with its seabed at 3000 m raised to 8 m: no level (5 m + 5 m clearance) is above it.
std::string seabed_rises() {
  json d = bundled("small.json");
  d["section"]["bathymetry_m"] = json::array({{0, 90}, {2500, 90}, {3000, 8}, {3500, 90}, {6000, 115}});
  return write_json(d, "seabed_rises");
}

// Levels exist above the seabed at the end, but the pitch (1000 m x tan 0.5 deg = 8.7 m < 10 m)
// keeps the AUV at its 45 m start depth, which the seabed (40 m at 6000 m) does not allow.
std::string last_stage_unreachable() {
  json d = bundled("small.json");
  d["section"]["bathymetry_m"] = json::array({{0, 90}, {5000, 90}, {6000, 40}});
  d["auv"]["max_pitch_deg"] = 0.5;
  d["auv"]["start_depth_m"] = 45;
  return write_json(d, "unreachable");
}

// Every command that takes an instance: the verdict of `validate`, exit 2 naming file and field.
std::vector<std::vector<std::string>> commands(const std::string& f, const std::string& dir) {
  return {{"validate", f},
          {"graph", f, "--json"},
          {"evaluate", f, "--path", "5,5,5,5,5,5,5", "--json"},
          {"tl", f, "--json"},
          {"export", "ram-in", f, "--out", dir + "/x.in"},
          {"sweep", f, "--time-limit", "1"},
          {"evaluate", f, "--problem", "yoyo_params:evaluator=svp,truths=1", "--params", "p=20,gamma=0.5"}};
}

const std::vector<std::string> kSolvers = {"yoyo",      "predetermined", "local",  "ompl", "ipopt", "nlopt",
                                           "exhaustive", "lookback",      "greedy", "bnb",  "ga"};

TEST(RobustnessVerdicts, NoFeasiblePathIsExit2FromEveryCommand) {
  for (const std::string& f : {seabed_rises(), last_stage_unreachable()}) {
    const std::string dir = temp_dir("verdict_out");
    for (const auto& args : commands(f, dir)) {
      const CliRun r = cli(args);
      EXPECT_EQ(refused_cleanly(r, f, "graph"), "") << args[0] << " " << args[1];
      EXPECT_NE(r.out.find("no node of stage"), std::string::npos) << r.out;
    }
    for (const auto& s : kSolvers) {
      const CliRun r = cli({"solve", f, "--solver", s, "--time-limit", "2", "--json"});
      EXPECT_EQ(refused_cleanly(r, f, "graph"), "") << s;
      EXPECT_EQ(r.out.find("\"optimal\""), std::string::npos) << s << ": " << r.out;
    }
    // The runner reads its suite's instances through the same validation: exit 2, no database row.
    const std::string suite = dir + "/suite.json";
    write_file(suite, json({{"name", "bad"}, {"instances", {f}}, {"solvers", {"exhaustive"}}}).dump());
    const CliRun r = cli({"run", suite, "--db", dir + "/runs.sqlite"});
    EXPECT_EQ(refused_cleanly(r, f, "graph"), "");
  }
}

TEST(RobustnessVerdicts, MessagesNameTheStageAndWhatToChange) {
  CliRun r = cli({"validate", seabed_rises()});
  EXPECT_NE(r.out.find("no node of stage 3 (range 3000 m)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("rises above the shallowest level"), std::string::npos) << r.out;
  r = cli({"validate", last_stage_unreachable()});
  EXPECT_NE(r.out.find("no node of stage 6 (range 6000 m)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("max_pitch_deg"), std::string::npos) << r.out;
}

// The run protocol on an instance that reached it anyway (e.g. read back from a database): status
// error with "bad input", never optimal, no objective row.
TEST(RobustnessVerdicts, RunnerRecordsBadInputNeverOptimal) {
  const Instance inst = load_instance(seabed_rises());
  EXPECT_THROW(validate_instance(inst), InputError);
  EXPECT_THROW(make_applicable_problem("svp_path", inst), InputError);
  Budget b;
  b.time_limit_s = 2;
  const runner::RunResult r = runner::execute_run(inst, "svp_path", "exhaustive", b, 1, {}, false, {});
  EXPECT_EQ(r.status, SolveStatus::Error);
  EXPECT_EQ(r.message.rfind("bad input: ", 0), 0u) << r.message;
  EXPECT_TRUE(r.objectives.empty());
  EXPECT_TRUE(r.path_m.empty());
}

// Item 6: what evaluate / tl refused after validate accepted it is now refused by validate, naming
// the field, and every command agrees.
TEST(RobustnessVerdicts, ValidateRefusesWhatTheObjectivesRefuse) {
  struct Case {
    std::string ptr;
    json value;
    std::string field;
  };
  const std::vector<Case> cases = {
      {"/acoustics/pe/max_depth_m", 50, "acoustics.pe.max_depth_m"},          // above the 115 m seabed
      {"/acoustics/tl_grid/max_depth_m", 1e-9, "acoustics.tl_grid.max_depth_m"},  // no TL depth
      {"/acoustics/frequency_hz", 1e5, "acoustics.pe.dr_m"},                   // dr above 1000 wavelengths
  };
  for (const auto& c : cases) {
    json d = bundled("small.json");
    d[json::json_pointer(c.ptr)] = c.value;
    const std::string f = write_json(d, "objective_verdict");
    for (const auto& args : std::vector<std::vector<std::string>>{
             {"validate", f}, {"evaluate", f, "--path", "5,25,45,65,45,25,5"}, {"tl", f}, {"graph", f}}) {
      const CliRun r = cli(args);
      EXPECT_EQ(refused_cleanly(r, f, c.field), "") << c.ptr << ": " << args[0];
    }
  }
}

// Item 4: problem and objective options are checked against one Monte-Carlo estimate before
// anything is allocated; the message names the options, the estimate and the variable.
TEST(RobustnessVerdicts, MonteCarloOptionsWithinTheWorkLimit) {
  const std::string mb = source_path("instances/mb06-b5.json");
  struct Case {
    std::vector<std::string> args;
    std::string option;
  };
  const std::vector<Case> cases = {
      {{"solve", mb, "--problem", "adaptive_routing:test_truths=999999,realizations=1000000", "--solver", "static"},
       "adaptive_routing: test_truths=999999, realizations=1000000"},
      {{"evaluate", mb, "--problem", "yoyo_params:evaluator=mc,truths=100000,realizations=100000", "--params",
        "p=20,gamma=0.5"},
       "yoyo_params: evaluator=mc, truths=100000, realizations=100000"},
      {{"evaluate", mb, "--path", "5,80,5,80,5,80,5,80,5,80,5", "--objective", "mc_tl:truths=1000,realizations=10000"},
       "mc_tl: truths=1000, realizations=10000"},
      {{"evaluate", mb, "--path", "5,80,5,80,5,80,5,80,5,80,5", "--tl-maps", "--tl-maps-mc", "100000000", "--json"},
       "--tl-maps-mc"},
  };
  for (const auto& c : cases) {
    const CliRun r = cli(c.args);
    EXPECT_EQ(refused_cleanly(r, "", c.option), "") << c.args[2];
    EXPECT_NE(r.out.find("AREABENCH_MAX_MC_WORK"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("PE runs"), std::string::npos) << r.out;
  }
  // The limit is the variable's: a tiny one refuses the default yoyo Monte-Carlo evaluator too.
  const CliRun r = cli({"evaluate", mb, "--problem", "yoyo_params:evaluator=mc,truths=2,realizations=2", "--params",
                        "p=20,gamma=0.5"},
                       20, 4096, {"AREABENCH_MAX_MC_WORK=1000"});
  EXPECT_EQ(refused_cleanly(r, "", "yoyo_params: evaluator=mc, truths=2, realizations=2"), "");
  EXPECT_NE(r.out.find("above the limit of 1000"), std::string::npos) << r.out;
}

// Item 8: valid but suspicious instances pass with a warning on stderr and in --json.
TEST(RobustnessVerdicts, ValidateWarnsAboutOnePathAndAShallowSvpGrid) {
  json one = bundled("small.json");
  one["graph"]["level_spacing_m"] = 100;  // levels 5 m only: one path
  const std::string f1 = write_json(one, "one_path");
  CliRun r = cli({"validate", f1, "--json"});
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("warning: " + f1 + ": field 'graph': the graph has a single start-end path"), std::string::npos)
      << r.out;
  const auto brace = r.out.find('{');
  ASSERT_NE(brace, std::string::npos) << r.out;
  const json j = json::parse(r.out.substr(brace, r.out.rfind('}') - brace + 1));
  ASSERT_EQ(j["warnings"].size(), 1u) << r.out;
  EXPECT_NE(j["warnings"][0].get<std::string>().find("single start-end path"), std::string::npos);

  json shallow = bundled("small.json");
  shallow["section"]["bathymetry_m"] = json::array({{0, 90}, {3000, 90}, {6000, 175}});
  shallow["svp"]["grid"]["depths_m"] = {{"start", 0}, {"stop", 75}, {"step", 5}};  // 100 m above 175 m
  const std::string f2 = write_json(shallow, "shallow_svp");
  r = cli({"validate", f2});
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("field 'svp.grid.depths_m': the SVP grid stops at 75 m, 100 m above the deepest seabed (175 m)"),
            std::string::npos)
      << r.out;

  // Every bundled instance validates without a warning.
  for (const char* name : {"small.json", "mb06-b5.json", "fig7-10.json", "deep-shelf.json", "monterey-levitus.json",
                           "mb06-b5-lr400.json", "thermocline-regimes.json"}) {
    r = cli({"validate", source_path(std::string("instances/") + name), "--json"});
    EXPECT_EQ(r.code, 0) << name << ": " << r.out;
    EXPECT_EQ(r.out.find("warning: "), std::string::npos) << name << ": " << r.out;
    EXPECT_NE(r.out.find("\"warnings\": []"), std::string::npos) << name << ": " << r.out;
  }
}

}  // namespace
}  // namespace areabench::robust
