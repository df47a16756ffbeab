#include "areabench/tl/linear_tl.hpp"

#include <cmath>

#include "areabench/registry.hpp"

namespace areabench::tl {

Eigen::MatrixXd prior_covariance(const oa::OaModel& M) {
  const Instance& inst = M.instance();
  const double Lr = inst.svp.Lr_m, Lz = inst.svp.Lz_m;
  const int n = M.size();
  Eigen::MatrixXd C(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double dr = (M.svp_range(i) - M.svp_range(j)) / Lr, dz = (M.svp_depth(i) - M.svp_depth(j)) / Lz;
      C(i, j) = M.sigma()[i] * M.sigma()[j] * std::exp(-0.5 * (dr * dr + dz * dz));
    }
  return C;
}

std::string tl_variance_unit(const Instance& inst) {
  return inst.acoustics.tl_weights == "uniform" ? "dB^2" : "dB^2*m^2";
}

LinearTlObjective::LinearTlObjective(const Instance& inst, const JacobianOptions& opt)
    : inst_(std::make_shared<const Instance>(inst)),
      model_(std::make_shared<const oa::OaModel>(*inst_)),
      setup_(make_pe_setup(*inst_)),
      unit_(tl_variance_unit(inst)) {
  J_ = tl::jacobian(*inst_, setup_, *model_, opt);
  B_ = setup_.grid.weights.cwiseSqrt().asDiagonal() * J_->A;
  prior_cov_ = prior_covariance(*model_);
  prior_total_ = (B_ * prior_cov_).cwiseProduct(B_).sum();
  unresolved_total_ = inst_->svp.unresolved_variance * B_.squaredNorm();
}

double LinearTlObjective::reduction(const std::vector<double>& depths_m) const {
  thread_local oa::DataSet d;  // reused: a hot loop of evaluations allocates nothing
  oa::project_path(*inst_, model_->grid(), depths_m, d);
  return model_->trace_reduction(d, Eigen::VectorXd(), B_);
}

double LinearTlObjective::reduction(const oa::DataSet& d) const {
  return *cache_->get(d, [&] { return model_->trace_reduction(d, Eigen::VectorXd(), B_); });
}

std::vector<ObjectiveValue> LinearTlObjective::data_details(const oa::DataSet& d) const {
  const double red = reduction(d);
  return {
      {"linear_tl.reduction", red, unit_},
      {"linear_tl.prior_total", prior_total_, unit_},
      {"linear_tl.posterior_total", prior_total_ - red + unresolved_total_, unit_},
      {"linear_tl.reduction_percent", prior_total_ > 0 ? 100.0 * red / prior_total_ : 0.0, "%"},
  };
}

std::vector<ObjectiveValue> LinearTlObjective::details(const Solution& s) const {
  const double red = reduction(s.depths_m);
  return {
      {"linear_tl.reduction", red, unit_},
      {"linear_tl.prior_total", prior_total_, unit_},
      {"linear_tl.posterior_total", prior_total_ - red + unresolved_total_, unit_},
      {"linear_tl.reduction_percent", prior_total_ > 0 ? 100.0 * red / prior_total_ : 0.0, "%"},
  };
}

std::unique_ptr<IncrementalPathEvaluator> LinearTlObjective::incremental() {
  return std::make_unique<oa::OaPathEvaluator>(*this, *model_, Eigen::VectorXd(), B_);
}

Eigen::VectorXd LinearTlObjective::prior_variance_map() const {
  return (J_->A * prior_cov_).cwiseProduct(J_->A).rowwise().sum();
}

Eigen::VectorXd LinearTlObjective::posterior_variance_map(const std::vector<double>& depths_m) const {
  return posterior_variance_map(oa::project_path(*inst_, model_->grid(), depths_m));
}

Eigen::VectorXd LinearTlObjective::posterior_variance_map(const oa::DataSet& d) const {
  Eigen::MatrixXd post = prior_cov_ - model_->ur(d);
  post.diagonal().array() += inst_->svp.unresolved_variance;
  return (J_->A * post).cwiseProduct(J_->A).rowwise().sum();
}

std::vector<ParamSpec> jacobian_param_specs() {
  return {
      {"field", ParamType::String, "tlr", "tlr (range-averaged TL, Eq. 5.22) or tl"},
      {"method", ParamType::String, "tangent", "A by tangent (forward-mode PE) or fd (central differences, Eq. 5.30)"},
      {"step", ParamType::Real, "0.001", "finite-difference step h, m/s (method=fd)"},
      {"sigma_step", ParamType::Bool, "false", "finite differences with h_j = sigma_j as in the thesis (a secant)"},
      {"cache", ParamType::Bool, "true", "reuse A from memory / disk ($AREABENCH_CACHE_DIR, $XDG_CACHE_HOME/areabench or ~/.cache/areabench)"},
  };
}

JacobianOptions jacobian_options(const Params& p) {
  JacobianOptions o;
  o.field = parse_field(p.get_string("field"));
  o.method = parse_method(p.get_string("method"));
  o.step_m_s = p.get_real("step");
  o.sigma_step = p.get_bool("sigma_step");
  o.use_cache = p.get_bool("cache");
  if (o.method == Method::CentralDifference && !o.sigma_step && !(o.step_m_s > 0))
    throw std::invalid_argument("linear_tl: step = " + p.get_string("step") + ": expected a step > 0 m/s");
  return o;
}

ObjectiveInfo linear_tl_info() {
  return {"linear_tl", "dB^2*m^2",
          "linearised TLr variance reduction tr(W_TL A UR A^T) (Eq. 5.29, 5.44); A = dTLr/dc by tangent-linear PE",
          jacobian_param_specs(),
          [](const Instance& inst) { return has_acoustics(inst); },
          [](const Instance& inst, const Params& p) -> std::unique_ptr<Objective> {
            return std::make_unique<LinearTlObjective>(inst, jacobian_options(p));
          }};
}

}  // namespace areabench::tl
