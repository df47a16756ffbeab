#include "areabench/sim/relinearize.hpp"

#include <stdexcept>
#include <string>
#include <variant>

#include "areabench/limits.hpp"

namespace areabench::sim {

Relinearized relinearize(const tl::LinearTlObjective& lin, const Eigen::VectorXd& c_svp, tl::JacobianOptions opt) {
  const oa::OaModel& M = lin.model();
  if (c_svp.size() != M.size())
    throw std::invalid_argument("relinearize: " + std::to_string(c_svp.size()) + " SVP values: expected " +
                                std::to_string(M.size()) + " (the model's active SVP points)");
  tl::PeSetup setup = lin.setup();
  auto* g = std::get_if<pe::SoundSpeedGrid>(&setup.problem.environment.water_field);
  if (g == nullptr) throw std::logic_error("relinearize: the PE set-up has no SVP-grid water field");
  for (int i = 0; i < M.size(); ++i) g->c_mps[static_cast<std::size_t>(M.svp_grid_index(i))] = c_svp[i];
  opt.use_cache = false;
  check_memory(lin.instance().file, "acoustics.tl_grid",
               "the TL Jacobian of a relinearisation (dense A, with the tangent march's states)",
               tl::dense_memory_bytes(setup, M));
  Relinearized r;
  r.jacobian = tl::compute_jacobian(lin.instance(), setup, M, opt);
  r.B = setup.grid.weights.cwiseSqrt().asDiagonal() * r.jacobian.A;
  const Eigen::MatrixXd C = tl::prior_covariance(M);
  r.prior_total = (r.B * C).cwiseProduct(r.B).sum();
  r.unresolved_total = lin.instance().svp.unresolved_variance * r.B.squaredNorm();
  return r;
}

double reduction(const Relinearized& r, const oa::OaModel& model, const oa::DataSet& d) {
  return model.trace_reduction(d, Eigen::VectorXd(), r.B);
}

}  // namespace areabench::sim
