#include "areabench/tl/linear_tl.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "areabench/limits.hpp"
#include "areabench/registry.hpp"
#include "areabench/oa/correlation.hpp"

namespace areabench::tl {

Eigen::MatrixXd prior_covariance(const oa::OaModel& M) {
  const Instance& inst = M.instance();
  const double Lr = inst.svp.Lr_m, Lz = inst.svp.Lz_m;
  const int n = M.size();
  Eigen::MatrixXd C(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      C(i, j) = M.sigma()[i] * M.sigma()[j] *
                oa::prior_correlation(M.svp_range(i) - M.svp_range(j), M.svp_depth(i) - M.svp_depth(j), Lr, Lz);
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
  JacobianOptions o = opt;
  o.store = resolve_store(setup_, *model_, opt);
  // The store this objective builds must fit (the instance check took the smaller of the two).
  const bool gram = o.store == Store::Gram;
  check_memory(inst_->file, "acoustics.tl_grid",
               std::string("the TL Jacobian of linear_tl (") + (gram ? "store=gram: AᵀWA, n x n" : "store=dense: A, q x n") +
                   ", " + std::to_string(setup_.grid.size()) + " TL points x " + std::to_string(model_->size()) +
                   " SVP points, with the tangent march's states)",
               gram ? gram_memory_bytes(setup_, *model_, o.field) : dense_memory_bytes(setup_, *model_));
  J_ = tl::jacobian(*inst_, setup_, *model_, o);
  // Every use below needs only BᵀB = AᵀWA: F (n x n) serves as B where A is not kept.
  B_ = J_->gram ? J_->F : Eigen::MatrixXd(setup_.grid.weights.cwiseSqrt().asDiagonal() * J_->A);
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
      // Λc2 tr(W A Aᵀ): the unresolved part; posterior = prior − reduction + this.
      {"linear_tl.unresolved_total", unresolved_total_, unit_},
      {"linear_tl.posterior_total", prior_total_ - red + unresolved_total_, unit_},
      {"linear_tl.reduction_percent", prior_total_ > 0 ? 100.0 * red / prior_total_ : 0.0, "%"},
  };
}

std::vector<ObjectiveValue> LinearTlObjective::details(const Solution& s) const {
  const double red = reduction(s.depths_m);
  return {
      {"linear_tl.reduction", red, unit_},
      {"linear_tl.prior_total", prior_total_, unit_},
      // Λc2 tr(W A Aᵀ): the unresolved part; posterior = prior − reduction + this.
      {"linear_tl.unresolved_total", unresolved_total_, unit_},
      {"linear_tl.posterior_total", prior_total_ - red + unresolved_total_, unit_},
      {"linear_tl.reduction_percent", prior_total_ > 0 ? 100.0 * red / prior_total_ : 0.0, "%"},
  };
}

std::unique_ptr<IncrementalPathEvaluator> LinearTlObjective::incremental() {
  return std::make_unique<oa::OaPathEvaluator>(*this, *model_, Eigen::VectorXd(), B_);
}

void LinearTlObjective::require_rows(const char* what) const {
  if (J_->gram)
    throw std::invalid_argument(std::string("linear_tl: ") + what +
                                " needs the rows of A, and this objective keeps only AᵀWA (store=gram); use store=dense");
}

Eigen::VectorXd LinearTlObjective::prior_variance_map() const {
  require_rows("the prior variance map per TL point");
  return (J_->A * prior_cov_).cwiseProduct(J_->A).rowwise().sum();
}

Eigen::VectorXd LinearTlObjective::posterior_variance_map(const std::vector<double>& depths_m) const {
  return posterior_variance_map(oa::project_path(*inst_, model_->grid(), depths_m));
}

Eigen::VectorXd LinearTlObjective::posterior_variance_map(const oa::DataSet& d) const {
  require_rows("the posterior variance map per TL point");
  Eigen::MatrixXd post = prior_cov_ - model_->ur(d);
  post.diagonal().array() += inst_->svp.unresolved_variance;
  return (J_->A * post).cwiseProduct(J_->A).rowwise().sum();
}

RelinearisedTl::RelinearisedTl(const Instance& inst, JacobianOptions opt)
    : inst_(std::make_shared<const Instance>(inst)),
      model_(std::make_shared<const oa::OaModel>(*inst_)),
      setup_(make_pe_setup(*inst_)),
      opt_(opt) {
  opt_.use_cache = false;
  // Dense A per call (uncached, the same expressions as linear_tl's dense store).
  check_memory(inst_->file, "acoustics.tl_grid",
               "the TL Jacobian of relin_tl (dense A, " + std::to_string(setup_.grid.size()) + " TL points x " +
                   std::to_string(model_->size()) + " SVP points, with the tangent march's states)",
               dense_memory_bytes(setup_, *model_));
  prior_cov_ = prior_covariance(*model_);
}

PeSetup RelinearisedTl::setup_at(const Eigen::VectorXd& c_svp) const {
  if (c_svp.size() != model_->size())
    throw std::invalid_argument("relinearised TL: " + std::to_string(c_svp.size()) + " sound speeds for " +
                                std::to_string(model_->size()) + " SVP points: expected one per SVP point");
  PeSetup s = setup_;
  auto& g = std::get<pe::SoundSpeedGrid>(s.problem.environment.water_field);
  for (int i = 0; i < model_->size(); ++i) g.c_mps[model_->svp_grid_index(i)] = c_svp[i];
  return s;
}

Jacobian RelinearisedTl::jacobian_at(const Eigen::VectorXd& c_svp) const {
  return compute_jacobian(*inst_, setup_at(c_svp), *model_, opt_);
}

RelinearisedTl::Result RelinearisedTl::posterior_total(const oa::DataSet& d, const Eigen::VectorXd& c_svp) const {
  const auto t0 = std::chrono::steady_clock::now();
  const Jacobian J = jacobian_at(c_svp);
  // As LinearTlObjective: B = W^½ A, prior (B Λc(-)) ∘ B summed, reduction ||L⁻¹ G Bᵀ||², Λc2 ||B||².
  const Eigen::MatrixXd B = setup_.grid.weights.cwiseSqrt().asDiagonal() * J.A;
  Result r;
  r.prior_total = (B * prior_cov_).cwiseProduct(B).sum();
  r.unresolved_total = inst_->svp.unresolved_variance * B.squaredNorm();
  r.reduction = model_->trace_reduction(d, Eigen::VectorXd(), B);
  r.value = r.prior_total - r.reduction + r.unresolved_total;
  r.jacobian_s = J.seconds;
  r.total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

const ParamSet<JacobianOptions>& jacobian_params() {
  static const ParamSet<JacobianOptions> ps = [] {
    ParamSet<JacobianOptions> s("linear_tl");
    s.add_enum("field", &JacobianOptions::field, {{"tlr", Field::Tlr}, {"tl", Field::Tl}},
               "tlr (range-averaged TL, Eq. 5.22) or tl");
    s.add_enum("method", &JacobianOptions::method, {{"tangent", Method::Tangent}, {"fd", Method::CentralDifference}},
               "A by tangent (forward-mode PE) or fd (central differences, Eq. 5.30)");
    s.add("step", &JacobianOptions::step_m_s, "finite-difference step h, m/s (method=fd)").above(0).max(100);
    s.add("sigma_step", &JacobianOptions::sigma_step, "finite differences with h_j = sigma_j as in the thesis (a secant)");
    s.add("cache", &JacobianOptions::use_cache, "reuse A from memory / disk ($AREABENCH_CACHE_DIR, $XDG_CACHE_HOME/areabench or ~/.cache/areabench)");
    s.add_enum("store", &JacobianOptions::store, {{"auto", Store::Auto}, {"dense", Store::Dense}, {"gram", Store::Gram}},
               "keep A (dense, q x n) or only its n x n Gram factor (gram: A^T W A streamed from the tangent march; same "
               "objective values, no per-TL-point maps); auto = dense where it fits AREABENCH_MAX_MEMORY_MB");
    return s;
  }();
  return ps;
}

std::vector<ParamSpec> jacobian_param_specs() { return jacobian_params().specs(); }
JacobianOptions jacobian_options(const Params& p) { return jacobian_params().read(p); }

namespace {
// linear_tl applies where its Jacobian fits the memory limit in one of its stores (so `evaluate`
// and the suites skip it on a section too long for it); a set-up that fails is left to the
// constructor and check_pe_setup, which say why.
bool jacobian_fits(const Instance& inst) {
  try {
    const PeSetup s = make_pe_setup(inst);
    const oa::OaModel M(inst);
    const double b = std::min(dense_memory_bytes(s, M), gram_memory_bytes(s, M, Field::Tlr));
    return b <= limits().max_memory_mb * 1024.0 * 1024.0;
  } catch (const std::exception&) {
    return true;
  }
}
}  // namespace

ObjectiveInfo linear_tl_info() {
  return {"linear_tl", "dB^2*m^2",
          "linearised TLr variance reduction tr(W_TL A UR A^T) (Eq. 5.29, 5.44); A = dTLr/dc by tangent-linear PE",
          jacobian_param_specs(),
          [](const Instance& inst) { return has_acoustics(inst) && jacobian_fits(inst); },
          [](const Instance& inst, const Params& p) -> std::unique_ptr<Objective> {
            return std::make_unique<LinearTlObjective>(inst, jacobian_options(p));
          },
          check_pe_setup};
}

}  // namespace areabench::tl
