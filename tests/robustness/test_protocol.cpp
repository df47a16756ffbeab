// Issue 8, the parameter and protocol half: bad solver specs and CLI options end with exit 2 and a
// message naming the spec or option and the expectation (defect classes 3, 6, 7 as far as they
// concern specs and options); the run protocol shared by solve, sweep and the runner.
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include "areabench/errors.hpp"
#include "areabench/protocol.hpp"
#include "areabench/registry.hpp"
#include "helpers.hpp"

namespace {

using namespace areabench;

struct Result {
  int code;
  std::string out;
  double seconds;
};

// Runs the CLI with stdout and stderr merged; memory capped at 1 GB (ulimit -v, KiB).
Result run(const std::string& args, const std::string& env = "") {
  const std::string cmd = "ulimit -v 1048576; " + env + " " + std::string(AREABENCH_CLI) + " " + args + " 2>&1";
  const auto t0 = std::chrono::steady_clock::now();
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
  const int st = pclose(p);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out,
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()};
}

const std::string kSmall = test::instance_path("small.json");

// Exit 2 within 2 s, and every expected piece of the message is there.
void expect_refused(const std::string& args, const std::vector<std::string>& pieces, const std::string& env = "") {
  const Result r = run(args, env);
  EXPECT_EQ(r.code, 2) << args << "\n" << r.out;
  EXPECT_LT(r.seconds, 2.0) << args;
  for (const auto& p : pieces) EXPECT_NE(r.out.find(p), std::string::npos) << args << ": no '" << p << "' in\n" << r.out;
}

void solve_refused(const std::string& solver, const std::vector<std::string>& pieces) {
  expect_refused("solve " + kSmall + " --solver '" + solver + "'", pieces);
}

// Class 7: integers parsed strictly, never truncated or wrapped.
TEST(RobustnessSpec, IntegersAreNotTruncated) {
  solve_refused("lookback:n=4294967297", {"lookback:n = 4294967297", "out of range", "[0, 1000000]"});
  solve_refused("exhaustive:max_paths=-1", {"exhaustive:max_paths = -1", "out of range", "[1, "});
  solve_refused("lookback:n=1.5", {"lookback:n = '1.5'", "expected an integer"});
  solve_refused("lookback:n=0x10", {"lookback:n = '0x10'", "expected an integer"});
  solve_refused("lookback:n=99999999999999999999", {"lookback:n", "expected an integer"});
  solve_refused("local:t0=nan", {"local:t0 = 'nan'", "expected a finite number"});
}

TEST(RobustnessSpec, ThreadsWithinTheResourceLimit) {
  solve_refused("lookback:threads=-1", {"lookback:threads = -1", "out of range", "[0, 256]"});
  solve_refused("lookback:threads=100000", {"lookback:threads = 100000", "resource limit 256", "AREABENCH_MAX_THREADS"});
  expect_refused("evaluate " + kSmall + " --path 5,25,45,65,45,25,5 --objective mc_tl:threads=100000",
                 {"mc_tl:threads = 100000", "AREABENCH_MAX_THREADS"});
}

TEST(RobustnessSpec, DuplicateAndMalformedKeys) {
  solve_refused("lookback:n=1,n=2", {"parameter 'n' given twice", "lookback:n=1,n=2"});
  solve_refused("lookback:n=1,", {"malformed parameter ''", "expected key=value"});
  solve_refused("lookback:m=1", {"unknown parameter 'm' for 'lookback'", "n (int [0, 1000000], default 1)"});
  solve_refused("lookback:sp=astar", {"lookback:sp = 'astar'", "expected one of dag | dijkstra | bellman-ford"});
}

// Class 6 (spec part): a parameter outside what the library accepts is bad input (was exit 1).
TEST(RobustnessSpec, OutOfRangeParametersAreBadInput) {
  solve_refused("ga:tournament=1000", {"ga: tournament = 1000 exceeds pop = 40"});
  solve_refused("ompl:fmt_radius=-1", {"ompl:fmt_radius = -1", "(0, 100]"});
  solve_refused("ga:pop=0", {"ga:pop = 0", "[2, 100000]"});
  solve_refused("ga:mutation=gaussian,param_m=5", {"gaussian width must be in [0, 1]"});
  solve_refused("nlopt:algo=GN_NOPE", {"unknown algorithm 'GN_NOPE'"});
  expect_refused("solve " + kSmall + " --problem linear_tl_path:step=0 --solver yoyo", {"linear_tl_path:step = 0", "(0, 100]"});
}

