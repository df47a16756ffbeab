// The Gram store of the TL Jacobian (issue 25 item 2): the tangent march's streamed rows are the
// rows of the dense march bit for bit, gram_factor reproduces AᵀWA, and linear_tl with store=gram
// equals store=dense (reduction, incremental, prior, unresolved, posterior) to 1e-9 relative.
#include <gtest/gtest.h>

#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "areabench/bench/long_section.hpp"
#include "areabench/errors.hpp"
#include "areabench/graph.hpp"
#include "areabench/pe/tangent.hpp"
#include "areabench/runner/generate.hpp"
#include "areabench/tl/linear_tl.hpp"
#include "helpers.hpp"

namespace areabench::tl {
namespace {

struct Recorder final : pe::TangentRowSink {
  Eigen::MatrixXd D, V;
  std::vector<int> order;
  int nd = 0;
  void on_range(int q, const Eigen::Ref<const Eigen::VectorXd>& v, const Eigen::Ref<const Eigen::MatrixXd>& d) override {
    order.push_back(q);
    V.col(q) = v;
    for (int i = 0; i < nd; ++i) D.row(i + nd * q) = d.row(i);
  }
};

TEST(TlGram, StreamedRowsAreTheDenseMarchBitForBit) {
  for (const char* name : {"small.json", "fig7-10.json"}) {
    SCOPED_TRACE(name);
    const Instance inst = test::bundled(name);
    const PeSetup s = make_pe_setup(inst);
    for (double alpha : {s.request.range_average_alpha, 0.0}) {
      pe::OutputRequest req = s.request;
      req.range_average_alpha = alpha;
      const pe::TlJacobian dense = pe::tl_jacobian(s.problem, req, {});
      Recorder r;
      r.nd = static_cast<int>(req.receiver_depths_m.size());
      const int nq = static_cast<int>(req.receiver_ranges_m.size());
      r.D.setConstant(dense.d_value_dc.rows(), dense.d_value_dc.cols(), -1.0);
      r.V.setConstant(r.nd, nq, -1.0);
      pe::TangentOptions o;
      o.sink = &r;
      o.threads = 2;
      const pe::TlJacobian streamed = pe::tl_jacobian(s.problem, req, o);
      EXPECT_EQ(streamed.d_value_dc.size(), 0);
      ASSERT_EQ(static_cast<int>(r.order.size()), nq);  // every range once
      std::vector<int> sorted = r.order;
      std::sort(sorted.begin(), sorted.end());
      for (int q = 0; q < nq; ++q) EXPECT_EQ(sorted[q], q);
      EXPECT_EQ((r.D - dense.d_value_dc).cwiseAbs().maxCoeff(), 0.0);
      EXPECT_EQ((r.V - dense.value_db).cwiseAbs().maxCoeff(), 0.0);
      EXPECT_EQ((streamed.value_db - dense.value_db).cwiseAbs().maxCoeff(), 0.0);
      EXPECT_GT(dense.d_value_dc.norm(), 0.1);  // TL does depend on c
    }
  }
}

TEST(TlGram, FactorReproducesTheGramMatrix) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> N;
  for (int rank : {40, 25, 1}) {
    SCOPED_TRACE(rank);
    Eigen::MatrixXd B(rank, 40);
    for (int i = 0; i < B.rows(); ++i)
      for (int j = 0; j < B.cols(); ++j) B(i, j) = N(rng);
    B.col(3).setZero();  // a column of A no march step reaches
    B.col(17).setZero();
    const Eigen::MatrixXd M = B.transpose() * B;
    const Eigen::MatrixXd F = gram_factor(M);
    ASSERT_EQ(F.rows(), 40);
    EXPECT_LE((F.transpose() * F - M).norm(), 1e-12 * M.norm());
    EXPECT_EQ(F.col(3).norm(), 0.0);
    EXPECT_EQ(F.col(17).norm(), 0.0);
  }
}

// A random start-end path of the graph (restarts on a dead end).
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

double figure(const std::vector<ObjectiveValue>& v, const std::string& name) {
  for (const auto& x : v)
    if (x.name == name) return x.value;
  ADD_FAILURE() << "no figure " << name;
  return 0;
}

void expect_gram_equals_dense(const Instance& inst, const std::string& what, Field field = Field::Tlr) {
  SCOPED_TRACE(what);
  JacobianOptions o;
  o.use_cache = false;
  o.field = field;
  o.store = Store::Dense;
  LinearTlObjective dense(inst, o);
  o.store = Store::Gram;
  LinearTlObjective gram(inst, o);
  ASSERT_FALSE(dense.gram());
  ASSERT_TRUE(gram.gram());
  EXPECT_EQ(gram.weight_factor().rows(), gram.model().size());
  EXPECT_EQ((gram.jacobian().value0_db - dense.jacobian().value0_db).cwiseAbs().maxCoeff(), 0.0);
  auto rel = [](double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); };
  EXPECT_LE(rel(gram.prior_total(), dense.prior_total()), 1e-9);
  EXPECT_LE(rel(gram.unresolved_total() + 1, dense.unresolved_total() + 1), 1e-9);
  EXPECT_GT(dense.prior_total(), 0.0);
  const PathGraph g(inst);
  std::mt19937_64 rng(3);
  std::vector<std::vector<double>> paths{test::zigzag(inst)};
  for (int k = 0; k < 2; ++k) paths.push_back(random_path(g, rng));
  for (const auto& z : paths) {
    Solution s;
    s.depths_m = z;
    const double vd = dense.evaluate(s), vg = gram.evaluate(s);
    EXPECT_GT(vd, 0.0);
    EXPECT_LE(rel(vg, vd), 1e-9) << vg << " vs " << vd;
    EXPECT_LE(rel(figure(gram.details(s), "linear_tl.posterior_total"), figure(dense.details(s), "linear_tl.posterior_total")),
              1e-9);
    auto inc = gram.incremental();
    const double dr = inst.graph.stage_spacing_m;
    for (size_t k = 0; k + 1 < z.size(); ++k) inc->push(k * dr, z[k], (k + 1) * dr, z[k + 1]);
    EXPECT_LE(rel(inc->value(), vd), 1e-9);
  }
  // Per-TL-point maps need A's rows.
  EXPECT_THROW((void)gram.prior_variance_map(), std::invalid_argument);
  EXPECT_NO_THROW((void)dense.prior_variance_map());
}

