// Problem fleet_svp, its objective and the one-vehicle subproblem (see fleet.hpp).
#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <mutex>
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
  // Built once per subproblem (on the first incremental()): the candidate OA nodes C of vehicle
  // k's section (every node a segment of its graph hits), A = L_o⁻¹ K(D_o, C) and the conditioned
  // cross rows Hc = (G_C diag √w) − Aᵀ Y_o. A push then factors vehicle k's own data only, under
  // the covariance conditioned on the others' data, K_c(x, y) = K(x, y) − A_xᵀ A_y: the Schur
  // complement, so the gains are those of the full stack (to rounding) at a cost independent of
  // the others' data count except through one m_o-long dot product per entry.
  struct Cond {
    std::vector<int> column;  // OA node of k's section -> column of A, -1 when no segment hits it
    FleetData nodes;          // the candidates, count 1
    Eigen::MatrixXd A;        // m_o x |C|
    Eigen::MatrixXd HcT;      // n x |C|
  };
  const Cond& cond() {
    std::call_once(cond_once_, [this] { build_cond(); });
    return *cond_;
  }
  void build_cond() {
    auto c = std::make_unique<Cond>();
    const FleetModel& M = *model_;
    const PathGraph& g = M.graph(k_);
    c->column.assign(static_cast<size_t>(M.section_model(M.vehicle_section(k_)).grid().size()), -1);
    for (int j = 0; j < g.stages(); ++j)
      for (int u : g.stage_nodes(j))
        for (int v : g.successors(u)) {
          if (v == g.end()) continue;
          FleetData d;
          M.project_segment(k_, j, g.nodes()[u].depth_m, g.nodes()[v].depth_m, d);
          for (const auto& x : d)
            if (c->column[x.node] < 0) {
              c->column[x.node] = static_cast<int>(c->nodes.size());
              c->nodes.push_back({x.section, x.node, 1.0});
            }
        }
    const int mo = base_.data_size(), nc = static_cast<int>(c->nodes.size()), n = M.size();
    c->A.resize(mo, nc);
    for (int j = 0; j < nc; ++j)
      for (int i = 0; i < mo; ++i) c->A(i, j) = M.signal_cov(base_.data()[i], c->nodes[j]);
    if (mo > 0) base_.factor().triangularView<Eigen::Lower>().solveInPlace(c->A);
    c->HcT.resize(n, nc);
    for (int j = 0; j < nc; ++j) M.cross_row(c->nodes[j], M.sqrt_weights(), c->HcT.col(j).data());
    if (mo > 0) c->HcT.noalias() -= base_.whitened().transpose() * c->A;
    cond_ = std::move(c);
  }

  // Block-Cholesky stack of vehicle k's own segments under the conditioned covariance.
  class Evaluator : public IncrementalPathEvaluator {
   public:
    explicit Evaluator(Conditional& c) : c_(c), cd_(c.cond()), M_(*c.model_) {}
    double push(double r0, double z0, double r1, double z1) override {
      const Instance& plan = M_.plan(c_.k_);
      const int j = static_cast<int>(std::lround(r0 / plan.graph.stage_spacing_m));
      (void)r1;
      FleetData b;
      M_.project_segment(c_.k_, j, z0, z1, b);
      c_.count_segment();
      const double inc = push_block(b);
      if (j + 1 == plan.stages()) c_.count_evaluation();
      return inc;
    }
    void pop() override {
      if (blocks_.empty()) return;
      m_ = blocks_.back();
      data_.resize(m_);
      cols_.resize(m_);
      blocks_.pop_back();
      values_.pop_back();
    }
    int depth() const override { return static_cast<int>(blocks_.size()); }
    double value() const override { return values_.empty() ? 0.0 : values_.back(); }
    void clear() override {
      while (!blocks_.empty()) pop();
    }

   private:
    double push_block(const FleetData& b) {
      const int ma = m_, mb = static_cast<int>(b.size()), n = M_.size();
      const double before = value();
      blocks_.push_back(ma);
      if (mb == 0) {
        values_.push_back(before);
        return 0.0;
      }
      std::vector<int> cb(mb);
      for (int j = 0; j < mb; ++j) {
        cb[j] = cd_.column[b[j].node];
        if (cb[j] < 0) {
          blocks_.pop_back();
          throw std::logic_error("fleet vehicle subproblem: a segment off the vehicle's graph");
        }
      }
      reserve(ma + mb);
      const Eigen::MatrixXd Ab = cd_.A(Eigen::all, cb);
      Eigen::MatrixXd W(ma, mb);
      for (int j = 0; j < mb; ++j)
        for (int i = 0; i < ma; ++i) W(i, j) = M_.signal_cov(data_[i], b[j]);
      if (ma > 0) {
        W.noalias() -= cd_.A(Eigen::all, cols_).transpose() * Ab;
        L_.topLeftCorner(ma, ma).triangularView<Eigen::Lower>().solveInPlace(W);
      }
      Eigen::MatrixXd S(mb, mb);
      for (int j = 0; j < mb; ++j)
        for (int i = 0; i < mb; ++i) S(i, j) = M_.signal_cov(b[i], b[j]) + (i == j ? M_.noise_variance(b[i]) : 0.0);
      S.noalias() -= Ab.transpose() * Ab;
      if (ma > 0) S.noalias() -= W.transpose() * W;
      Eigen::LLT<Eigen::MatrixXd> llt(S);
      if (llt.info() != Eigen::Success) {
        blocks_.pop_back();
        throw NotPositiveDefinite("conditioned Schur complement of the fleet area's Cov(d', d') is not positive definite");
      }
      Eigen::MatrixXd Yb = cd_.HcT(Eigen::all, cb).transpose();
      if (ma > 0) Yb.noalias() -= W.transpose() * Y_.topRows(ma);
      llt.matrixL().solveInPlace(Yb);
      const double inc = Yb.squaredNorm();
      L_.block(ma, 0, mb, ma) = W.transpose();
      L_.block(ma, ma, mb, mb) = llt.matrixL();
      Y_.middleRows(ma, mb) = Yb;
      (void)n;
      data_.insert(data_.end(), b.begin(), b.end());
      cols_.insert(cols_.end(), cb.begin(), cb.end());
      m_ = ma + mb;
      values_.push_back(before + inc);
      return inc;
    }
    void reserve(int m) {
      if (L_.rows() >= m) return;
      const int cap = std::max<int>(m, std::max<int>(64, 2 * static_cast<int>(L_.rows())));
      Eigen::MatrixXd L(cap, cap), Y(cap, M_.size());
      L.topLeftCorner(m_, m_) = L_.topLeftCorner(m_, m_);
      Y.topRows(m_) = Y_.topRows(m_);
      L_.swap(L);
      Y_.swap(Y);
    }
    Conditional& c_;
    const Cond& cd_;
    const FleetModel& M_;
    int m_ = 0;
    FleetData data_;
    std::vector<int> cols_;
    Eigen::MatrixXd L_, Y_;
    std::vector<int> blocks_;
    std::vector<double> values_;
  };
  std::shared_ptr<const FleetModel> model_;
  int k_;
  FleetData others_;
  FleetIncremental base_;
  double base_value_ = 0;
  std::unique_ptr<Cond> cond_;
  std::once_flag cond_once_;  // evaluators of several threads may ask at once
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
