#pragma once
// Several AUVs over a 3-D survey area (issue 24; problems/fleet/README.md). The area is a set of
// parallel vertical sections at cross-ranges y_s (Instance::fleet); the prior of C1 is separable
// in 3-D: Eq. 5.16 times exp(-((y_s - y_t)/Ly)^2 / 2), so data on one section lower the variance
// on its neighbours. One OA posterior takes every vehicle's data; the objective is the SVP-variance
// reduction summed over every section's SVP grid, Σ_i w_i UR_ii in (m/s)²·m² (Eq. 5.19 in 3-D).
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "areabench/graph.hpp"
#include "areabench/oa/oa.hpp"
#include "areabench/problem.hpp"

namespace areabench::fleet {

// One datum of the area: an OA node of section `section`'s grid hit `count` times (noise Rω/N).
struct FleetDatum {
  int section = 0;
  int node = 0;
  double count = 0;
};
using FleetData = std::vector<FleetDatum>;

// The 3-D prior over every section's active SVP points and OA nodes. Immutable; thread-safe.
class FleetModel {
 public:
  explicit FleetModel(const Instance& fleet_instance);  // std::invalid_argument without inst.fleet
  const FleetSpec& spec() const { return *spec_; }
  int sections() const { return static_cast<int>(models_.size()); }
  int vehicles() const { return static_cast<int>(spec_->vehicles.size()); }
  const oa::OaModel& section_model(int s) const { return *models_[s]; }
  const Instance& plan(int k) const { return *spec_->vehicles[k].plan; }
  int vehicle_section(int k) const { return spec_->vehicles[k].section; }
  const PathGraph& graph(int k) const { return *graphs_[k]; }

  // Global SVP points: section s's active points are offset(s) .. offset(s + 1) - 1.
  int size() const { return static_cast<int>(sigma_.size()); }
  int offset(int s) const { return offsets_[s]; }
  const Eigen::VectorXd& sigma() const { return sigma_; }    // m/s
  const Eigen::VectorXd& weights() const { return w_; }      // m² (or 1, per the section's weights)
  double prior_total() const;                                // Σ w σ², (m/s)²·m²
  double unresolved_total() const;                           // Σ w Λc2 (each section's Λc2)
  // Cross-section correlation factor exp(-((y_s - y_t)/Ly)^2 / 2).
  double rho_y(int s, int t) const { return rho_y_[static_cast<size_t>(s) * sections() + t]; }

  // Data of vehicle k's path z0..zN on its section (the sampling of OaModel: per segment, the
  // final waypoint's sample on the last one), appended to `out` without merging.
  void project_path(int k, const std::vector<double>& depths_m, FleetData& out) const;
  // Data of one segment of vehicle k from stage j to j + 1.
  void project_segment(int k, int j, double z0, double z1, FleetData& out) const;
  // Every vehicle's path, counts merged per (section, node).
  FleetData project_all(const std::vector<std::vector<double>>& paths) const;

  double signal_cov(const FleetDatum& a, const FleetDatum& b) const;  // σσρ, (m/s)²
  double noise_variance(const FleetDatum& d) const;                   // Rω / N of its section
  // row[i] = b_i · Cov(c1_i, d) over the global SVP points (b empty: 1).
  void cross_row(const FleetDatum& d, const Eigen::VectorXd& b, double* row) const;
  const Eigen::VectorXd& sqrt_weights() const { return sqrt_w_; }

  // Σ_i w_i UR_ii for the data (dense Cholesky of Cov(d', d')); fills diag(UR) when asked.
  // Throws NotPositiveDefinite.
  double reduction(const FleetData& d, Eigen::VectorXd* ur_diag = nullptr) const;

