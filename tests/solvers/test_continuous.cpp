// Tests of the ga, nlopt, ipopt and ompl solvers (issue 3) and of the Ipopt surrogate, on the
// bundled small instance (exhaustive optimum computed here, 0.4 s) and fig7-10.
// Bounds asserted below were measured (see the comment at each) and carry a margin.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "areabench/graph.hpp"
#include "areabench/instance.hpp"
#include "areabench/registry.hpp"
#include "areabench/solvers/continuous_path.hpp"
#include "areabench/solvers/surrogate.hpp"

namespace areabench {
namespace {

const Instance& instance(const std::string& name) {
  static std::map<std::string, Instance> cache;
  auto it = cache.find(name);
  if (it == cache.end()) it = cache.emplace(name, load_instance(std::string(AREABENCH_INSTANCES) + "/" + name + ".json")).first;
  return it->second;
}

struct Fixture {
  std::unique_ptr<Problem> problem = make_problem("svp_path", instance("small"));
  PathProblem& path() { return dynamic_cast<PathProblem&>(*problem); }
  double value(const std::vector<double>& z) {
    Solution s;
    s.depths_m = z;
    return problem->report(s).front().value;
  }
};

double small_optimum() {
  static const double v = [] {
    Fixture f;
    const SolveSummary s = make_solver("exhaustive")->solve(*f.problem, SolveOptions{});
    return f.value(s.solution.depths_m);
  }();
  return v;
}

SolveSummary run(const std::string& spec, Problem& p, std::uint64_t seed = 1) {
  SolveOptions o;
  o.seed = seed;
  o.budget.time_limit_s = 30;
  return make_solver(spec)->solve(p, o);
}

// --- Surrogate -------------------------------------------------------------------------------

// Feasible continuous paths away from the SVP grid lines (5 m) where σ's z-derivative jumps.
std::vector<std::vector<double>> probe_paths() {
  return {{5, 21.3, 33.7, 27.1, 43.9, 38.2, 52.6},
          {5, 12.2, 18.9, 28.6, 21.4, 12.8, 8.3},
          {5, 23.8, 42.1, 61.3, 48.7, 31.2, 17.6}};
}

TEST(SvpSurrogate, AnalyticGradientMatchesCentralDifferences) {
  Fixture f;
  const solvers::PathGeometry geo(f.problem->instance());
  const solvers::SvpSurrogate sur(f.problem->instance());
  for (const auto& z : probe_paths()) {
    ASSERT_TRUE(geo.feasible(z));
    std::vector<double> g;
    const double v = sur.value(z, &g);
    ASSERT_EQ(g.size(), z.size());
    double gmax = 0;
    for (double x : g) gmax = std::max(gmax, std::abs(x));
    ASSERT_GT(gmax, 0);
    for (size_t k = 1; k < z.size(); ++k) {
      const double h = 1e-3;  // m
      auto zp = z, zm = z;
      zp[k] += h;
      zm[k] -= h;
      const double fd = (sur.value(zp) - sur.value(zm)) / (2 * h);
      EXPECT_NEAR(g[k], fd, 1e-5 * gmax + 1e-7 * std::abs(v)) << "waypoint " << k;
    }
  }
}

// The surrogate tracks the shared objective: on these graph paths it is 90.4-93.3 % of it
// (measured; one super-observation at the mean depth of a piece carries less information than
// the same samples spread over several OA nodes).
TEST(SvpSurrogate, CloseToTheSharedObjective) {
  Fixture f;
  const solvers::SvpSurrogate sur(f.problem->instance());
  const PathGraph& g = f.path().graph();
  for (const auto& z : {solvers::snap_to_graph(g, probe_paths()[0]), solvers::snap_to_graph(g, probe_paths()[1]),
                        solvers::snap_to_graph(g, probe_paths()[2])}) {
    const double truth = f.value(z), s = sur.value(z);
    EXPECT_GT(s / truth, 0.87);
    EXPECT_LT(s / truth, 0.97);
  }
}

// --- GA --------------------------------------------------------------------------------------

// Defaults (pop 40, 60 generations, about 300-400 distinct paths of 4183) found the exhaustive
// optimum for seeds 1-3; a small budget (pop 20, 15 generations, 100-150 paths) reached
// 99.33-100 % of it over seeds 1-10 (97.8 % without the baseline seeds).
TEST(Ga, ReachesTheExhaustiveOptimumOnSmall) {
  Fixture f;
  for (std::uint64_t seed : {1, 2, 3}) {
    const SolveSummary s = run("ga", *f.problem, seed);
    ASSERT_EQ(s.status, SolveStatus::Feasible) << s.message;
    EXPECT_NEAR(f.value(s.solution.depths_m), small_optimum(), 1e-9 * small_optimum()) << "seed " << seed;
  }
  for (std::uint64_t seed : {4, 5, 6, 7, 8}) {
    const SolveSummary s = run("ga:pop=20,gens=15", *f.problem, seed);
    EXPECT_GE(f.value(s.solution.depths_m), 0.985 * small_optimum()) << "seed " << seed;
    EXPECT_LT(s.evaluations, 200);
  }
}

TEST(Ga, EveryChromosomeIsRepairedOntoTheGraph) {
  Fixture f;
  const PathGraph& g = f.path().graph();
  // Nearest graph path of an infeasible level vector (60 m jumps, pitch limit 20.9 m): squared
  // distance 40² + 5·20² = 3600 m², less than the 4800 m² of the stage-by-stage 5,25,5,25,...
  const auto z = solvers::snap_to_graph(g, {5, 65, 5, 65, 5, 65, 5});
  EXPECT_NO_THROW(g.nodes_of(z));
  EXPECT_EQ(z, (std::vector<double>{5, 25, 25, 45, 25, 45, 25}));
  const SolveSummary s = run("ga:baselines=false,pop=10,gens=3", *f.problem, 3);
  EXPECT_NO_THROW(g.nodes_of(s.solution.depths_m));
  EXPECT_GT(s.stats.at("repaired_chromosomes"), 0);
}

// --- NLopt -----------------------------------------------------------------------------------

// maxeval=300 (+100 COBYLA) measured: ISRES 100.0 %, ESCH 99.1 %, CRS2_LM 101.5 %, DIRECT_L
// 99.3 %, COBYLA alone 100.1 % of the graph optimum (continuous paths may exceed it); snapped
// 90.6-98.6 %.
TEST(Nlopt, ContinuousResultFeasibleAndSnappedScoreConsistent) {
  Fixture f;
  const PathGraph& g = f.path().graph();
  for (const std::string algo : {"GN_ISRES", "GN_ESCH", "GN_CRS2_LM", "GN_DIRECT_L", "LN_COBYLA"}) {
    SCOPED_TRACE(algo);
    const SolveSummary s = run("nlopt:algo=" + algo + ",maxeval=300,refine_maxeval=100", *f.problem, 5);
    ASSERT_EQ(s.status, SolveStatus::Feasible) << s.message;
    EXPECT_NO_THROW(f.problem->check(s.solution));
    const double v = f.value(s.solution.depths_m);
    EXPECT_DOUBLE_EQ(s.stats.at("continuous_value"), v);
    EXPECT_GE(v, 0.97 * small_optimum());
    const auto snapped = solvers::snap_to_graph(g, s.solution.depths_m);
    EXPECT_NO_THROW(g.nodes_of(snapped));
    EXPECT_DOUBLE_EQ(s.stats.at("snapped_value"), f.value(snapped));
    EXPECT_LE(s.stats.at("snapped_value"), small_optimum() * (1 + 1e-12));
    EXPECT_GE(s.stats.at("snapped_value"), 0.85 * small_optimum());
    EXPECT_LE(s.evaluations, 300 + 100 + 5);  // + start, snapped score, NLopt's last-step overshoot
  }
}

TEST(Nlopt, SnappedOutputIsAGraphPathAndUnknownAlgorithmsAreRejected) {
  Fixture f;
  const SolveSummary s = run("nlopt:algo=GN_CRS2_LM,maxeval=200,output=snapped", *f.problem, 2);
  EXPECT_NO_THROW(f.path().graph().nodes_of(s.solution.depths_m));
  EXPECT_DOUBLE_EQ(f.value(s.solution.depths_m), s.stats.at("snapped_value"));
  EXPECT_THROW(make_solver("nlopt:algo=GN_NOPE"), std::invalid_argument);
  EXPECT_THROW(make_solver("nlopt:algo=GN_ESCH,constraints=inequality"), std::invalid_argument);
}

// --- Ipopt -----------------------------------------------------------------------------------

// Measured on small: 185063 = 101.4 % of the graph optimum, from the yoyo start; every start
// improved. The returned path must beat every start it was given (yoyo 49.8 %, look-back).
TEST(Ipopt, ImprovesOnItsStartsOnSmall) {
  Fixture f;
  const SolveSummary s = run("ipopt", *f.problem);
  ASSERT_EQ(s.status, SolveStatus::Feasible) << s.message;
  const double v = f.value(s.solution.depths_m);
  EXPECT_EQ(s.stats.at("returned_ipopt_result"), 1.0) << s.message;
  EXPECT_GE(v, 0.995 * small_optimum());
  EXPECT_GT(v, f.value(run("lookback:n=1", *f.problem).solution.depths_m));
  EXPECT_GT(s.stats.at("surrogate_value"), 0);
}

// --- OMPL ------------------------------------------------------------------------------------

// samples=150 measured: PRM* 100.1 %, LazyPRM* 97.4 %, BIT* 98.7 %, FMT* 97.7 % of the graph
// optimum, each from its own roadmap/tree path.
TEST(Ompl, EveryPlannerFindsAGoodRoadmapPathAndIsDeterministic) {
  Fixture f;
  for (const std::string pl : {"PRMstar", "LazyPRMstar", "BITstar", "FMT"}) {
    SCOPED_TRACE(pl);
    const SolveSummary a = run("ompl:planner=" + pl, *f.problem, 11);
    const SolveSummary b = run("ompl:planner=" + pl, *f.problem, 11);
    ASSERT_EQ(a.status, SolveStatus::Feasible) << a.message;
    EXPECT_EQ(a.stats.at("found_roadmap_path"), 1.0) << a.message;
    EXPECT_EQ(a.stats.at("cost_clamps"), 0.0);
    EXPECT_NO_THROW(f.problem->check(a.solution));
    EXPECT_GE(f.value(a.solution.depths_m), 0.93 * small_optimum());
    EXPECT_EQ(a.solution.depths_m, b.solution.depths_m) << "same seed, different path";
  }
}

}  // namespace
}  // namespace areabench
