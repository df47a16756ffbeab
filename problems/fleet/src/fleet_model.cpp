// The separable 3-D prior of C1 over a fleet area and its OA (see fleet.hpp).
#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <utility>

#include "areabench/errors.hpp"
#include "areabench/oa/correlation.hpp"
#include "areabench/problems/fleet.hpp"

namespace areabench::fleet {

FleetModel::FleetModel(const Instance& inst) {
  if (!inst.fleet) throw std::invalid_argument("instance '" + inst.name + "' is no fleet file (it has no \"fleet\" block)");
  spec_ = inst.fleet;
  const int S = static_cast<int>(spec_->sections.size());
  std::vector<double> sig, w;
  for (int s = 0; s < S; ++s) {
    models_.push_back(std::make_unique<oa::OaModel>(*spec_->sections[s].instance));
    const oa::OaModel& m = *models_.back();
    offsets_.push_back(static_cast<int>(sig.size()));
    for (int i = 0; i < m.size(); ++i) {
      sig.push_back(m.sigma()[i]);
      w.push_back(m.weights()[i]);
      point_section_.push_back(s);
      point_local_.push_back(i);
    }
  }
  offsets_.push_back(static_cast<int>(sig.size()));
  sigma_ = Eigen::Map<Eigen::VectorXd>(sig.data(), static_cast<Eigen::Index>(sig.size()));
  w_ = Eigen::Map<Eigen::VectorXd>(w.data(), static_cast<Eigen::Index>(w.size()));
  sqrt_w_ = w_.cwiseSqrt();
  rho_y_.resize(static_cast<size_t>(S) * S);
  for (int s = 0; s < S; ++s)
    for (int t = 0; t < S; ++t)
      rho_y_[static_cast<size_t>(s) * S + t] =
          s == t ? 1.0 : oa::prior_correlation_1d(spec_->sections[s].y_m - spec_->sections[t].y_m, spec_->Ly_m);
  Lr_ = spec_->sections[0].instance->svp.Lr_m;
  Lz_ = spec_->sections[0].instance->svp.Lz_m;
  for (const auto& v : spec_->vehicles) graphs_.push_back(std::make_unique<PathGraph>(*v.plan));
}

double FleetModel::prior_total() const { return w_.dot(sigma_.cwiseProduct(sigma_)); }

double FleetModel::unresolved_total() const {
  double t = 0;
  for (const auto& m : models_) t += m->unresolved_total();
  return t;
}

void FleetModel::project_segment(int k, int j, double z0, double z1, FleetData& out) const {
  const Instance& p = plan(k);
  const int s = vehicle_section(k);
  oa::DataSet d;
  const double dr = p.graph.stage_spacing_m;
  oa::project_segment(models_[s]->grid(), j * dr, z0, (j + 1) * dr, z1, p.auv.sample_spacing_m(), j + 1 == p.stages(), d);
  for (const auto& x : d) out.push_back({s, x.node, x.count});
}

void FleetModel::project_path(int k, const std::vector<double>& depths_m, FleetData& out) const {
  oa::DataSet d;
  oa::project_path(plan(k), models_[vehicle_section(k)]->grid(), depths_m, d);
  for (const auto& x : d) out.push_back({vehicle_section(k), x.node, x.count});
}

FleetData FleetModel::project_all(const std::vector<std::vector<double>>& paths) const {
  FleetData all;
  for (int k = 0; k < static_cast<int>(paths.size()); ++k) project_path(k, paths[k], all);
  // Merge per (section, node), keeping first-hit order (one datum of noise Rω/ΣN, Eq. 5.6).
  std::map<std::pair<int, int>, size_t> at;
  FleetData out;
  for (const auto& d : all) {
    auto [it, fresh] = at.emplace(std::make_pair(d.section, d.node), out.size());
    if (fresh) out.push_back(d);
    else out[it->second].count += d.count;
  }
  return out;
}

double FleetModel::signal_cov(const FleetDatum& a, const FleetDatum& b) const {
  const oa::OaModel& ma = *models_[a.section];
  const oa::OaModel& mb = *models_[b.section];
  const double ss = ma.node_sigma(a.node) * mb.node_sigma(b.node);
  if (a.section == b.section) return ss * ma.rho_nodes(a.node, b.node);
  const oa::OaGrid &ga = ma.grid(), &gb = mb.grid();
  return ss * oa::prior_correlation(ga.range(a.node) - gb.range(b.node), ga.depth(a.node) - gb.depth(b.node), Lr_, Lz_) *
         rho_y(a.section, b.section);
}

double FleetModel::noise_variance(const FleetDatum& d) const {
  return models_[d.section]->instance().svp.noise_variance / d.count;
}

void FleetModel::cross_row(const FleetDatum& d, const Eigen::VectorXd& b, double* row) const {
  const oa::OaModel& md = *models_[d.section];
  const double sd = md.node_sigma(d.node), rd = md.grid().range(d.node), zd = md.grid().depth(d.node);
  for (int s = 0; s < sections(); ++s) {
    const oa::OaModel& m = *models_[s];
    const int o = offsets_[s];
    const double ry = rho_y(s, d.section);
    for (int i = 0; i < m.size(); ++i) {
      const double rho = s == d.section ? m.rho_svp_node(i, d.node)
                                        : ry * oa::prior_correlation(m.svp_range(i) - rd, m.svp_depth(i) - zd, Lr_, Lz_);
      row[o + i] = (b.size() ? b[o + i] : 1.0) * m.sigma()[i] * sd * rho;
    }
  }
}

double FleetModel::reduction(const FleetData& d, Eigen::VectorXd* ur_diag) const {
  const int m = static_cast<int>(d.size()), n = size();
  if (ur_diag) *ur_diag = Eigen::VectorXd::Zero(n);
  if (m == 0) return 0.0;
  Eigen::MatrixXd K(m, m);
  for (int j = 0; j < m; ++j)
    for (int i = j; i < m; ++i) K(i, j) = signal_cov(d[i], d[j]) + (i == j ? noise_variance(d[i]) : 0.0);
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(K);
  if (llt.info() != Eigen::Success)
    throw NotPositiveDefinite("Cov(d', d') of the fleet area (Eq. 5.15 in 3-D) is not positive definite");
  // H = Gᵀ (m x n); Y = L⁻¹ H; UR_ii = Σ_j Y_ji², the reduction Σ w_i UR_ii = ||L⁻¹ Gᵀ diag √w||²_F.
  Eigen::MatrixXd H(n, m);
  const Eigen::VectorXd none;
  for (int j = 0; j < m; ++j) cross_row(d[j], none, H.col(j).data());
  Eigen::MatrixXd Ht = H.transpose();
  K.triangularView<Eigen::Lower>().solveInPlace(Ht);
  const Eigen::VectorXd ur = Ht.colwise().squaredNorm().transpose();
  if (ur_diag) *ur_diag = ur;
  return w_.dot(ur);
}

FleetIncremental::FleetIncremental(const FleetModel& model) : model_(&model) { reserve(64); }

void FleetIncremental::reserve(int m) {
  if (L_.rows() >= m) return;
  const int cap = std::max<int>(m, 2 * static_cast<int>(L_.rows()));
  Eigen::MatrixXd L(cap, cap), Y(cap, model_->size());
  L.topLeftCorner(m_, m_) = L_.topLeftCorner(m_, m_);
  Y.topRows(m_) = Y_.topRows(m_);
  L_.swap(L);
  Y_.swap(Y);
}

double FleetIncremental::bytes() const { return 8.0 * static_cast<double>(L_.size() + Y_.size()); }

void FleetIncremental::pop() {
  if (blocks_.empty()) return;
  m_ = blocks_.back();
  data_.resize(m_);
  blocks_.pop_back();
  values_.pop_back();
}

double FleetIncremental::push(const FleetData& b) {
  const int ma = m_, mb = static_cast<int>(b.size()), n = model_->size();
  const double before = value();
  if (mb == 0) {
    blocks_.push_back(ma);
    values_.push_back(before);
    return 0.0;
  }
  reserve(ma + mb);
  // W = L11⁻¹ K_ab (ma x mb) = L21ᵀ; S = K_bb − WᵀW = L22 L22ᵀ.
  Eigen::MatrixXd W(ma, mb);
  for (int j = 0; j < mb; ++j)
    for (int i = 0; i < ma; ++i) W(i, j) = model_->signal_cov(data_[i], b[j]);
  if (ma > 0) L_.topLeftCorner(ma, ma).triangularView<Eigen::Lower>().solveInPlace(W);
  Eigen::MatrixXd S(mb, mb);
  for (int j = 0; j < mb; ++j)
    for (int i = 0; i < mb; ++i) S(i, j) = model_->signal_cov(b[i], b[j]) + (i == j ? model_->noise_variance(b[i]) : 0.0);
  if (ma > 0) S.noalias() -= W.transpose() * W;
  Eigen::LLT<Eigen::MatrixXd> llt(S);
  if (llt.info() != Eigen::Success)
    throw NotPositiveDefinite("Schur complement of the fleet area's Cov(d', d') (Eq. 5.15 in 3-D) is not positive definite");
  // Y_b = L22⁻¹ (H_b − W ᵀ Y_a), H_b = (G_b diag √w)ᵀ; the increment is ||Y_b||²_F.
  Eigen::MatrixXd Hb(n, mb);
  for (int j = 0; j < mb; ++j) model_->cross_row(b[j], model_->sqrt_weights(), Hb.col(j).data());
  Eigen::MatrixXd Yb = Hb.transpose();
  if (ma > 0) Yb.noalias() -= W.transpose() * Y_.topRows(ma);
  llt.matrixL().solveInPlace(Yb);
  const double inc = Yb.squaredNorm();
  L_.block(ma, 0, mb, ma) = W.transpose();
  L_.block(ma, ma, mb, mb) = llt.matrixL();
  Y_.middleRows(ma, mb) = Yb;
  blocks_.push_back(ma);
  data_.insert(data_.end(), b.begin(), b.end());
  m_ = ma + mb;
  values_.push_back(before + inc);
  return inc;
}

}  // namespace areabench::fleet
