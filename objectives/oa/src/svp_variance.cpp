#include "areabench/oa/svp_variance.hpp"

#include <cmath>

namespace areabench::oa {

SvpVarianceObjective::SvpVarianceObjective(const Instance& inst)
    : model_(std::make_shared<OaModel>(inst)),
      sqrt_w_(model_->weights().cwiseSqrt()),
      unit_(inst.svp_weights == "uniform" ? "(m/s)^2" : "(m/s)^2*m^2") {}

double SvpVarianceObjective::reduction(const std::vector<double>& depths_m) const {
  thread_local DataSet d;  // reused: a hot loop of evaluations allocates nothing
  project_path(model_->instance(), model_->grid(), depths_m, d);
  return model_->trace_reduction(d, sqrt_w_, Eigen::MatrixXd());
}

double SvpVarianceObjective::reduction(const DataSet& d) const {
  return *cache_->get(d, [&] { return model_->trace_reduction(d, sqrt_w_, Eigen::MatrixXd()); });
}

Eigen::VectorXd SvpVarianceObjective::posterior_sigma(const std::vector<double>& depths_m) const {
  return posterior_sigma(project_path(model_->instance(), model_->grid(), depths_m));
}

std::vector<ObjectiveValue> SvpVarianceObjective::data_details(const DataSet& d) const {
  const double red = reduction(d);
  const double prior = model_->prior_total(), l2 = model_->unresolved_total();
  return {
      {"svp_variance.reduction", red, unit_},
      {"svp_variance.prior_total", prior, unit_},
      // Σ w Λc2: the unresolved variance that OA never removes (Eq. 5.9); posterior = prior − reduction + this.
      {"svp_variance.unresolved_total", l2, unit_},
      {"svp_variance.posterior_total", prior - red + l2, unit_},
      {"svp_variance.reduction_percent", prior > 0 ? 100.0 * red / prior : 0.0, "%"},
  };
}

Eigen::VectorXd SvpVarianceObjective::posterior_sigma(const DataSet& d) const {
  const Eigen::VectorXd ur = model_->ur_diagonal(d);
  const double l2 = model_->instance().svp.unresolved_variance;
  Eigen::VectorXd s(model_->size());
  for (int i = 0; i < s.size(); ++i) s[i] = std::sqrt(std::max(0.0, model_->sigma()[i] * model_->sigma()[i] - ur[i]) + l2);
  return s;
}

std::vector<ObjectiveValue> SvpVarianceObjective::details(const Solution& s) const {
  const double red = reduction(s.depths_m);
  const double prior = model_->prior_total(), l2 = model_->unresolved_total();
  return {
      {"svp_variance.reduction", red, unit_},
      {"svp_variance.prior_total", prior, unit_},
      // Σ w Λc2: the unresolved variance that OA never removes (Eq. 5.9); posterior = prior − reduction + this.
      {"svp_variance.unresolved_total", l2, unit_},
      {"svp_variance.posterior_total", prior - red + l2, unit_},
      {"svp_variance.reduction_percent", prior > 0 ? 100.0 * red / prior : 0.0, "%"},
  };
}

std::unique_ptr<IncrementalPathEvaluator> SvpVarianceObjective::incremental() {
  return std::make_unique<OaPathEvaluator>(*this, *model_, sqrt_w_, Eigen::MatrixXd());
}

OaPathEvaluator::OaPathEvaluator(Objective& owner, const OaModel& model, Eigen::VectorXd b_diag,
                                 Eigen::MatrixXd B_dense)
    : owner_(owner), oa_(model, std::move(b_diag), std::move(B_dense)), max_range_(model.instance().section.max_range_m) {}

double OaPathEvaluator::push(double r0, double z0, double r1, double z1) {
  const bool last = r1 >= max_range_ - 1e-9;  // the final waypoint's sample belongs to the last segment
  owner_.count_segment();
  const double inc = oa_.push(r0, z0, r1, z1, last);
  if (last) owner_.count_evaluation();
  return inc;
}

}  // namespace areabench::oa
