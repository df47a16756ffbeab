// TL re-linearised at another background (tl::RelinearisedTl, issue 10's optional terminal cost):
// at c̄ it is the linear_tl posterior total bit for bit; at another background its A is the
// derivative of the PE there (central differences at that background), the key of such an A
// differs from c̄'s, and the total equals the dense trace formula.
#include <gtest/gtest.h>

#include <cmath>

#include "areabench/graph.hpp"
#include "areabench/oa/oa.hpp"
#include "areabench/tl/linear_tl.hpp"
#include "helpers.hpp"

namespace areabench::tl {
namespace {

double value_of(const std::vector<ObjectiveValue>& v, const std::string& name) {
  for (const auto& o : v)
    if (o.name == name) return o.value;
  ADD_FAILURE() << "no " << name;
  return std::nan("");
}

// A smooth perturbation of the SVP points: +2 m/s at the surface falling to 0 at 60 m, m/s.
Eigen::VectorXd warm_layer(const oa::OaModel& M) {
  Eigen::VectorXd c = M.prior_mean();
  for (int i = 0; i < M.size(); ++i) c[i] += 2.0 * std::max(0.0, 1.0 - M.svp_depth(i) / 60.0);
  return c;
}

TEST(RelinearisedTl, AtThePrincipalEstimateEqualsLinearTlPosteriorTotalExactly) {
  for (const char* name : {"fig7-10.json", "small.json"}) {
    SCOPED_TRACE(name);
    const Instance inst = test::bundled(name);
    JacobianOptions jo;
    jo.use_cache = false;
    const LinearTlObjective lin(inst, jo);
    const RelinearisedTl rel(inst, jo);
    const std::vector<double> z = test::zigzag(inst);
    const oa::DataSet d = oa::project_path(inst, rel.model().grid(), z);
    ASSERT_FALSE(d.empty());
    const RelinearisedTl::Result r = rel.posterior_total(d, rel.model().prior_mean());
    EXPECT_EQ(r.value, value_of(lin.data_details(d), "linear_tl.posterior_total"));
    EXPECT_EQ(r.prior_total, lin.prior_total());
    EXPECT_EQ(r.unresolved_total, lin.unresolved_total());
    EXPECT_EQ(r.reduction, lin.reduction(d));
    EXPECT_GT(r.reduction, 0.0);
    EXPECT_LT(r.value, r.prior_total + r.unresolved_total);
    // The unchanged background is the same PE set-up, hence the same cache key as c̄'s A.
    EXPECT_EQ(rel.setup_at(rel.model().prior_mean()).describe(), lin.setup().describe());
    // No data: the prior total plus the unresolved part.
    EXPECT_EQ(rel.posterior_total({}, rel.model().prior_mean()).value, lin.prior_total() + lin.unresolved_total());
  }
}

TEST(RelinearisedTl, AnotherBackgroundIsTheDerivativeThereWithItsOwnKey) {
  const Instance inst = test::bundled("fig7-10.json");
  JacobianOptions jo;
  jo.use_cache = false;
  const RelinearisedTl rel(inst, jo);
  const oa::OaModel& M = rel.model();
  const Eigen::VectorXd c = warm_layer(M);
  const PeSetup s = rel.setup_at(c);
  EXPECT_NE(jacobian_key(inst, s, jo), jacobian_key(inst, rel.setup(), jo));
  const Jacobian A0 = rel.jacobian_at(M.prior_mean()), A1 = rel.jacobian_at(c);
  // The warm layer moves TLr and its derivative.
  EXPECT_GT((A1.A - A0.A).norm(), 1e-3 * A0.A.norm());
  EXPECT_GT((A1.value0_db - A0.value0_db).cwiseAbs().maxCoeff(), 1e-3);
  // Central differences of the PE at the new background, h = 1e-3 m/s (method fd starts from the
  // set-up's water field).
  JacobianOptions fd = jo;
  fd.method = Method::CentralDifference;
  const Jacobian F = compute_jacobian(inst, s, M, fd);
  EXPECT_LE((A1.A - F.A).norm(), 1e-4 * F.A.norm());
  EXPECT_GT((A0.A - F.A).norm(), 10 * (A1.A - F.A).norm());
  // The total is the dense formula tr(W A (Λ(-) - UR + Λc2 I) Aᵀ) with that A.
  const oa::DataSet d = oa::project_path(inst, M.grid(), test::zigzag(inst));
  Eigen::MatrixXd P = prior_covariance(M) - M.ur(d);
  P.diagonal().array() += inst.svp.unresolved_variance;
  const double dense = (rel.setup().grid.weights.asDiagonal() * A1.A * P * A1.A.transpose()).trace();
  const RelinearisedTl::Result r = rel.posterior_total(d, c);
  EXPECT_NEAR(r.value, dense, 1e-9 * dense);
  EXPECT_GT(r.jacobian_s, 0.0);
  EXPECT_THROW(rel.posterior_total(d, Eigen::VectorXd::Zero(3)), std::invalid_argument);
}

}  // namespace
}  // namespace areabench::tl
