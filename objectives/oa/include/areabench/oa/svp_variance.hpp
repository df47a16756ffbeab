#pragma once
// SVP-variance objective (thesis Eq. 5.19, 7.3): maximize Σ_i w_i UR_ii over the SVP grid points in
// the water, w_i = the water area of SVP cell i (m²), so the value is in (m/s)²·m².
#include <memory>

#include "areabench/objective.hpp"
#include "areabench/oa/dataset_cache.hpp"
#include "areabench/oa/oa.hpp"

namespace areabench::oa {

class SvpVarianceObjective : public Objective {
 public:
  explicit SvpVarianceObjective(const Instance& inst);
  std::string name() const override { return "svp_variance"; }
  std::string unit() const override { return unit_; }
  // reduction (primary), prior total, posterior total (prior − reduction + Σ w Λc2), percent reduced.
  std::vector<ObjectiveValue> details(const Solution& s) const override;
  std::unique_ptr<IncrementalPathEvaluator> incremental() override;

  const OaModel& model() const { return *model_; }
  double reduction(const std::vector<double>& depths_m) const;
  // Posterior σ at the active SVP points, m/s: sqrt(σ² − UR_ii + Λc2) (Eq. 5.9).
  Eigen::VectorXd posterior_sigma(const std::vector<double>& depths_m) const;

  // The same for any data set, e.g. of a track (sim::project_track): a path's DataSet gives the
  // path's numbers exactly. reduction(d) is cached by d (see dataset_cache.hpp); thread-safe.
  double reduction(const DataSet& d) const;
  Eigen::VectorXd posterior_sigma(const DataSet& d) const;
  // The four figures of details() for a data set.
  std::vector<ObjectiveValue> data_details(const DataSet& d) const;

 protected:
  double do_evaluate(const Solution& s) override { return reduction(s.depths_m); }

 private:
  std::shared_ptr<const OaModel> model_;
  Eigen::VectorXd sqrt_w_;
  std::string unit_;
  std::shared_ptr<DataSetCache<double>> cache_ = std::make_shared<DataSetCache<double>>(64);
};

// Adapts IncrementalOa to the IncrementalPathEvaluator interface of any trace-reduction objective;
// counts pushes in `owner` and one evaluation whenever a push completes a whole path.
class OaPathEvaluator : public IncrementalPathEvaluator {
 public:
  OaPathEvaluator(Objective& owner, const OaModel& model, Eigen::VectorXd b_diag, Eigen::MatrixXd B_dense);
  double push(double r0, double z0, double r1, double z1) override;
  void pop() override { oa_.pop(); }
  int depth() const override { return oa_.depth(); }
  double value() const override { return oa_.value(); }
  void clear() override { oa_.clear(); }

 private:
  Objective& owner_;
  IncrementalOa oa_;
  double max_range_;
};

}  // namespace areabench::oa
