// Issue 22, items 2 and 5: every registered solver on degenerate and long graphs (one level, one
// stage, one path, 120 stages, and a graph with no start-end path called directly, past the run
// protocol) returns within its time budget plus a small grace, with a sane status: never a crash,
// never "optimal" or "feasible" without a path, a returned path that passes the problem's check.
// A solver added to the registry is picked up without editing this file.
#include <gtest/gtest.h>

#include <chrono>
#include <map>
#include <string>
#include <vector>

#include "areabench/errors.hpp"
#include "areabench/graph.hpp"
#include "areabench/instance.hpp"
#include "areabench/protocol.hpp"
#include "areabench/registry.hpp"

namespace areabench {
namespace {

constexpr double kLimitS = 1.0;  // the time budget of every run
constexpr double kGraceS = 2.0;  // what a run may take beyond it (set-up, a loaded machine)

// A flat-bottom section without acoustics: `stages` stages of `dr` m, AUV levels depth_min..
// depth_max every `vr` m, pitch `pitch` degrees, seabed `zb` m (at the end: `zb_end`).
std::string section(int stages, double dr, double depth_max, double vr, double pitch, double zb, double zb_end,
                    double start = 5) {
  const double R = stages * dr;
  const std::string r = std::to_string(R);
  return R"({"name": "degenerate",
    "section": {"max_range_m": )" + r + R"(, "bathymetry_m": [[0, )" + std::to_string(zb) + "], [" + std::to_string(R * 0.9) +
         ", " + std::to_string(zb) + "], [" + r + ", " + std::to_string(zb_end) + R"(]]},
    "svp": {"grid": {"ranges_m": {"start": 0, "stop": )" + r + R"(, "count": 24}, "depths_m": {"start": 0, "stop": )" +
         std::to_string(zb) + R"(, "step": 5}},
            "model": {"type": "thermocline", "thermocline_depth_m": 20, "thermocline_thickness_m": 10, "speed_drop_m_s": 20},
            "Lr_m": 800, "Lz_m": 5, "noise_variance_m2_s2": 0.04},
    "auv": {"max_pitch_deg": )" + std::to_string(pitch) + R"(, "depth_min_m": 5, "depth_max_m": )" + std::to_string(depth_max) +
         R"(, "start_depth_m": )" + std::to_string(start) + R"(},
    "graph": {"stage_spacing_m": )" + std::to_string(dr) + R"(, "level_spacing_m": )" + std::to_string(vr) + R"(},
    "oa_grid": {"range_step_m": 125, "depth_step_m": 2.5}})";
}

struct Shape {
  std::string name, text;
  bool feasible;
};

const std::vector<Shape>& shapes() {
  static const std::vector<Shape> s = {
      // One depth level (5 m): one path, and a continuous box [5, 12] narrower than a level.
      {"one_level", section(6, 1000, 12, 10, 2, 60, 60), true},
      {"one_stage", section(1, 1000, 45, 10, 2, 60, 60), true},
      // Two levels, but the pitch allows no level change (1000 m x tan 0.2 deg = 3.5 m < 10 m).
      {"one_path", section(6, 1000, 15, 10, 0.2, 60, 60), true},
      // 120 stages of 250 m, four levels, one level change per stage.
      {"long", section(120, 250, 35, 10, 3, 50, 50), true},
      // The seabed at the end (8 m) rises above the shallowest level plus the clearance.
      {"no_path", section(6, 1000, 45, 10, 2, 60, 8), false},
  };
  return s;
}

const Instance& instance(const Shape& sh) {
  static std::map<std::string, Instance> cache;
  auto it = cache.find(sh.name);
  if (it == cache.end()) it = cache.emplace(sh.name, parse_instance(sh.text, sh.name + ".json")).first;
  return it->second;
}

struct Case {
  std::string solver;
  Shape shape;
};

std::vector<Case> cases() {
  std::vector<std::string> specs;
  for (const auto& s : solver_registry().all()) specs.push_back(s.name);
  // The modes of issue 22: COBYLA alone, and the monotone bound's set-up.
  specs.insert(specs.end(), {"nlopt:algo=LN_COBYLA", "bnb:bound=monotone"});
  std::vector<Case> out;
  for (const auto& spec : specs)
    for (const auto& sh : shapes()) out.push_back({spec, sh});
  return out;
}

std::string sanitize(const std::string& s) {
  std::string o;
  for (char c : s) o += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return o;
}

TEST(BudgetShapes, TheInstancesAreWhatTheirNamesSay) {
  for (const auto& sh : shapes()) {
    const Instance& inst = instance(sh);
    const PathGraph g(inst);
    if (!sh.feasible) {
      EXPECT_TRUE(g.stage_nodes(g.stages()).empty()) << sh.name;
      EXPECT_THROW(validate_instance(inst), InputError) << sh.name;
      continue;
    }
    EXPECT_NO_THROW(validate_instance(inst)) << sh.name;
    if (sh.name == "one_level") {
      EXPECT_EQ(g.levels_m().size(), 1u);
    }
    if (sh.name == "one_stage") {
      EXPECT_EQ(g.stages(), 1);
    }
    if (sh.name == "one_path" || sh.name == "one_level") {
      EXPECT_EQ(g.path_count().str(), "1") << sh.name;
    }
    if (sh.name == "long") {
      EXPECT_EQ(g.stages(), 120);
    }
  }
}

class Budgets : public ::testing::TestWithParam<Case> {};

TEST_P(Budgets, WithinTheTimeLimitWithASaneStatus) {
  const Case& c = GetParam();
  const Instance& inst = instance(c.shape);
  auto problem = make_problem("svp_path", inst);  // directly: past validate_instance on purpose
  auto solver = make_solver(c.solver);
  SolveOptions so;
  so.budget.time_limit_s = kLimitS;
  so.seed = 3;
  const auto t0 = std::chrono::steady_clock::now();
  const SolveSummary s = solver->solve(*problem, so);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LE(wall, kLimitS + kGraceS) << to_string(s.status) << ": " << s.message;
  if (!solver->supports(*problem)) {
    EXPECT_EQ(s.status, SolveStatus::Unsupported) << s.message;
    return;
  }
  if (!c.shape.feasible) {
    EXPECT_EQ(s.status, SolveStatus::Error) << s.message;
    EXPECT_NE(s.message.find("no feasible path"), std::string::npos) << s.message;
    EXPECT_TRUE(s.solution.depths_m.empty());
    return;
  }
  // unsupported is an answer (exhaustive above max_paths, lookback above max_windows).
  ASSERT_TRUE(s.status == SolveStatus::Optimal || s.status == SolveStatus::Feasible ||
              s.status == SolveStatus::Timeout || s.status == SolveStatus::Unsupported)
      << to_string(s.status) << ": " << s.message;
  if (s.status == SolveStatus::Optimal || s.status == SolveStatus::Feasible) {
    ASSERT_EQ(s.solution.depths_m.size(), static_cast<size_t>(inst.stages() + 1)) << s.message;
  }
  if (!s.solution.depths_m.empty()) {
    EXPECT_NO_THROW(problem->check(s.solution)) << s.message;
    // On a one-path graph every graph path is that path: all 5 m (continuous solvers may leave it).
    const PathGraph g(inst);
    bool graph_path = true;
    for (double z : s.solution.depths_m) graph_path &= g.level_of(z) >= 0;
    if (graph_path && (c.shape.name == "one_path" || c.shape.name == "one_level")) {
      for (double z : s.solution.depths_m) EXPECT_NEAR(z, 5.0, 1e-6) << s.message;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllSolvers, Budgets, ::testing::ValuesIn(cases()), [](const auto& info) {
  return sanitize(info.param.solver + "_" + info.param.shape.name);
});

}  // namespace
}  // namespace areabench
