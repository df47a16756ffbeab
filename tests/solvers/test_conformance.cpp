// Solver conformance suite (issue 3): every registered solver (plus a few non-default modes) on
// every small bundled instance and every registered problem applicable to it. A solver or problem
// added to the registries is picked up without editing this file.
//
// Per run (budget: 5 s and 800 objective evaluations): a feasible solution; the last value reported
// through SolveContext::offer equals the shared objective's re-evaluation; progress values strictly
// improve; a graph path never beats exhaustive search; the same seed gives the same result (when
// the run was stopped by the evaluation budget or finished, not by the clock).
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <ostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "areabench/errors.hpp"
#include "areabench/graph.hpp"
#include "areabench/instance.hpp"
#include "areabench/registry.hpp"

namespace areabench {
namespace {

const std::vector<std::string> kInstances = {"fig7-10", "small"};
// Non-default modes worth covering; every registered solver is covered with its defaults anyway.
const std::vector<std::string> kExtraSpecs = {
    "lookback:n=0",          "lookback:n=2,sp=dijkstra", "lookback:n=2,sp=bellman-ford",
    "lookback:n=1,fast=false", "lookback:n=1,round_trip=true", "local:method=anneal,iterations=300",
    "local:init=greedy",     "local:init=lookback",     "local:init=predetermined"};

Budget suite_budget() {
  Budget b;
  b.time_limit_s = 5;
  b.max_evaluations = 800;
  return b;
}

const Instance& instance(const std::string& name) {
  static std::map<std::string, Instance> cache;
  auto it = cache.find(name);
  if (it == cache.end()) it = cache.emplace(name, load_instance(std::string(AREABENCH_INSTANCES) + "/" + name + ".json")).first;
  return it->second;
}

bool maximize(Problem& p) { return p.objective().sense() == Sense::Maximize; }

// Exhaustive optimum over the graph paths, no budget.
double exhaustive_optimum(const std::string& inst, const std::string& problem) {
  static std::map<std::string, double> cache;
  const std::string key = inst + "/" + problem;
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  auto p = make_problem(problem, instance(inst));
  SolveSummary s = make_solver("exhaustive")->solve(*p, SolveOptions{});
  if (s.status != SolveStatus::Optimal) throw std::runtime_error("exhaustive reference failed on " + key + ": " + s.message);
  const double v = p->report(s.solution).front().value;
  cache[key] = v;
  return v;
}

struct Case {
  std::string solver, instance, problem;
};

std::vector<std::string> solver_specs() {
  std::vector<std::string> specs;
  for (const auto& s : solver_registry().all()) specs.push_back(s.name);
  specs.insert(specs.end(), kExtraSpecs.begin(), kExtraSpecs.end());
  return specs;
}

bool has_path_space(const ProblemInfo& p) {
  for (auto d : p.spaces)
    if (d == DecisionSpace::GraphPath || d == DecisionSpace::ContinuousDepths) return true;
  return false;
}

// Only the combinations the suite checks: a path problem (policy and parameter problems have their
// own suites, tests/routing and tests/yoyo) applicable to the instance. A solver that does not take
// the problem is kept: it must answer unsupported.
std::vector<Case> cases() {
  std::vector<Case> out;
  for (const auto& spec : solver_specs())
    for (const auto& inst : kInstances)
      for (const auto& p : problem_registry().all())
        if (has_path_space(p) && p.applicable(instance(inst))) out.push_back({spec, inst, p.name});
  return out;
}

// gtest prints a failing case's parameter: the spec as written, not its bytes.
void PrintTo(const Case& c, std::ostream* os) { *os << c.solver << " on " << c.instance << " / " << c.problem; }

std::string sanitize(const std::string& s) {
  std::string o;
  for (char c : s) o += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return o;
}

class Conformance : public ::testing::TestWithParam<Case> {};

TEST_P(Conformance, FeasibleReportedAndBoundedByExhaustive) {
  const Case& c = GetParam();
  const Instance& inst = instance(c.instance);
  auto prob = make_problem(c.problem, inst);
  ASSERT_NE(dynamic_cast<const PathProblem*>(prob.get()), nullptr)
      << c.problem << " declares a path decision space but is not a PathProblem: give it a suite of its own";
  auto solver = make_solver(c.solver);
  SolveOptions so;
  so.budget = suite_budget();
  so.seed = 7;
  std::vector<ProgressEvent> events;
  so.progress = [&](const ProgressEvent& e) { events.push_back(e); };
  if (!solver->supports(*prob)) {
    SolveSummary s = solver->solve(*prob, so);
    EXPECT_EQ(s.status, SolveStatus::Unsupported) << s.message;
    EXPECT_TRUE(s.solution.empty());
    return;
  }
  const SolveSummary s = solver->solve(*prob, so);
  ASSERT_TRUE(s.status == SolveStatus::Optimal || s.status == SolveStatus::Feasible || s.status == SolveStatus::Timeout)
      << to_string(s.status) << ": " << s.message;
  ASSERT_FALSE(s.solution.depths_m.empty()) << "no path within the budget: " << s.message;
  EXPECT_NO_THROW(prob->check(s.solution));
  const double v = prob->report(s.solution).front().value;
  ASSERT_FALSE(events.empty()) << "no improvement reported through SolveContext::offer";
  EXPECT_NEAR(events.back().best_value, v, 1e-9 * std::abs(v)) << "reported value differs from the re-evaluated one";
  for (size_t i = 1; i < events.size(); ++i) {
    if (maximize(*prob)) {
      EXPECT_GT(events[i].best_value, events[i - 1].best_value);
    } else {
      EXPECT_LT(events[i].best_value, events[i - 1].best_value);
    }
    EXPECT_GE(events[i].elapsed_s, events[i - 1].elapsed_s);
  }
  bool on_graph = true;
  try {
    const auto& g = dynamic_cast<PathProblem&>(*prob).graph();
    g.nodes_of(s.solution.depths_m);
  } catch (const std::exception&) {
    on_graph = false;  // a continuous path may legitimately beat the best graph path
  }
  if (on_graph) {
    const double opt = exhaustive_optimum(c.instance, c.problem);
    if (maximize(*prob)) {
      EXPECT_LE(v, opt * (1 + 1e-9) + 1e-12);
    } else {
      EXPECT_GE(v, opt * (1 - 1e-9) - 1e-12);
    }
  }
  // Same seed, same result; a run cut by the clock is not reproducible by design.
  const bool clocked = s.status == SolveStatus::Timeout && s.wall_s >= 0.9 * so.budget.time_limit_s;
  if (!clocked) {
    SolveOptions so2 = so;
    so2.progress = {};
    const SolveSummary s2 = solver->solve(*prob, so2);
    if (!(s2.status == SolveStatus::Timeout && s2.wall_s >= 0.9 * so.budget.time_limit_s)) {
      EXPECT_EQ(s2.solution.depths_m, s.solution.depths_m) << "same seed, different path";
      EXPECT_EQ(to_string(s2.status), to_string(s.status));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllSolvers, Conformance, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<Case>& i) {
                           return sanitize(i.param.solver + "__" + i.param.instance + "__" + i.param.problem);
                         });

// A problem in a decision space no path solver has: every solver must say Unsupported.
class DummyObjective : public Objective {
 public:
  std::string name() const override { return "test_dummy"; }
  std::string unit() const override { return "1"; }
  std::vector<ObjectiveValue> details(const Solution& s) const override {
    return {{"test_dummy", s.params.empty() ? 0.0 : s.params[0], "1"}};
  }

 protected:
  double do_evaluate(const Solution& s) override { return s.params.empty() ? 0.0 : s.params[0]; }
};

class IntegerRealProblem : public Problem {
 public:
  std::string name() const override { return "test_integer_real"; }
  std::vector<DecisionSpace> spaces() const override { return {DecisionSpace::IntegerReal}; }
  const Instance& instance() const override { return areabench::instance("small"); }
  Objective& objective() override { return obj_; }
  void check(const Solution&) const override {}
  std::vector<ObjectiveValue> report(const Solution& s) override { return obj_.details(s); }

 private:
  DummyObjective obj_;
};

TEST(ConformanceUnsupported, IntegerRealProblemIsUnsupportedByEveryPathSolver) {
  IntegerRealProblem p;
  for (const auto& spec : solver_specs()) {
    SCOPED_TRACE(spec);
    auto solver = make_solver(spec);
    const auto* info = solver_registry().find(parse_spec(spec).name);
    ASSERT_NE(info, nullptr);
    bool space_listed = false;
    for (auto d : info->spaces) space_listed |= d == DecisionSpace::IntegerReal;
    if (space_listed) continue;  // a yoyo-parameter solver would handle it
    EXPECT_FALSE(solver->supports(p));
    SolveSummary s;
    EXPECT_NO_THROW(s = solver->solve(p, SolveOptions{}));
    EXPECT_EQ(s.status, SolveStatus::Unsupported) << s.message;
    EXPECT_TRUE(s.solution.empty());
  }
}

// A tiny evaluation budget: no crash, no Error, and anything returned is feasible.
TEST(ConformanceBudget, TinyEvaluationBudget) {
  auto prob = make_problem("svp_path", instance("small"));
  for (const auto& spec : solver_specs()) {
    SCOPED_TRACE(spec);
    auto solver = make_solver(spec);
    SolveOptions so;
    so.budget.max_evaluations = 3;
    so.budget.time_limit_s = 5;
    const SolveSummary s = solver->solve(*prob, so);
    EXPECT_NE(s.status, SolveStatus::Error) << s.message;
    EXPECT_NE(s.status, SolveStatus::Invalid) << s.message;
    if (!s.solution.depths_m.empty()) {
      EXPECT_NO_THROW(prob->check(s.solution));
    }
  }
}

TEST(ConformanceBudget, LookbackStopsOnTheClock) {
  auto prob = make_problem("svp_path", instance("mb06-b5"));
  SolveOptions so;
  so.budget.time_limit_s = 0.2;
  const SolveSummary s = make_solver("lookback:n=4,max_windows=1e9")->solve(*prob, so);
  EXPECT_EQ(s.status, SolveStatus::Timeout) << s.message;
  // Without the clock this search runs for minutes (60 s measured, still going): 20 s means it
  // stopped on the clock, whatever the load. The overshoot itself is BM_LookbackClockStop.
  EXPECT_LT(s.wall_s, 20.0);
}

// The registries' decision spaces are what the problems and solvers do: ProblemInfo::spaces is the
// made problem's spaces(), and a solver that does not take any of them (solver_takes_problem false,
// so a suite's "*" leaves it out) refuses the problem (so no run is lost by leaving it out).
TEST(RegistrySpaces, DeclaredSpacesMatchProblemsAndSolvers) {
  // The path instances and the bundled fleet example, the only kind of file fleet_svp applies to.
  const std::vector<std::string> instances = {"fig7-10", "small", "fleet/small-pair"};
  for (const auto& pi : problem_registry().all()) {
    int made = 0;
    for (const auto& inst : instances) {
      if (!pi.applicable(instance(inst))) continue;
      auto prob = make_problem(pi.name, instance(inst));
      ++made;
      EXPECT_EQ(prob->spaces(), pi.spaces) << pi.name << " on " << inst;
      for (const auto& si : solver_registry().all())
        if (!solver_takes_problem(si, pi)) {
          EXPECT_FALSE(make_solver(si.name)->supports(*prob)) << si.name << " on " << pi.name;
        }
    }
    EXPECT_GT(made, 0) << pi.name << " applies to none of the conformance instances";
  }
  const auto& P = problem_registry();
  const auto& S = solver_registry();
  EXPECT_TRUE(solver_takes_problem(S.get("lookback"), P.get("svp_path")));
  EXPECT_TRUE(solver_takes_problem(S.get("lookback"), P.get("linear_tl_path")));
  EXPECT_FALSE(solver_takes_problem(S.get("lookback"), P.get("yoyo_params")));
  EXPECT_FALSE(solver_takes_problem(S.get("grid"), P.get("svp_path")));
  EXPECT_TRUE(solver_takes_problem(S.get("grid"), P.get("yoyo_params")));
  EXPECT_FALSE(solver_takes_problem(S.get("kernel_q"), P.get("linear_tl_path")));
  EXPECT_TRUE(solver_takes_problem(S.get("kernel_q"), P.get("adaptive_routing")));
}

// n >= N-1: every arc sees the whole history; the look-back equals exhaustive search, with every
// shortest-path algorithm and with both kernels.
TEST(LookbackExact, EqualsExhaustive) {
  for (const auto& inst : kInstances)
    for (const auto& pi : problem_registry().all()) {
      if (!pi.applicable(instance(inst))) continue;
      auto prob = make_problem(pi.name, instance(inst));
      if (!prob->has_space(DecisionSpace::GraphPath)) continue;
      const int N = instance(inst).stages();
      const double opt = exhaustive_optimum(inst, pi.name);
      std::vector<std::string> specs;
      for (const std::string sp : {"dag", "dijkstra", "bellman-ford"}) specs.push_back("sp=" + sp + ",n=" + std::to_string(N));
      specs.push_back("n=" + std::to_string(N - 1));
      specs.push_back("n=" + std::to_string(N + 3));
      specs.push_back("fast=false,n=" + std::to_string(N));
      for (const auto& sp : specs) {
        const std::string spec = "lookback:" + sp;
        SCOPED_TRACE(inst + " " + pi.name + " " + spec);
        const SolveSummary s = make_solver(spec)->solve(*prob, SolveOptions{});
        ASSERT_EQ(s.status, SolveStatus::Optimal) << s.message;
        EXPECT_NEAR(prob->report(s.solution).front().value, opt, 1e-9 * std::abs(opt));
        // The additive look-back value of the chosen path is then the objective itself.
        EXPECT_NEAR(s.stats.at("lookback_estimate"), opt, 1e-9 * std::abs(opt));
      }
    }
}

// The arc costs are computed on the pool (the segment blocks, then the window units): one and two
// threads give the same path bit for bit and the same look-back estimate and objective, on
// fig7-10, small and mb06-b5 with n = 1, 2 and on the small round trip.
TEST(LookbackThreads, OneAndTwoThreadsGiveTheSamePath) {
  for (const std::string inst : {"fig7-10", "small", "mb06-b5"})
    for (const std::string n : {"1", "2"}) {
      SCOPED_TRACE(inst + " n=" + n);
      auto prob = make_problem("svp_path", instance(inst));
      const SolveSummary a = make_solver("lookback:threads=1,n=" + n)->solve(*prob, SolveOptions{});
      const SolveSummary b = make_solver("lookback:threads=2,n=" + n)->solve(*prob, SolveOptions{});
      ASSERT_EQ(a.status, SolveStatus::Feasible) << a.message;
      ASSERT_EQ(b.status, SolveStatus::Feasible) << b.message;
      EXPECT_EQ(a.solution.depths_m, b.solution.depths_m);
      const double ea = a.stats.at("lookback_estimate"), eb = b.stats.at("lookback_estimate");
      EXPECT_NEAR(ea, eb, 1e-12 * std::abs(ea));
      EXPECT_GT(ea, 0.0);
      EXPECT_NEAR(prob->report(a.solution).front().value, prob->report(b.solution).front().value,
                  1e-12 * std::abs(prob->report(a.solution).front().value));
    }
  auto prob = make_problem("svp_path", instance("small"));
  const SolveSummary a = make_solver("lookback:threads=1,n=1,round_trip=true")->solve(*prob, SolveOptions{});
  const SolveSummary b = make_solver("lookback:threads=2,n=1,round_trip=true")->solve(*prob, SolveOptions{});
  EXPECT_EQ(a.solution.depths_m, b.solution.depths_m);
  EXPECT_EQ(a.solution.return_depths_m, b.solution.return_depths_m);
  EXPECT_FALSE(a.solution.return_depths_m.empty());
}

// Fig. 7-10: the augmented 1-step graph has one state per arc of the original graph plus the start
// and the sink (Fig. 7-13), and one arc per pair of consecutive arcs plus the start arcs.
TEST(LookbackGraph, Fig710SizesForOneStep) {
  auto prob = make_problem("svp_path", instance("fig7-10"));
  const auto& g = dynamic_cast<PathProblem&>(*prob).graph();
  ASSERT_EQ(g.arc_count(), 46);
  const SolveSummary s = make_solver("lookback:n=1")->solve(*prob, SolveOptions{});
  ASSERT_EQ(s.status, SolveStatus::Feasible) << s.message;
  // States: the start plus one per arc between stage nodes, plus the sink; arcs: the start arcs,
  // one per pair of consecutive arcs, one per last-layer state (= arc into stage N) into the sink.
  const int last = static_cast<int>(g.stage_nodes(g.stages()).size());
  const int start_arcs = static_cast<int>(g.successors(g.start()).size());
  int pairs = 0;
  for (int u = 0; u < g.node_count(); ++u)
    for (int v : g.successors(u))
      if (v != g.end())
        for (int w : g.successors(v)) pairs += w != g.end();
  EXPECT_EQ(last, 4);
  EXPECT_EQ(start_arcs, 3);
  EXPECT_EQ(s.stats.at("states"), 1 + (46 - last) + 1);
  int into_last = 0;
  for (int u : g.stage_nodes(g.stages() - 1)) into_last += static_cast<int>(g.successors(u).size());
  EXPECT_EQ(s.stats.at("arcs"), start_arcs + pairs + into_last);
  EXPECT_EQ(s.stats.at("arc_costs"), start_arcs + pairs);
}

TEST(LookbackRoundTrip, ReturnLegIsFeasibleAndAddsInformation) {
  auto prob = make_problem("svp_path", instance("small"));
  const SolveSummary s = make_solver("lookback:n=1,round_trip=true")->solve(*prob, SolveOptions{});
  ASSERT_EQ(s.status, SolveStatus::Feasible) << s.message;
  const auto& out = s.solution.depths_m;
  const auto& ret = s.solution.return_depths_m;
  ASSERT_EQ(ret.size(), out.size());
  EXPECT_EQ(ret.front(), out.back());   // the return starts at the turn point
  EXPECT_EQ(ret.back(), out.front());   // and ends at the start depth
  Solution rev;
  rev.depths_m.assign(ret.rbegin(), ret.rend());
  EXPECT_NO_THROW(prob->check(rev));    // pitch and clearance are symmetric in direction
  const double outbound = prob->report(s.solution).front().value;
  EXPECT_GT(s.stats.at("return_leg_gain"), 0.0);
  EXPECT_NEAR(s.stats.at("round_trip_objective"), outbound + s.stats.at("return_leg_gain"), 1e-9 * outbound);
  EXPECT_GE(s.stats.at("round_trip_iterations"), 1.0);
  // Both legs together reduce more than any single outbound path can.
  EXPECT_GT(s.stats.at("round_trip_objective"), exhaustive_optimum("small", "svp_path"));
}

}  // namespace
}  // namespace areabench