TEST(LinearTlGram, EqualsDenseOnBundledInstances) {
  for (const char* name : {"fig7-10.json", "small.json", "mb06-b5.json"})
    expect_gram_equals_dense(test::bundled(name), name);
  expect_gram_equals_dense(test::bundled("small.json"), "small.json, field=tl", Field::Tl);
}

TEST(LinearTlGram, EqualsDenseOnGeneratedSections) {
  expect_gram_equals_dense(parse_instance(runner::generate_instance("shelf", 11, 0), "shelf.json"), "generated shelf");
  // mb06-b5 mirrored to 12 km (bench/common long_section.hpp): q > n, yet M is indefinite by
  // rounding (the shifted Cholesky; a clamped LDLᵀ was 25 % off here at 14 km).
  expect_gram_equals_dense(bench::long_section(12, AREABENCH_INSTANCES), "long section, 12 km");
}

TEST(LinearTlGram, AutoStoresGramWhereDenseDoesNotFit) {
  const Instance inst = test::bundled("small.json");
  const PeSetup s = make_pe_setup(inst);
  const oa::OaModel M(inst);
  const double dense_mb = dense_memory_bytes(s, M) / 1048576.0, gram_mb = gram_memory_bytes(s, M, Field::Tlr) / 1048576.0;
  ASSERT_GT(dense_mb, gram_mb);
  const std::string between = std::to_string(0.5 * (dense_mb + gram_mb));
  ::setenv("AREABENCH_MAX_MEMORY_MB", between.c_str(), 1);
  JacobianOptions o;
  o.use_cache = false;
  EXPECT_EQ(resolve_store(s, M, o), Store::Gram);
  const LinearTlObjective auto_obj(inst, o);
  EXPECT_TRUE(auto_obj.gram());
  o.store = Store::Dense;  // asked for, and over the limit: refused naming the field
  try {
    LinearTlObjective d(inst, o);
    ADD_FAILURE() << "dense over the limit was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "acoustics.tl_grid");
    EXPECT_NE(std::string(e.what()).find("store=dense"), std::string::npos) << e.what();
  }
  ::setenv("AREABENCH_MAX_MEMORY_MB", std::to_string(0.5 * gram_mb).c_str(), 1);
  o.store = Store::Auto;
  EXPECT_THROW(LinearTlObjective(inst, o), InputError);
  ::unsetenv("AREABENCH_MAX_MEMORY_MB");
  EXPECT_EQ(resolve_store(s, M, o), Store::Dense);
}

}  // namespace
}  // namespace areabench::tl
