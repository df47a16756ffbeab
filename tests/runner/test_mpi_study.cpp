// `mpirun -np 2 areabench run SUITE --distribute truths` (issue 25.4): the Monte-Carlo loops of
// one run split over two ranks give the same database figures, bit for bit, as one process, for
// each of the three Monte-Carlo workloads (yoyo_params evaluator=mc, adaptive_routing training and
// test simulation and planning, mc_tl), and rank 1 really computed part of the jobs.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "test_helpers.hpp"

namespace areabench::runner {
namespace {

// The JSON without its timings (keys "seconds" and "*_s", at any depth): measurements, not results.
nlohmann::json without_times(nlohmann::json j) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end();) {
      const std::string k = it.key();
      if (k == "seconds" || (k.size() > 2 && k.compare(k.size() - 2, 2, "_s") == 0)) {
        it = j.erase(it);
      } else {
        *it = without_times(*it);
        ++it;
      }
    }
  } else if (j.is_array()) {
    for (auto& x : j) x = without_times(x);
  }
  return j;
}

// Every recorded figure of every run: key -> figures. Wall and CPU times and the timings inside
// the solution and stats JSON are left out.
std::map<std::string, std::string> figures(const std::string& db_path) {
  std::map<std::string, std::string> out;
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    sqlite3_close(db);
    return out;
  }
  auto text = [](sqlite3_stmt* s, int i) {
    const auto* t = sqlite3_column_text(s, i);
    return t ? std::string(reinterpret_cast<const char*>(t)) : std::string("NULL");
  };
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(db,
                     "SELECT run_key, status, message, evaluations, path_json, params_json, solution_json, "
                     "printf('%!.17g', objective_value), stats_json, id FROM runs",
                     -1, &s, nullptr);
  std::map<long long, std::string> key_of;
  while (sqlite3_step(s) == SQLITE_ROW) {
    std::string row;
    for (int i = 1; i <= 5; ++i) row += text(s, i) + "\n";
    for (int i : {6, 8}) row += (text(s, i) == "NULL" ? "NULL" : without_times(nlohmann::json::parse(text(s, i))).dump()) + "\n";
    row += text(s, 7) + "\n";
    out[text(s, 0)] = row;
    key_of[sqlite3_column_int64(s, 9)] = text(s, 0);
  }
  sqlite3_finalize(s);
  sqlite3_prepare_v2(db, "SELECT run_id, objective, printf('%!.17g', value), unit FROM objective_values ORDER BY run_id, objective",
                     -1, &s, nullptr);
  while (sqlite3_step(s) == SQLITE_ROW)
    out[key_of[sqlite3_column_int64(s, 0)]] += text(s, 1) + " = " + text(s, 2) + " " + text(s, 3) + "\n";
  sqlite3_finalize(s);
  sqlite3_close(db);
  return out;
}

// Runs the one-run suite serially and on two ranks; compares every figure.
void expect_two_ranks_identical(const std::string& tag, const std::string& instance, const std::string& problem,
                                const std::string& solver, const std::string& figure, const nlohmann::json& budget = nullptr) {
#if !AREABENCH_TEST_WITH_MPI
  (void)tag, (void)instance, (void)problem, (void)solver, (void)figure, (void)budget;
  GTEST_SKIP() << "this build has no MPI back end (configured with -DAREABENCH_WITH_MPI=OFF): nothing to distribute";
#else
  const std::string dir = test::temp_dir("mpi-study-" + tag);
  const std::string suite = dir + "/suite.json";
  nlohmann::json js{{"name", "mpi-study-" + tag},
                    {"seed", 3},
                    {"repetitions", 1},
                    {"instances", {test::instance_path(instance)}},
                    {"problems", {problem}},
                    {"solvers", {solver}}};
  if (!budget.is_null()) js["budget"] = budget;
  std::ofstream(suite) << js.dump();
  const std::string one = dir + "/one.sqlite", two = dir + "/two.sqlite";
  const auto serial = test::cli("run '" + suite + "' --db '" + one + "' --no-progress-bar");
  ASSERT_EQ(serial.code, 0) << serial.output;
  const std::string log = dir + "/mpi.log";
  const std::string cmd = "mpirun --oversubscribe --allow-run-as-root -np 2 '" + std::string(AREABENCH_CLI) + "' run '" +
                          suite + "' --db '" + two + "' --distribute truths --no-progress-bar > '" + log + "' 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << test::read_file(log);
  const auto a = figures(one), b = figures(two);
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(a.begin()->first, b.begin()->first);
  EXPECT_EQ(a.begin()->second, b.begin()->second);
  EXPECT_NE(a.begin()->second.find(figure + " = "), std::string::npos) << a.begin()->second;
  EXPECT_EQ(a.begin()->second.find("error\n"), std::string::npos) << a.begin()->second;
  // The split happened: rank 0 computed some but not all of the Monte-Carlo jobs.
  const std::string out = test::read_file(log);
  const auto at = out.find("Monte-Carlo loops over 2 ranks, rank 0 computed ");
  ASSERT_NE(at, std::string::npos) << out;
  long long mine = 0, total = 0;
  ASSERT_EQ(std::sscanf(out.c_str() + at, "Monte-Carlo loops over 2 ranks, rank 0 computed %lld of %lld", &mine, &total), 2)
      << out;
  EXPECT_GT(mine, 0) << out;
  EXPECT_LT(mine, total) << out;
#endif
}

