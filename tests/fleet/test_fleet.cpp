// Fleet problem (issue 24): the 3-D prior reduces to the single-section one; far-apart sections
// decouple; fleet_bnb equals fleet_exhaustive; coordinate descent never loses to its start;
// every single-path solver answers unsupported; bad fleet files exit 2 naming the field.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <map>

#include "areabench/errors.hpp"
#include "areabench/oa/svp_variance.hpp"
#include "areabench/problems/fleet.hpp"
#include "areabench/protocol.hpp"
#include "areabench/registry.hpp"

namespace areabench {
namespace {

using json = nlohmann::json;

// A tiny section: 3 stages of 100 m, 4 levels, at most 2 level changes per stage.
json tiny_section(double thermo_m, double rmax = 300, double lr = 200, double depth_max = 35) {
  return json::parse(R"({
    "name": "tiny",
    "section": {"max_range_m": )" + std::to_string(rmax) + R"(, "bathymetry_m": [[0, 100], [400, 100]]},
    "svp": {
      "grid": {"ranges_m": {"start": 0, "stop": 400, "step": 100}, "depths_m": {"start": 0, "stop": 60, "step": 5}},
      "model": {"type": "thermocline", "thermocline_depth_m": )" + std::to_string(thermo_m) + R"(,
                "thermocline_thickness_m": 10, "speed_drop_m_s": 25, "displacement_rms_m": 0.8},
      "Lr_m": )" + std::to_string(lr) + R"(, "Lz_m": 5, "noise_variance_m2_s2": 0.04
    },
    "auv": {"speed_m_s": 1.54, "ctd_rate_hz": 1, "max_pitch_deg": 11.5,
            "depth_min_m": 5, "depth_max_m": )" + std::to_string(depth_max) + R"(, "seabed_clearance_m": 5, "start_depth_m": 5},
    "graph": {"stage_spacing_m": 100, "level_spacing_m": 10},
    "oa_grid": {"range_step_m": 25, "depth_step_m": 2.5}
  })");
}

// A fleet of the given sections (inline) at cross-ranges ys, one vehicle per listed section.
json fleet_doc(const std::vector<json>& sections, const std::vector<double>& ys, const std::vector<int>& vehicles, double Ly) {
  json f = {{"name", "test-fleet"}, {"fleet", {{"Ly_m", Ly}, {"sections", json::array()}, {"vehicles", json::array()}}}};
  for (size_t i = 0; i < sections.size(); ++i) f["fleet"]["sections"].push_back({{"y_m", ys[i]}, {"instance", sections[i]}});
  for (int s : vehicles) f["fleet"]["vehicles"].push_back({{"section", s}});
  return f;
}

Instance parse(const json& doc) { return parse_instance(doc.dump(), "test-fleet.json"); }

struct Outcome {
  SolveStatus status;
  double value;
  Solution solution;
  std::map<std::string, double> stats;
};

Outcome solve(const Instance& inst, const std::string& solver) {
  auto p = make_applicable_problem("fleet_svp", inst);
  const RunOutcome out = run_solver(*p, *make_solver(solver), SolveOptions{});
  EXPECT_TRUE(out.has_value()) << solver << ": " << out.summary.message;
  return {out.summary.status, out.value(), out.summary.solution, out.summary.stats};
}

double single_optimum(const Instance& plan) {
  auto p = make_problem("svp_path", plan);
  const RunOutcome out = run_solver(*p, *make_solver("exhaustive"), SolveOptions{});
  EXPECT_EQ(out.summary.status, SolveStatus::Optimal);
  return out.value();
}

TEST(Fleet, OneSectionOneVehicleEqualsSvpPath) {
  for (const std::string name : {"small", "fig7-10"}) {
    const Instance single = load_instance(std::string(AREABENCH_INSTANCES) + "/" + name + ".json");
    json f = fleet_doc({}, {}, {}, 1000);
    f["fleet"]["sections"].push_back({{"y_m", 0}, {"instance", std::string(AREABENCH_INSTANCES) + "/" + name + ".json"}});
    f["fleet"]["vehicles"].push_back({{"section", 0}});
    const Instance inst = parse(f);
    fleet::FleetSvpProblem fp(inst);
    oa::SvpVarianceObjective svp(single);
    oa::SvpVarianceObjective dense(single);
    const_cast<oa::OaModel&>(dense.model()).set_options({oa::OaMethod::Dense, 1e-10});
    const PathGraph g(single);
    std::mt19937_64 rng(3);
    for (int t = 0; t < 5; ++t) {
      std::vector<int> nodes{g.start()};
      while (g.nodes()[nodes.back()].stage < g.stages()) {
        const auto& nx = g.successors(nodes.back());
        nodes.push_back(nx[std::uniform_int_distribution<size_t>(0, nx.size() - 1)(rng)]);
        if (nodes.back() == g.end()) nodes.pop_back();
      }
      const std::vector<double> z = g.depths_of(nodes);
      const double ref = svp.reduction(z), ref_dense = dense.reduction(z);
      const double v = fp.model().reduction(fp.model().project_all({z}));
      EXPECT_NEAR(v, ref_dense, 1e-12 * ref_dense) << name;
      EXPECT_NEAR(v, ref, 1e-10 * ref) << name;
      // The incremental stack, segment by segment, gives the same value.
      fleet::FleetIncremental st(fp.model());
      for (int k = 0; k < g.stages(); ++k) {
        fleet::FleetData d;
        fp.model().project_segment(0, k, z[k], z[k + 1], d);
        st.push(d);
      }
      EXPECT_NEAR(st.value(), ref_dense, 1e-10 * ref_dense) << name;
      Solution s;
      s.vehicle_depths_m = {z};
      EXPECT_NEAR(fp.report(s).front().value, ref_dense, 1e-12 * ref_dense);
    }
    EXPECT_NEAR(fp.model().prior_total(), svp.model().prior_total(), 1e-12 * svp.model().prior_total());
  }
}

TEST(Fleet, NeighbourDataLowerTheVarianceOfASectionWithoutVehicle) {
  // Section 1 has no vehicle: its reduction comes through the cross-range correlation only.
  for (double spacing : {50.0, 200.0, 800.0}) {
    const Instance inst = parse(fleet_doc({tiny_section(20), tiny_section(22)}, {0, spacing}, {0}, 200));
    fleet::FleetSvpProblem fp(inst);
    Solution s;
    s.vehicle_depths_m = {{5, 15, 25, 15}};
    double sec1 = 0;
    for (const auto& v : fp.report(s))
      if (v.name == "fleet_svp_variance.section1.reduction") sec1 = v.value;
    const double rho = std::exp(-0.5 * std::pow(spacing / 200, 2));
    if (rho > 1e-6) EXPECT_GT(sec1, 0.0) << spacing;
    else EXPECT_LT(sec1, 1e-9) << spacing;
  }
}

TEST(Fleet, FarApartSectionsJointOptimumEqualsIndependentOptima) {
  const Instance inst = parse(fleet_doc({tiny_section(20), tiny_section(27)}, {0, 20 * 200.0}, {0, 1}, 200));
  const fleet::FleetModel m(inst);
  const double indep = single_optimum(m.plan(0)) + single_optimum(m.plan(1));
  const Outcome ex = solve(inst, "fleet_exhaustive");
  const Outcome bnb = solve(inst, "fleet_bnb");
  const Outcome ind = solve(inst, "independent:method=exhaustive");
  EXPECT_EQ(ex.status, SolveStatus::Optimal);
  EXPECT_EQ(bnb.status, SolveStatus::Optimal);
  EXPECT_NEAR(ex.value, indep, 1e-9 * indep);
  EXPECT_NEAR(bnb.value, indep, 1e-9 * indep);
  EXPECT_NEAR(ind.value, indep, 1e-9 * indep);
}

// Six small random areas: 2 or 3 sections, 0.25 to 2 Ly apart, 2 or 3 vehicles (two may share a
// section), random thermoclines.
const std::vector<Instance>& random_cases() {
  static std::vector<Instance> out;
  if (!out.empty()) return out;
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u(0, 1);
  for (int c = 0; c < 6; ++c) {
    const int S = 2 + c % 2;
    const double Ly = 150 + 200 * u(rng);
    std::vector<json> secs;
    std::vector<double> ys;
    double y = 0;
    for (int s = 0; s < S; ++s) {
      // Three vehicles: 3 levels (the exhaustive reference stays at 21^3 combinations).
      secs.push_back(tiny_section(12 + 20 * u(rng), 300, 200, c % 3 == 2 ? 25 : 35));
      ys.push_back(y);
      y += Ly * (0.25 + 1.75 * u(rng));
    }
    std::vector<int> veh = {0, S - 1};
    if (c % 3 == 2) veh.push_back(0);
    out.push_back(parse(fleet_doc(secs, ys, veh, Ly)));
  }
  return out;
}

// The fleet_exhaustive optimum of random case i (computed once).
const Outcome& exhaustive_of(int i) {
  static std::map<int, Outcome> cache;
  auto it = cache.find(i);
  if (it == cache.end()) it = cache.emplace(i, solve(random_cases()[i], "fleet_exhaustive")).first;
  return it->second;
}

TEST(Fleet, BnbEqualsExhaustiveOnSixRandomAreas) {
  for (int i = 0; i < 6; ++i) {
    const Instance& inst = random_cases()[i];
    const Outcome& ex = exhaustive_of(i);
    const Outcome bnb = solve(inst, "fleet_bnb");
    ASSERT_EQ(ex.status, SolveStatus::Optimal);
    ASSERT_EQ(bnb.status, SolveStatus::Optimal);
    EXPECT_NEAR(bnb.value, ex.value, 1e-9 * ex.value);
    EXPECT_GT(bnb.stats.at("pruned"), 0);  // the bound does prune
  }
}

TEST(Fleet, CoordinateDescentNeverWorseThanItsIndependentStart) {
  for (int i = 0; i < 6; ++i) {
    const Instance& inst = random_cases()[i];
    for (const std::string n : {"0", "1", "2"}) {
      const Outcome ind = solve(inst, "independent:n=" + n);
      const Outcome cd = solve(inst, "coordinate_descent:n=" + n);
      ASSERT_EQ(cd.status, SolveStatus::Feasible);
      EXPECT_GE(cd.value, ind.value * (1 - 1e-12));
      EXPECT_NEAR(cd.stats.at("start_reduction_m2_s2_m2"), ind.value, 1e-12 * ind.value);
      EXPECT_GE(cd.stats.at("rounds"), 1);
      EXPECT_LE(cd.value, exhaustive_of(i).value * (1 + 1e-12));
    }
  }
}

// The vehicle subproblem's incremental evaluator (conditioned on the others' data) equals its
// whole-path objective, R(others ∪ path) − R(others), and the fleet objective's difference.
TEST(Fleet, VehicleSubproblemIncrementalEqualsWholeMarginal) {
  const Instance& inst = random_cases()[2];
  fleet::FleetSvpProblem fp(inst);
  const auto& m = fp.model();
  std::vector<std::vector<double>> paths = {{5, 15, 25, 15}, {5, 5, 15, 25}, {5, 15, 15, 5}};
  for (int k = 0; k < 3; ++k) {
    fleet::VehicleSubproblem sub(fp.shared_model(), k, paths);
    auto ev = sub.objective().incremental();
    for (const std::vector<double>& z : {std::vector<double>{5, 15, 25, 25}, std::vector<double>{5, 5, 5, 15}}) {
      ev->clear();
      for (int j = 0; j < 3; ++j) ev->push(j * 100.0, z[j], (j + 1) * 100.0, z[j + 1]);
      Solution s;
      s.depths_m = z;
      const double whole = sub.objective().evaluate(s);
      EXPECT_NEAR(ev->value(), whole, 1e-10 * whole);
      auto all = paths;
      all[k] = z;
      const double joint = m.reduction(m.project_all(all));
      EXPECT_NEAR(sub.base_reduction() + whole, joint, 1e-10 * joint);
      EXPECT_GT(whole, 0);
    }
  }
}

TEST(Fleet, SolutionJsonCarriesEveryVehiclePath) {
  const Instance inst = random_cases()[2];
  const Outcome cd = solve(inst, "coordinate_descent");
  ASSERT_EQ(cd.solution.vehicle_depths_m.size(), 3u);
  const Solution back = solution_from_json(solution_to_json(cd.solution));
  EXPECT_EQ(back.vehicle_depths_m, cd.solution.vehicle_depths_m);
  EXPECT_TRUE(back.depths_m.empty());
}

TEST(Fleet, SinglePathSolversAnswerUnsupportedAndFleetSolversRefuseSinglePaths) {
  const Instance inst = random_cases()[0];
  auto fp = make_problem("fleet_svp", inst);
  const Instance single = load_instance(std::string(AREABENCH_INSTANCES) + "/fig7-10.json");
  auto sp = make_problem("svp_path", single);
  EXPECT_FALSE(not_applicable("svp_path", inst).empty());
  EXPECT_FALSE(not_applicable("fleet_svp", single).empty());
  int fleet_solvers = 0;
  for (const auto& info : solver_registry().all()) {
    const bool is_fleet = std::find(info.spaces.begin(), info.spaces.end(), DecisionSpace::FleetPaths) != info.spaces.end();
    auto s = make_solver(info.name);
    EXPECT_EQ(s->supports(*fp), is_fleet) << info.name;
    if (!is_fleet) {
      EXPECT_EQ(run_solver(*fp, *s, SolveOptions{}).summary.status, SolveStatus::Unsupported) << info.name;
    } else {
      ++fleet_solvers;
      EXPECT_FALSE(s->supports(*sp)) << info.name;
      const SolveSummary r = s->solve(*sp, SolveOptions{});
      EXPECT_EQ(r.status, SolveStatus::Unsupported) << info.name;
      EXPECT_TRUE(r.solution.empty());
    }
  }
  EXPECT_EQ(fleet_solvers, 4);
}

TEST(Fleet, ExhaustiveRefusesAboveItsLimit) {
  const Instance inst = random_cases()[0];
  auto p = make_problem("fleet_svp", inst);
  const RunOutcome r = run_solver(*p, *make_solver("fleet_exhaustive:max_paths=10"), SolveOptions{});
  EXPECT_EQ(r.summary.status, SolveStatus::Unsupported);
  EXPECT_NE(r.summary.message.find("max_paths"), std::string::npos);
}

// Bad fleet files: InputError naming the field (exit 2 at the command line).
void expect_field(const json& doc, const std::string& field) {
  try {
    validate_instance(parse(doc));
    ADD_FAILURE() << "accepted; expected a refusal naming " << field;
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_EQ(e.file(), "test-fleet.json");
  }
}

TEST(Fleet, BadInputNamesTheField) {
  const json two = fleet_doc({tiny_section(20), tiny_section(22)}, {0, 300}, {0, 1}, 200);
  json d = two;
  d["fleet"]["Ly_m"] = 0;
  expect_field(d, "fleet.Ly_m");
  d["fleet"]["Ly_m"] = -5;
  expect_field(d, "fleet.Ly_m");
  d = two;
  d["fleet"]["vehicles"] = json::array();
  expect_field(d, "fleet.vehicles");
  d = two;
  d["fleet"]["sections"][1]["y_m"] = 0.5;  // overlaps section 0
  expect_field(d, "fleet.sections[1].y_m");
  d = two;
  d["fleet"]["vehicles"][1]["section"] = 2;
  expect_field(d, "fleet.vehicles[1].section");
  // A seabed rising to 9 m at the end: the section's own auv (1 m, clearance 2 m) gets through,
  // vehicle 0 (5 m, clearance 5 m) has no reachable path.
  d = two;
  json& s0 = d["fleet"]["sections"][0]["instance"];
  s0["section"]["bathymetry_m"] = json::parse("[[0, 100], [200, 100], [300, 9]]");
  s0["auv"]["depth_min_m"] = 1;
  s0["auv"]["start_depth_m"] = 1;
  s0["auv"]["seabed_clearance_m"] = 2;
  d["fleet"]["vehicles"][0] = {{"section", 0}, {"depth_min_m", 5}, {"start_depth_m", 5}, {"seabed_clearance_m", 5}};
  expect_field(d, "fleet.vehicles[0]");
  d = two;
  d["fleet"]["vehicles"][0]["mission_time_s"] = 10;  // less than one 100 m stage at 1.54 m/s
  expect_field(d, "fleet.vehicles[0].mission_time_s");
  d = two;
  d["fleet"]["sections"][1]["instance"]["svp"]["Lr_m"] = 300;  // not separable with one Lr
  expect_field(d, "fleet.sections[1].instance");
}

TEST(Fleet, MissionTimeCutsTheVehiclesRange) {
  json d = fleet_doc({tiny_section(20)}, {0}, {0}, 200);
  d["fleet"]["mission_time_s"] = 140;  // 215 m at 1.54 m/s: two stages at up to 11.5 deg
  const Instance inst = parse(d);
  EXPECT_EQ(inst.fleet->vehicles[0].plan->stages(), 2);
  EXPECT_EQ(inst.fleet->sections[0].instance->stages(), 3);
}

int run_cli(const std::string& args, std::string* out) {
  const std::string cmd = std::string(AREABENCH_CLI) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  char buf[4096];
  while (p && fgets(buf, sizeof buf, p)) *out += buf;
  const int st = p ? pclose(p) : -1;
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

TEST(Fleet, CliValidateAndSolve) {
  const auto dir = std::filesystem::temp_directory_path() / ("fleet-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  json good = fleet_doc({tiny_section(20), tiny_section(22)}, {0, 100}, {0, 1}, 200);
  {
    std::ofstream(dir / "good.json") << good.dump();
  }
  std::string out;
  EXPECT_EQ(run_cli("validate " + (dir / "good.json").string(), &out), 0) << out;
  out.clear();
  EXPECT_EQ(run_cli("solve " + (dir / "good.json").string() + " --problem fleet_svp --solver fleet_bnb --json", &out), 0) << out;
  const json j = json::parse(out.substr(out.find('{')));
  EXPECT_EQ(j.at("status"), "optimal");
  EXPECT_EQ(j.at("paths_m").size(), 2u);
  json bad = good;
  bad["fleet"]["Ly_m"] = -1;
  {
    std::ofstream(dir / "bad.json") << bad.dump();
  }
  out.clear();
  EXPECT_EQ(run_cli("validate " + (dir / "bad.json").string(), &out), 2) << out;
  EXPECT_NE(out.find("fleet.Ly_m"), std::string::npos) << out;
  EXPECT_NE(out.find("bad.json"), std::string::npos) << out;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace areabench
