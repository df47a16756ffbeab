#pragma once
// Linearised TL objective (thesis Eq. 5.28, 5.29, 5.44): with TLr ≈ TLr0 + A·Δc the posterior
// TLr covariance is A·Λc(+)·Aᵀ, and the path maximizes the weighted trace of its reduction,
//   tr(W_TL · A · UR · Aᵀ),  UR = Cov(c1,d') Cov(d',d')⁻¹ Cov(c1,d')ᵀ (Eq. 5.19),
// in dB²·m² (W_TL = TL-cell water area) or dB² ("uniform" tl_weights). It reuses the OA code
// with the dense weight factor B = W_TL^½ A (q x n): oa::OaModel::trace_reduction for full
// paths, oa::IncrementalOa for segment-by-segment evaluation, so every path solver works on it.
//
// A is taken at the principal estimate with zero measurement error (thesis Ch. 5.4.4) and is
// built once per (instance, options) through the cache of jacobian.hpp.
// Failure modes: InputError from the PE set-up; NotPositiveDefinite from the OA covariance.
#include <memory>

#include "areabench/objective.hpp"
#include "areabench/oa/dataset_cache.hpp"
#include "areabench/oa/oa.hpp"
#include "areabench/oa/svp_variance.hpp"
#include "areabench/params.hpp"
#include "areabench/tl/jacobian.hpp"

namespace areabench {
struct ObjectiveInfo;
}

namespace areabench::tl {

// Prior covariance Λc(-) = (σσᵀ)∘ρ of C1 at the SVP points of the model (Eq. 5.16), (m/s)².
Eigen::MatrixXd prior_covariance(const oa::OaModel& model);

// Unit of a weighted TL variance: "dB^2*m^2" (cell_area) or "dB^2" (uniform).
std::string tl_variance_unit(const Instance& inst);

class LinearTlObjective : public Objective {
 public:
  LinearTlObjective(const Instance& inst, const JacobianOptions& opt);
  std::string name() const override { return "linear_tl"; }
  std::string unit() const override { return unit_; }
  // reduction (primary), prior total tr(W A Λ(-) Aᵀ), posterior total (prior - reduction +
  // Λc2·tr(W A Aᵀ)), percent reduced.
  std::vector<ObjectiveValue> details(const Solution& s) const override;
  std::unique_ptr<IncrementalPathEvaluator> incremental() override;

  const Instance& instance() const { return *inst_; }
  const oa::OaModel& model() const { return *model_; }
  const PeSetup& setup() const { return setup_; }
  const Jacobian& jacobian() const { return *J_; }
  // W^½ A (store=dense), or F with FᵀF = AᵀWA (store=gram): either gives every figure below.
  const Eigen::MatrixXd& weight_factor() const { return B_; }
  bool gram() const { return J_->gram; }
  double reduction(const std::vector<double>& depths_m) const;
  double prior_total() const { return prior_total_; }
  double unresolved_total() const { return unresolved_total_; }
  // Per TL point: linear prior variance diag(A Λ(-) Aᵀ) and posterior diag(A Λ(+) Aᵀ), dB².
  // They need A's rows: std::invalid_argument when store=gram.
  Eigen::VectorXd prior_variance_map() const;
  Eigen::VectorXd posterior_variance_map(const std::vector<double>& depths_m) const;

  // The same for any OA data set, e.g. of a track (sim::project_track); a path's DataSet gives
  // the path's numbers exactly. A stays at the principal estimate (Eq. 5.29): the value depends on
  // the data positions and counts only, so reduction(d) is cached by d (dataset_cache.hpp).
  double reduction(const oa::DataSet& d) const;
  Eigen::VectorXd posterior_variance_map(const oa::DataSet& d) const;
  // The four figures of details() for a data set (reduction, prior/posterior totals, percent).
  std::vector<ObjectiveValue> data_details(const oa::DataSet& d) const;

 protected:
  double do_evaluate(const Solution& s) override { return reduction(s.depths_m); }

 private:
  void require_rows(const char* what) const;
  std::shared_ptr<const Instance> inst_;
  std::shared_ptr<const oa::OaModel> model_;
  PeSetup setup_;
  std::shared_ptr<const Jacobian> J_;
  Eigen::MatrixXd B_;
  Eigen::MatrixXd prior_cov_;
  double prior_total_ = 0, unresolved_total_ = 0;
  std::string unit_;
  std::shared_ptr<oa::DataSetCache<double>> cache_ = std::make_shared<oa::DataSetCache<double>>(64);
};

// TL re-linearised at another sound-speed background (issue 10's optional terminal cost of
// adaptive routing, thesis Ch. 6.1: A at the posterior mean of a truth instead of the principal
// estimate). For sound speeds c at the SVP points of the model (m/s; c = c̄ + ĉ, e.g. the OA
// posterior mean c(+) of one truth's data), A(c) = ∂TLr/∂c at c by the tangent PE (the PE water
// field of make_pe_setup with c at the SVP grid nodes of the model; nodes below the seabed keep
// c̄), and
//   posterior_total(d, c) = tr(W A(c) Λc(-) A(c)ᵀ) - tr(W A(c) UR(d) A(c)ᵀ) + Λc2 tr(W A(c) A(c)ᵀ),
// the three terms of LinearTlObjective's posterior_total computed by the same expressions in the
// same order, so c = c̄ (model().prior_mean()) gives that figure bit for bit
// (tests/tl/test_relin_tl.cpp).
// Cost: one tangent Jacobian per call (about 1 + 1.5·(mean active columns) PE marches) plus
// O(q·n²) for the prior term. A(ĉ) bypasses the disk cache: its key would differ per background
// (jacobian_key hashes the PE water field, so c̄ + ĉ never reads the file of c̄), but every truth
// and candidate has its own ĉ and would leave a q x n file behind. Thread-safe.
class RelinearisedTl {
 public:
  RelinearisedTl(const Instance& inst, JacobianOptions opt);
  const oa::OaModel& model() const { return *model_; }
  const PeSetup& setup() const { return setup_; }
  // The PE set-up with c in the water (one value per model SVP point, m/s).
  PeSetup setup_at(const Eigen::VectorXd& c_svp) const;
  Jacobian jacobian_at(const Eigen::VectorXd& c_svp) const;  // uncached
  struct Result {
    double value = 0;                 // posterior total, dB²·m² (or dB²)
    double prior_total = 0, reduction = 0, unresolved_total = 0;
    double jacobian_s = 0, total_s = 0;  // wall seconds: the tangent PE, the whole call
  };
  Result posterior_total(const oa::DataSet& d, const Eigen::VectorXd& c_svp) const;

 private:
  std::shared_ptr<const Instance> inst_;
  std::shared_ptr<const oa::OaModel> model_;
  PeSetup setup_;
  JacobianOptions opt_;
  Eigen::MatrixXd prior_cov_;
};

// Parameters shared by the TL objectives and problems: field, method, step, sigma_step, cache
// (declared once in jacobian_params(); the two functions below are its specs() and read()).
const ParamSet<JacobianOptions>& jacobian_params();
std::vector<ParamSpec> jacobian_param_specs();
JacobianOptions jacobian_options(const Params& p);

// Registry entries (objectives/registry.cpp adds them).
ObjectiveInfo linear_tl_info();

}  // namespace areabench::tl