 private:
  std::shared_ptr<const FleetSpec> spec_;
  std::vector<std::unique_ptr<oa::OaModel>> models_;
  std::vector<std::unique_ptr<PathGraph>> graphs_;
  std::vector<int> offsets_, point_section_, point_local_;
  Eigen::VectorXd sigma_, w_, sqrt_w_;
  std::vector<double> rho_y_;
  double Lr_ = 0, Lz_ = 0;
};

// Block-Cholesky stack over the area's data (IncrementalOa across sections): push() of a block
// returns its marginal reduction given the blocks below; pop() is O(1). Copyable (a stack with a
// fixed base can be copied for each evaluator).
class FleetIncremental {
 public:
  explicit FleetIncremental(const FleetModel& model);
  double push(const FleetData& block);  // throws NotPositiveDefinite
  void pop();
  int depth() const { return static_cast<int>(blocks_.size()); }
  double value() const { return values_.empty() ? 0.0 : values_.back(); }
  int data_size() const { return m_; }
  double bytes() const;  // memory held by the factor and the whitened rows
  const FleetData& data() const { return data_; }
  // The lower factor of Cov(d', d') of the pushed data and the whitened rows L⁻¹ (G diag √w)ᵀ.
  Eigen::Block<const Eigen::MatrixXd> factor() const { return L_.topLeftCorner(m_, m_); }
  Eigen::Block<const Eigen::MatrixXd> whitened() const { return Y_.topRows(m_); }

 private:
  void reserve(int m);
  const FleetModel* model_;
  int m_ = 0;
  FleetData data_;
  Eigen::MatrixXd L_;  // lower factor of Cov(d', d'), top-left m_ x m_ in use
  Eigen::MatrixXd Y_;  // L⁻¹ (G diag √w)ᵀ, rows 0..m_-1 in use
  std::vector<int> blocks_;
  std::vector<double> values_;
};

// The objective of fleet_svp: Σ_i w_i UR_ii over the whole area for every vehicle's path
// (Solution::vehicle_depths_m), (m/s)²·m², maximised.
class FleetSvpObjective : public Objective {
 public:
  explicit FleetSvpObjective(std::shared_ptr<const FleetModel> model);
  std::string name() const override { return "fleet_svp_variance"; }
  std::string unit() const override { return "(m/s)^2*m^2"; }
  // reduction (primary), prior_total, unresolved_total, posterior_total, reduction_percent, and
  // per section j: section<j>.reduction, section<j>.posterior_total.
  std::vector<ObjectiveValue> details(const Solution& s) const override;
  const FleetModel& model() const { return *model_; }
  double reduction(const std::vector<std::vector<double>>& paths) const;

 protected:
  double do_evaluate(const Solution& s) override;

 private:
  std::shared_ptr<const FleetModel> model_;
};

// Problem fleet_svp: decision = one graph path per vehicle (DecisionSpace::FleetPaths).
class FleetSvpProblem : public Problem {
 public:
  explicit FleetSvpProblem(const Instance& inst);
  std::string name() const override { return "fleet_svp"; }
  std::vector<DecisionSpace> spaces() const override { return {DecisionSpace::FleetPaths}; }
  const Instance& instance() const override { return *inst_; }
  Objective& objective() override { return *objective_; }
  // Throws InfeasibleSolution naming the vehicle and the segment.
  void check(const Solution& s) const override;
  std::vector<ObjectiveValue> report(const Solution& s) override;
  const FleetModel& model() const { return *model_; }
  std::shared_ptr<const FleetModel> shared_model() const { return model_; }

 private:
  std::unique_ptr<Instance> inst_;
  std::shared_ptr<const FleetModel> model_;
  std::unique_ptr<FleetSvpObjective> objective_;
};

// Vehicle k's path with the other vehicles' paths fixed, as an ordinary path problem on k's graph
// (so every single-path solver re-plans one vehicle): the objective is the marginal reduction
// R(others ∪ path) − R(others), (m/s)²·m², with an incremental evaluator (the others' data are
// the base of its block-Cholesky stack). Holds the model; the others' paths are copied.
class VehicleSubproblem : public PathProblem {
 public:
  VehicleSubproblem(std::shared_ptr<const FleetModel> model, int vehicle, const std::vector<std::vector<double>>& paths);
  ~VehicleSubproblem() override;
  std::string name() const override { return "fleet_svp_vehicle"; }
  std::vector<DecisionSpace> spaces() const override { return {DecisionSpace::GraphPath}; }
  const Instance& instance() const override;
  Objective& objective() override;
  const PathGraph& graph() const override;
  void check(const Solution& s) const override;
  std::vector<ObjectiveValue> report(const Solution& s) override;
  double base_reduction() const;  // R(others), (m/s)²·m²

 private:
  class Conditional;
  std::unique_ptr<Conditional> objective_;
  std::shared_ptr<const FleetModel> model_;
  int k_;
};

// The fleet problem behind p, or null.
FleetSvpProblem* as_fleet_problem(Problem& p);
const FleetSvpProblem* as_fleet_problem(const Problem& p);

}  // namespace areabench::fleet
