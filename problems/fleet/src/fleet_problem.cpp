// Problem fleet_svp, its objective and the one-vehicle subproblem (see fleet.hpp).
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "areabench/errors.hpp"
#include "areabench/format.hpp"
#include "areabench/problems/fleet.hpp"

namespace areabench::fleet {

namespace {
void check_paths(const FleetModel& m, const std::vector<std::vector<double>>& paths) {
  if (static_cast<int>(paths.size()) != m.vehicles())
    throw InfeasibleSolution("a fleet solution needs one path per vehicle (vehicle_depths_m): " + std::to_string(m.vehicles()) +
                             " vehicles, got " + std::to_string(paths.size()) + " paths");
  for (int k = 0; k < m.vehicles(); ++k) {
    try {
      (void)m.graph(k).nodes_of(paths[k]);
    } catch (const InfeasibleSolution& e) {
      throw InfeasibleSolution("vehicle " + std::to_string(k) + " (" + m.spec().vehicles[k].name + "): " + e.what());
    }
  }
}
}  // namespace

FleetSvpObjective::FleetSvpObjective(std::shared_ptr<const FleetModel> model) : model_(std::move(model)) {}

double FleetSvpObjective::reduction(const std::vector<std::vector<double>>& paths) const {
  return model_->reduction(model_->project_all(paths));
}

double FleetSvpObjective::do_evaluate(const Solution& s) {
  check_paths(*model_, s.vehicle_depths_m);
  return reduction(s.vehicle_depths_m);
}

std::vector<ObjectiveValue> FleetSvpObjective::details(const Solution& s) const {
  const FleetModel& M = *model_;
  Eigen::VectorXd ur;
  const double red = M.reduction(M.project_all(s.vehicle_depths_m), &ur);
  const double prior = M.prior_total(), unres = M.unresolved_total();
  const std::string u = unit(), n = name();
  std::vector<ObjectiveValue> v = {{n + ".reduction", red, u},
                                   {n + ".prior_total", prior, u},
                                   {n + ".unresolved_total", unres, u},
                                   {n + ".posterior_total", prior - red + unres, u},
                                   {n + ".reduction_percent", prior > 0 ? 100 * red / prior : 0.0, "%"}};
  for (int j = 0; j < M.sections(); ++j) {
    const int o = M.offset(j), len = M.offset(j + 1) - o;
    const double r = M.weights().segment(o, len).dot(ur.segment(o, len));
    const double p = M.weights().segment(o, len).dot(M.sigma().segment(o, len).cwiseAbs2());
    const std::string key = n + ".section" + std::to_string(j);
    v.push_back({key + ".reduction", r, u});
    v.push_back({key + ".posterior_total", p - r + M.section_model(j).unresolved_total(), u});
  }
  return v;
}

FleetSvpProblem::FleetSvpProblem(const Instance& inst) : inst_(std::make_unique<Instance>(inst)) {
  model_ = std::make_shared<const FleetModel>(*inst_);
  objective_ = std::make_unique<FleetSvpObjective>(model_);
}

void FleetSvpProblem::check(const Solution& s) const { check_paths(*model_, s.vehicle_depths_m); }

std::vector<ObjectiveValue> FleetSvpProblem::report(const Solution& s) {
  check(s);
  return require_finite(objective_->details(s));
}

FleetSvpProblem* as_fleet_problem(Problem& p) {
  return p.has_space(DecisionSpace::FleetPaths) ? dynamic_cast<FleetSvpProblem*>(&p) : nullptr;
}
const FleetSvpProblem* as_fleet_problem(const Problem& p) {
  return p.has_space(DecisionSpace::FleetPaths) ? dynamic_cast<const FleetSvpProblem*>(&p) : nullptr;
}

// R(others ∪ path) − R(others): the base stack holds the others' data, pushed once.
class VehicleSubproblem::Conditional : public Objective {
 public:
  Conditional(std::shared_ptr<const FleetModel> model, int k, const std::vector<std::vector<double>>& paths)
      : model_(std::move(model)), k_(k), base_(*model_) {
    for (int j = 0; j < model_->vehicles(); ++j)
      if (j != k_) model_->project_path(j, paths[j], others_);
    base_.push(others_);
    base_value_ = base_.value();
  }
  std::string name() const override { return "fleet_svp_vehicle"; }
  std::string unit() const override { return "(m/s)^2*m^2"; }
  std::vector<ObjectiveValue> details(const Solution& s) const override {
    return {{name() + ".reduction", marginal(s.depths_m), unit()}, {name() + ".others_reduction", base_value_, unit()}};
  }
  std::unique_ptr<IncrementalPathEvaluator> incremental() override { return std::make_unique<Evaluator>(*this); }
  double base_value() const { return base_value_; }

 protected:
  double do_evaluate(const Solution& s) override { return marginal(s.depths_m); }

 private:
  double marginal(const std::vector<double>& depths) const {
    FleetIncremental st = base_;
    FleetData d;
    model_->project_path(k_, depths, d);
    return st.push(d);
  }
  class Evaluator : public IncrementalPathEvaluator {
   public:
    explicit Evaluator(Conditional& c) : c_(c), st_(c.base_) {}
    double push(double r0, double z0, double r1, double z1) override {
      const double dr = c_.model_->plan(c_.k_).graph.stage_spacing_m;
      const int j = static_cast<int>(std::lround(r0 / dr));
      (void)r1;
      FleetData d;
      c_.model_->project_segment(c_.k_, j, z0, z1, d);
      c_.count_segment();
      const double inc = st_.push(d);
      if (j + 1 == c_.model_->plan(c_.k_).stages()) c_.count_evaluation();
      return inc;
    }
    void pop() override {
      if (st_.depth() > 1) st_.pop();
    }
    int depth() const override { return st_.depth() - 1; }
    double value() const override { return st_.value() - c_.base_value_; }
    void clear() override {
      while (st_.depth() > 1) st_.pop();
    }

   private:
    Conditional& c_;
    FleetIncremental st_;
  };
  std::shared_ptr<const FleetModel> model_;
  int k_;
  FleetData others_;
  FleetIncremental base_;
  double base_value_ = 0;
};

VehicleSubproblem::VehicleSubproblem(std::shared_ptr<const FleetModel> model, int vehicle,
                                     const std::vector<std::vector<double>>& paths)
    : model_(std::move(model)), k_(vehicle) {
  if (static_cast<int>(paths.size()) != model_->vehicles()) throw std::invalid_argument("VehicleSubproblem: one path per vehicle");
  objective_ = std::make_unique<Conditional>(model_, k_, paths);
}
VehicleSubproblem::~VehicleSubproblem() = default;
const Instance& VehicleSubproblem::instance() const { return model_->plan(k_); }
Objective& VehicleSubproblem::objective() { return *objective_; }
const PathGraph& VehicleSubproblem::graph() const { return model_->graph(k_); }
double VehicleSubproblem::base_reduction() const { return objective_->base_value(); }

void VehicleSubproblem::check(const Solution& s) const {
  if (s.depths_m.empty()) throw InfeasibleSolution("solution has no path (depths_m is empty)");
  (void)model_->graph(k_).nodes_of(s.depths_m);
}

std::vector<ObjectiveValue> VehicleSubproblem::report(const Solution& s) {
  check(s);
  return require_finite(objective_->details(s));
}

}  // namespace areabench::fleet
