#pragma once
// TL re-linearised at an arbitrary SVP field (optional part of SIM_API.md; adaptive routing's
// alternative terminal cost): A(c) = ∂TLr/∂c at c instead of at the principal estimate c̄
// (Eq. 5.28 about c(+) rather than c̄). Cost: one tangent-linear PE Jacobian, no cache (the field
// differs per truth): about 2.2 s wall on 2 threads on mb06-b5 (365 x 256; objectives/tl/README.md),
// i.e. ~1000x a linear_tl reduction. Use it once per truth at the end of a run, not per decision.
#include <Eigen/Core>

#include "areabench/oa/oa.hpp"
#include "areabench/tl/jacobian.hpp"
#include "areabench/tl/linear_tl.hpp"

namespace areabench::sim {

struct Relinearized {
  tl::Jacobian jacobian;   // A at c (q x n), dB/(m/s); value0_db = TLr (or TL) at c
  Eigen::MatrixXd B;       // W_TL^½ A
  double prior_total = 0;  // tr(W A Λ(-) Aᵀ), dB²·m²
  double unresolved_total = 0;  // Λc2 tr(W A Aᵀ)
};

// c_svp: sound speed at the model's active SVP points (m/s), e.g. OaModel::posterior_mean.
// Field and method of lin's options are not known to lin: pass them in opt (use_cache ignored).
Relinearized relinearize(const tl::LinearTlObjective& lin, const Eigen::VectorXd& c_svp,
                         tl::JacobianOptions opt = {});
// tr(W A(c) UR(d) A(c)ᵀ) for a data set, dB²·m²; posterior total = prior_total - this + unresolved_total.
double reduction(const Relinearized& r, const oa::OaModel& model, const oa::DataSet& d);

}  // namespace areabench::sim
