// The banded OA (objectives/oa/src/banded_oa.cpp) against the dense reference: the objective and
// diag(UR) to 1e-9 relative on every bundled instance (and the real length family up to 100 km),
// on generated instances and on long (mirrored) sections where the dense path fits; the stated error bound holds at loose
// tolerances; the band is narrower than the data on a long section.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "areabench/bench/long_section.hpp"
#include "areabench/errors.hpp"
#include "areabench/graph.hpp"
#include "areabench/limits.hpp"
#include "areabench/oa/oa.hpp"
#include "areabench/runner/generate.hpp"
#include "areabench/solvers/baselines.hpp"

namespace areabench::oa {
namespace {

// A random start-end path of the graph (random successor at each stage; restarts on a dead end).
std::vector<double> random_path(const PathGraph& g, std::mt19937_64& rng) {
  for (;;) {
    std::vector<int> nodes{g.start()};
    while (nodes.back() != g.end()) {
      const auto& s = g.successors(nodes.back());
      if (s.empty()) break;
      nodes.push_back(s[std::uniform_int_distribution<size_t>(0, s.size() - 1)(rng)]);
    }
    if (nodes.back() == g.end()) {
      nodes.pop_back();
      return g.depths_of(nodes);
    }
  }
}

// mb06-b5 mirrored about every multiple of 10 km out to `stages` km (bench/common long_section.hpp).
Instance long_section(int stages) { return bench::long_section(stages, AREABENCH_INSTANCES); }

// Banded vs dense on the yoyo path and `random` random paths: objective and diag(UR).
void expect_banded_equals_dense(const Instance& inst, int random, const std::string& what) {
  OaModel banded(inst), dense(inst);
  banded.set_options({OaMethod::Banded, 1e-10});
  dense.set_options({OaMethod::Dense, 1e-10});
  const PathGraph g(inst);
  std::vector<std::vector<double>> paths{solvers::yoyo_path(g)};
  std::mt19937_64 rng(7);
  for (int k = 0; k < random; ++k) paths.push_back(random_path(g, rng));
  const Eigen::VectorXd b = banded.weights().cwiseSqrt();
  for (size_t p = 0; p < paths.size(); ++p) {
    const DataSet d = project_path(inst, banded.grid(), paths[p]);
    BandedOaStats st;
    const double fb = banded.banded_reduction(d, b, nullptr, &st);
    const double fd = dense.trace_reduction(d, b, Eigen::MatrixXd());
    ASSERT_GT(fd, 0) << what;
    EXPECT_LE(std::abs(fb - fd), 1e-9 * fd) << what << " path " << p << ": banded " << fb << " dense " << fd;
    EXPECT_LE(st.error_bound, 1e-9) << what;
    EXPECT_DOUBLE_EQ(banded.trace_reduction(d, b, Eigen::MatrixXd()), fb);  // the default is banded
    const Eigen::VectorXd ub = banded.ur_diagonal(d), ud = dense.ur_diagonal(d);
    EXPECT_LE((ub - ud).cwiseAbs().maxCoeff(), 1e-9 * ud.cwiseAbs().maxCoeff()) << what << " path " << p;
  }
}

TEST(BandedOa, EqualsDenseOnEveryBundledInstance) {
  int seen = 0;
  for (const auto& e : std::filesystem::directory_iterator(AREABENCH_INSTANCES)) {
    if (e.path().extension() != ".json" || e.path().filename() == "instance.schema.json") continue;
    const Instance inst = load_instance(e.path().string());
    expect_banded_equals_dense(inst, 3, e.path().filename().string());
    ++seen;
  }
  EXPECT_GE(seen, 7);
}

// The bundled real length family (instances/families, North Sea): every member where the dense
// path is cheap (10-100 km, seconds).
TEST(BandedOa, EqualsDenseOnTheBundledLengthFamily) {
  for (const char* name : {"northsea-10", "northsea-25", "northsea-50", "northsea-100"})
    expect_banded_equals_dense(load_instance(std::string(AREABENCH_INSTANCES) + "/families/" + name + ".json"), 1, name);
}

TEST(BandedOa, EqualsDenseOnGeneratedInstances) {
  int k = 0;
  for (const char* fam : {"shelf", "flat", "corr-5", "noise-1", "thermo-1", "bathy-seamount"}) {
    const Instance inst = parse_instance(runner::generate_instance(fam, 11, k++), std::string(fam) + ".json");
    expect_banded_equals_dense(inst, 2, fam);
  }
}

// Long sections: the dense path still fits at 30 km; the band is then a fraction of the data.
TEST(BandedOa, EqualsDenseOnLongSectionsAndIsBanded) {
  for (int km : {20, 30}) expect_banded_equals_dense(long_section(km), 1, std::to_string(km) + " km");
  const Instance inst = long_section(30);
  OaModel M(inst);
  const DataSet d = project_path(inst, M.grid(), solvers::yoyo_path(PathGraph(inst)));
  BandedOaStats st;
  M.banded_reduction(d, M.weights().cwiseSqrt(), nullptr, &st);
  EXPECT_LT(st.band_rows, static_cast<int>(d.size()) / 2) << "m = " << d.size();
  EXPECT_LT(st.rows_solved, static_cast<long long>(d.size()) * st.columns / 3);
  EXPECT_GT(st.range_cut_m, 6 * inst.svp.Lr_m);  // rho_cut below exp(-18)
}

// The stated bound holds where it bites: at loose tolerances the truncation is visible and the
// difference from the dense path stays within BandedOaStats::error_bound.
TEST(BandedOa, StatedErrorBoundHoldsAtLooseTolerances) {
  const Instance inst = long_section(20);
  OaModel dense(inst);
  dense.set_options({OaMethod::Dense, 1e-10});
  const PathGraph g(inst);
  std::mt19937_64 rng(3);
  const Eigen::VectorXd b = dense.weights().cwiseSqrt();
  double cut_loose = 0, cut_tight = 0;
  for (double tol : {1e-3, 1e-5, 1e-7, 1e-10}) {
    OaModel M(inst);
    M.set_options({OaMethod::Banded, tol});
    for (int p = 0; p < 3; ++p) {
      const DataSet d = project_path(inst, M.grid(), random_path(g, rng));
      BandedOaStats st;
      const double fb = M.banded_reduction(d, b, nullptr, &st);
      const double fd = dense.trace_reduction(d, b, Eigen::MatrixXd());
      EXPECT_LE(std::abs(fb - fd) / fd, st.error_bound + 1e-12) << "tol " << tol;
      EXPECT_LE(st.error_bound, tol * 1.0000001) << "tol " << tol;
      (tol == 1e-3 ? cut_loose : cut_tight) = st.range_cut_m;
    }
  }
  EXPECT_LT(cut_loose, cut_tight);  // the cut follows the tolerance
}

// Edge cases: one datum (closed form through the banded path) and an empty data set.
TEST(BandedOa, OneDatumAndEmpty) {
  const Instance inst = load_instance(std::string(AREABENCH_INSTANCES) + "/small.json");
  OaModel M(inst), D(inst);
  D.set_options({OaMethod::Dense, 1e-10});
  EXPECT_EQ(M.banded_reduction({}, M.weights(), nullptr), 0.0);
  const DataSet one{{M.grid().node(3, 4), 5.0}};
  const double fb = M.trace_reduction(one, M.weights().cwiseSqrt(), Eigen::MatrixXd());
  const double fd = D.trace_reduction(one, M.weights().cwiseSqrt(), Eigen::MatrixXd());
  EXPECT_NEAR(fb, fd, 1e-12 * fd);
}

TEST(BandedOa, EnvironmentIsParsedStrictly) {
  ::setenv("AREABENCH_OA", "sparse", 1);
  EXPECT_THROW(check_environment(), InputError);
  ::setenv("AREABENCH_OA", "dense", 1);
  EXPECT_NO_THROW(check_environment());
  EXPECT_EQ(oa_options_from_environment().method, OaMethod::Dense);
  ::unsetenv("AREABENCH_OA");
  ::setenv("AREABENCH_OA_TOL", "0x1p-20", 1);
  EXPECT_THROW(check_environment(), InputError);
  ::setenv("AREABENCH_OA_TOL", "0.5", 1);
  EXPECT_THROW(check_environment(), InputError);
  ::setenv("AREABENCH_OA_TOL", "1e-8", 1);
  EXPECT_NO_THROW(check_environment());
  EXPECT_EQ(oa_options_from_environment().tol, 1e-8);
  ::unsetenv("AREABENCH_OA_TOL");
  EXPECT_EQ(oa_options_from_environment().method, OaMethod::Banded);
}

// The instance parser's OA memory estimate (field oa_grid, the refusal import netcdf reports)
// follows the method: the refusal names the method whose estimate it states.
TEST(BandedOa, MemoryEstimateFollowsTheMethod) {
  const std::string file = std::string(AREABENCH_INSTANCES) + "/mb06-b5.json";
  auto refusal = [&](const char* method) {
    ::setenv("AREABENCH_MAX_MEMORY_MB", "0.01", 1);
    if (method) ::setenv("AREABENCH_OA", method, 1);
    std::string what;
    try {
      (void)load_instance(file);
    } catch (const InputError& e) {
      what = e.what();
    }
    ::unsetenv("AREABENCH_MAX_MEMORY_MB");
    ::unsetenv("AREABENCH_OA");
    return what;
  };
  const std::string banded = refusal(nullptr), dense = refusal("dense");
  EXPECT_NE(banded.find("objective analysis of one path (banded"), std::string::npos) << banded;
  EXPECT_NE(dense.find("objective analysis of one path (dense"), std::string::npos) << dense;
  EXPECT_NO_THROW((void)load_instance(file));
}

}  // namespace
}  // namespace areabench::oa