// A finite time limit: every budget check is an exchange of the lockstep clock (SolveContext).
TEST(MpiStudy, YoyoMonteCarloTwoRanksBitIdentical) {
  expect_two_ranks_identical("yoyo", "mb06-b5.json", "yoyo_params:evaluator=mc,truths=3,realizations=3,threads=1",
                             "lattice", "yoyo_mc.posterior", {{"evaluations", 6}, {"time_s", 600}});
}

TEST(MpiStudy, RoutingTrainingAndTestTwoRanksBitIdentical) {
  expect_two_ranks_identical("routing", "thermocline-regimes.json", "adaptive_routing:test_truths=5,realizations=3,threads=1",
                             "kernel_q:T_train=7", "routing_mc_tl.policy");
}

// replan: the receding-horizon decisions on the test truths (plan_choices) are split too.
TEST(MpiStudy, RoutingPlanningTwoRanksBitIdentical) {
  expect_two_ranks_identical("replan", "thermocline-regimes.json", "adaptive_routing:test_truths=2,realizations=3,threads=1",
                             "replan", "routing_mc_tl.policy");
}

// evaluate and solve under mpirun (cli McRanks): the same stdout, byte for byte, as one process.
TEST(MpiStudy, EvaluateAndSolveTwoRanksPrintTheSameJson) {
#if !AREABENCH_TEST_WITH_MPI
  GTEST_SKIP() << "this build has no MPI back end (configured with -DAREABENCH_WITH_MPI=OFF): nothing to distribute";
#else
  const std::string dir = test::temp_dir("mpi-evaluate");
  const std::string inst = "'" + test::instance_path("mb06-b5.json") + "'";
  const std::string problem = "yoyo_params:evaluator=mc,truths=3,realizations=3,threads=1";
  for (const std::string& args : {"evaluate " + inst + " --problem " + problem + " --params p=20,gamma=0.5 --json",
                                  "solve " + inst + " --problem " + problem + " --solver lattice --max-evals 3 --json"}) {
    const auto one = test::cli(args + " 2> /dev/null");
    ASSERT_EQ(one.code, 0) << args << "\n" << one.output;
    const std::string out = dir + "/two.json", err = dir + "/two.err";
    const std::string cmd = "mpirun --oversubscribe --allow-run-as-root -np 2 '" + std::string(AREABENCH_CLI) + "' " + args +
                            " > '" + out + "' 2> '" + err + "'";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << args << "\n" << test::read_file(err);
    nlohmann::json a = without_times(nlohmann::json::parse(one.output)), b = without_times(nlohmann::json::parse(test::read_file(out)));
    EXPECT_EQ(a.dump(), b.dump()) << args;
    EXPECT_NE(a.dump().find("yoyo_mc.posterior"), std::string::npos) << a.dump();
    const std::string log = test::read_file(err);
    long long mine = 0, total = 0;
    const auto at = log.find("Monte-Carlo loops over 2 ranks, rank 0 computed ");
    ASSERT_NE(at, std::string::npos) << log;
    ASSERT_EQ(std::sscanf(log.c_str() + at, "Monte-Carlo loops over 2 ranks, rank 0 computed %lld of %lld", &mine, &total), 2);
    EXPECT_GT(mine, 0);
    EXPECT_LT(mine, total);
  }
#endif
}

TEST(MpiStudy, McTlTwoRanksBitIdentical) {
  expect_two_ranks_identical("mctl", "small.json", "linear_tl_path:mc=true,mc_truths=3,mc_realizations=5,mc_threads=1",
                             "greedy", "mc_tl.posterior");
}

}  // namespace
}  // namespace areabench::runner