// Class 3 (spec part): resource parameters are refused above a stated limit that an environment
// variable raises, before anything is allocated.
TEST(RobustnessSpec, ResourceLimitsStateTheLimitAndHowToRaiseIt) {
  solve_refused("ga:pop=1000000000", {"ga:pop = 1000000000", "resource limit 100000", "AREABENCH_GA_MAX_POP"});
  solve_refused("ipopt:groups=1000000000", {"ipopt:groups = 1000000000", "resource limit 100", "AREABENCH_IPOPT_MAX_GROUPS"});
  solve_refused("ompl:samples=1000000000", {"ompl:samples", "AREABENCH_OMPL_MAX_SAMPLES"});
  solve_refused("lookback:n=1000000000", {"lookback:n = 1000000000", "[0, 1000000]"});
  // The variable raises it: pop=3 under a limit of 2 is refused, under the default it runs.
  EXPECT_EQ(run("solve " + kSmall + " --solver ga:pop=3,gens=1").code, 0);
  expect_refused("solve " + kSmall + " --solver ga:pop=3,gens=1", {"ga:pop = 3 is above the resource limit 2"},
                 "AREABENCH_GA_MAX_POP=2");
  // list --json shows the limit in force.
  const Result l = run("list solvers --json", "AREABENCH_MAX_THREADS=512");
  ASSERT_EQ(l.code, 0) << l.out;
  for (const auto& s : nlohmann::json::parse(l.out))
    if (s["name"] == "lookback")
      for (const auto& p : s["params"])
        if (p["name"] == "threads") {
          EXPECT_EQ(p["max"], 512);
          EXPECT_EQ(p["limit_env"], "AREABENCH_MAX_THREADS");
          EXPECT_EQ(p["range"], "[0, 512]");
        }
}

// n above N-1 means the same as N-1: clamped, and said so.
TEST(RobustnessSpec, LookbackNClampsToNMinusOne) {
  const Result r = run("solve " + kSmall + " --solver lookback:n=1000000 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "optimal");
  EXPECT_NE(j["message"].get<std::string>().find("n=1000000 clamped to N-1=5"), std::string::npos) << j["message"];
  EXPECT_EQ(j["stats"]["n_used"], 5);
  const Result e = run("solve " + kSmall + " --solver exhaustive --json");
  ASSERT_EQ(e.code, 0) << e.out;
  EXPECT_EQ(j["path_m"], nlohmann::json::parse(e.out)["path_m"]);  // exact, as the exhaustive optimum
}

// Class 7 (options): seeds, budgets and paths parsed strictly.
TEST(RobustnessOptions, BudgetsSeedsAndPathsAreStrict) {
  const std::string s = "solve " + kSmall + " --solver yoyo ";
  expect_refused(s + "--seed -1", {"--seed = '-1'", "expected an integer in [0, "});
  expect_refused(s + "--seed 1e3", {"--seed = '1e3'"});
  expect_refused(s + "--time-limit -1", {"--time-limit = '-1'", "seconds >= 0"});
  expect_refused(s + "--time-limit nan", {"--time-limit = 'nan'", "finite"});
  expect_refused(s + "--time-limit inf", {"--time-limit = 'inf'"});
  expect_refused(s + "--max-evals -5", {"--max-evals = '-5'", "expected an integer in [-1, "});
  expect_refused(s + "--max-evals 0", {"--max-evals = '0'"});
  expect_refused(s + "--init 5,25,45,65,45,25,5,", {"--init: waypoint 7", "stray comma"});
  const std::string e = "evaluate " + kSmall + " --path ";
  expect_refused(e + "5,25,45,65,45,25,5,", {"--path: waypoint 7", "stray comma"});
  expect_refused(e + "5,0x19,45,65,45,25,5", {"--path: waypoint 1", "'0x19'"});
  expect_refused(e + "5,,45,65,45,25,5", {"--path: waypoint 1"});
  expect_refused(e + "'5, 25,45,65,45,25,5'", {"--path: waypoint 1", "' 25'"});
  expect_refused("sweep " + kSmall + " --time-limit -3", {"--time-limit = '-3'"});
  expect_refused("sweep " + kSmall + " --seed x", {"--seed = 'x'"});
}

// Protocol: a problem that does not apply is refused, never built on invented defaults.
TEST(RobustnessProtocol, SolveRefusesAProblemThatDoesNotApply) {
  const auto f = std::filesystem::temp_directory_path() / "areabench_robust_no_acoustics.json";
  std::ofstream(f) << test::tiny_instance_text();
  expect_refused("solve " + f.string() + " --problem linear_tl_path --solver yoyo",
                 {"problem 'linear_tl_path' does not apply to instance 'tiny'", f.string(), "acoustic set-up"});
  // sweep reports and skips it; it is not fatal.
  const Result r = run("sweep " + f.string() + " --problem linear_tl_path --time-limit 1");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("skipped: problem 'linear_tl_path' does not apply"), std::string::npos) << r.out;
}

// Any iterative solver honours the time budget: a GA with a huge population stops at the limit
// (it used to build its whole population first).
TEST(RobustnessProtocol, GaHonoursTheTimeLimit) {
  const Result r = run("solve " + kSmall + " --solver ga:pop=100000,gens=100000000 --time-limit 0.5 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_LT(r.seconds, 2.0);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "timeout");
  EXPECT_LT(j["wall_s"].get<double>(), 1.0);
}

// In-process: the protocol catches a solver's exception, marks an infeasible answer invalid and
// a non-finite objective an error, and re-scores every answer with the shared objective.
class FakeSolver : public Solver {
 public:
  enum Mode { Throw, Infeasible, Honest, Lying };
  explicit FakeSolver(Mode m) : m_(m) {}
  std::string name() const override { return "fake"; }
  bool supports(const Problem&) const override { return true; }
  SolveSummary solve(Problem& p, const SolveOptions& o) override {
    if (m_ == Throw) throw NotPositiveDefinite("prior covariance (test)");
    SolveContext ctx(p, o);
    Solution s;
    const int N = p.instance().stages();
    for (int k = 0; k <= N; ++k) s.depths_m.push_back(m_ == Infeasible && k == 3 ? 500.0 : 5.0 + 10.0 * (k % 2));
    ctx.offer(s, m_ == Lying ? 1e300 : 0.0);
    SolveSummary out = ctx.finish(SolveStatus::Feasible, "fake");
    if (m_ == Lying) out.stats["claimed"] = 1e300;
    return out;
  }

 private:
  Mode m_;
};

TEST(RobustnessProtocol, RunSolverCatchesRescoresAndMarksInvalid) {
  const Instance inst = test::bundled("small.json");
  auto problem = make_applicable_problem("svp_path", inst);
  FakeSolver thrower(FakeSolver::Throw), bad(FakeSolver::Infeasible), liar(FakeSolver::Lying);
  const RunOutcome a = run_solver(*problem, thrower, SolveOptions{});
  EXPECT_EQ(a.summary.status, SolveStatus::Error);
  EXPECT_NE(a.summary.message.find("solver threw: prior covariance (test)"), std::string::npos) << a.summary.message;
  EXPECT_FALSE(a.has_value());
  const RunOutcome b = run_solver(*problem, bad, SolveOptions{});
  EXPECT_EQ(b.summary.status, SolveStatus::Invalid) << b.summary.message;
  EXPECT_FALSE(b.has_value());
  // The lying solver's own number is never reported: the value is the shared objective's.
  const RunOutcome c = run_solver(*problem, liar, SolveOptions{});
  ASSERT_TRUE(c.has_value()) << c.summary.message;
  Solution s = c.summary.solution;
  EXPECT_DOUBLE_EQ(c.value(), problem->objective().evaluate(s));
  EXPECT_LT(c.value(), 1e300);
  EXPECT_EQ(c.objectives.front().name, "svp_variance.reduction");
}

TEST(RobustnessProtocol, NotApplicableNamesInstanceAndNeed) {
  const Instance inst = parse_instance(test::tiny_instance_text(), "tiny.json");
  EXPECT_EQ(not_applicable("svp_path", inst), "");
  const std::string why = not_applicable("linear_tl_path", inst);
  EXPECT_NE(why.find("does not apply to instance 'tiny'"), std::string::npos) << why;
  EXPECT_THROW(make_applicable_problem("linear_tl_path", inst), std::invalid_argument);
  EXPECT_THROW(not_applicable("no_such_problem", inst), std::invalid_argument);
}

}  // namespace
