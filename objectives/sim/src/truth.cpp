#include "areabench/sim/truth.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <mutex>
#include <unordered_map>
#include <random>
#include <stdexcept>
#include <string>

#include "areabench/random.hpp"
#include "areabench/tl/mc_tl.hpp"

namespace areabench::sim {

namespace {

// Sorted union of coordinate lists, merging values closer than 1e-9 m.
std::vector<double> merge(std::vector<double> u) {
  std::sort(u.begin(), u.end());
  std::vector<double> out;
  for (double v : u)
    if (out.empty() || v - out.back() > 1e-9) out.push_back(v);
  return out;
}

// Every interval of `knots` split evenly into ceil(len / hmax) parts.
std::vector<double> refine(const std::vector<double>& knots, double hmax) {
  std::vector<double> out;
  for (std::size_t i = 0; i + 1 < knots.size(); ++i) {
    const double a = knots[i], b = knots[i + 1];
    const int n = std::max(1, static_cast<int>(std::ceil((b - a) / hmax - 1e-9)));
    for (int k = 0; k < n; ++k) out.push_back(a + (b - a) * k / n);
  }
  out.push_back(knots.back());
  return out;
}

int index_of(const std::vector<double>& axis, double v) {
  const auto it = std::lower_bound(axis.begin(), axis.end(), v - 1e-9);
  return static_cast<int>(it - axis.begin());
}

// Bucket table for O(1) locate: hint[b] = last node i with x[i] <= x0 + b·bucket (n-2 at most).
void build_hint(const std::vector<double>& x, double& bucket, std::vector<int>& hint) {
  const int n = static_cast<int>(x.size());
  double hmin = x.back() - x.front();
  for (int i = 0; i + 1 < n; ++i) hmin = std::min(hmin, x[i + 1] - x[i]);
  const double span = x.back() - x.front();
  const int nb = std::clamp(static_cast<int>(std::ceil(span / hmin)), 1, 4096);
  bucket = span / nb;
  hint.assign(nb + 1, 0);
  int i = 0;
  for (int b = 0; b <= nb; ++b) {
    const double v = x.front() + b * bucket;
    while (i + 2 < n && x[i + 1] <= v) ++i;
    hint[b] = i;
  }
}

inline void locate(const std::vector<double>& x, double bucket, const std::vector<int>& hint, double v, int& i,
                   double& f) {
  const int n = static_cast<int>(x.size());
  if (!(v > x.front())) {
    i = 0;
    f = 0;
    return;
  }
  if (v >= x.back()) {
    i = n - 2;
    f = 1;
    return;
  }
  const int b = std::min(static_cast<int>((v - x.front()) / bucket), static_cast<int>(hint.size()) - 1);
  i = hint[b];
  while (i > 0 && x[i] > v) --i;  // rounding at a bucket edge
  while (x[i + 1] <= v) ++i;
  f = (v - x[i]) / (x[i + 1] - x[i]);
}

inline double bilinear(const Eigen::MatrixXd& m, int i, double fr, int j, double fz) {
  const double a = m(i, j) + fz * (m(i, j + 1) - m(i, j));
  const double b = m(i + 1, j) + fz * (m(i + 1, j + 1) - m(i + 1, j));
  return a + fr * (b - a);
}

}  // namespace

void TruthGrid::build_index() {
  if (r.size() < 2 || z.size() < 2) throw std::invalid_argument("sim truth grid: expected >= 2 nodes per axis");
  build_hint(r, r_bucket, r_hint);
  build_hint(z, z_bucket, z_hint);
}

void TruthGrid::locate_r(double v, int& i, double& f) const { locate(r, r_bucket, r_hint, v, i, f); }
void TruthGrid::locate_z(double v, int& j, double& f) const { locate(z, z_bucket, z_hint, v, j, f); }

TruthField::TruthField(std::shared_ptr<const TruthGrid> grid, Eigen::MatrixXd c1_nodes)
    : grid_(std::move(grid)), c_(std::move(c1_nodes)) {
  c_ += grid_->mean;
}

double TruthField::c(double r, double z) const {
  int i, j;
  double fr, fz;
  grid_->locate_r(r, i, fr);
  grid_->locate_z(z, j, fz);
  return bilinear(c_, i, fr, j, fz);
}

double TruthField::c1(double r, double z) const {
  int i, j;
  double fr, fz;
  grid_->locate_r(r, i, fr);
  grid_->locate_z(z, j, fz);
  return bilinear(c_, i, fr, j, fz) - bilinear(grid_->mean, i, fr, j, fz);
}

double TruthField::mean(double r, double z) const {
  int i, j;
  double fr, fz;
  grid_->locate_r(r, i, fr);
  grid_->locate_z(z, j, fz);
  return bilinear(grid_->mean, i, fr, j, fz);
}

Eigen::VectorXd TruthField::at_svp_points() const {
  const int n = static_cast<int>(grid_->svp_r.size());
  Eigen::VectorXd v(n);
  for (int k = 0; k < n; ++k) v[k] = c_(grid_->svp_r[k], grid_->svp_z[k]);
  return v;
}

TruthSet::TruthSet(const oa::OaModel& model, TruthOptions opt) : model_(model), opt_(opt) {
  const Instance& inst = model.instance();
  const oa::OaGrid& g = model.grid();
  const double Lr = inst.svp.Lr_m, Lz = inst.svp.Lz_m;
  if (!(opt.max_dr_m >= 0) || !(opt.max_dz_m >= 0))
    throw std::invalid_argument("sim truths: max_dr_m / max_dz_m: expected >= 0 (0: automatic)");
  const double hr = opt.max_dr_m > 0 ? opt.max_dr_m : std::min(Lr / 8, g.dr());
  const double hz = opt.max_dz_m > 0 ? opt.max_dz_m : std::min(Lz / 8, g.dz());

  std::vector<double> kr = inst.svp.sigma_m_s.r.x, kz = inst.svp.sigma_m_s.z.x;
  for (int i = 0; i < g.nr(); ++i) kr.push_back(i * g.dr());
  for (int j = 0; j < g.nz(); ++j) kz.push_back(j * g.dz());
  kr.push_back(0.0);
  kr.push_back(inst.section.max_range_m);
  kz.push_back(0.0);
  auto G = std::make_shared<TruthGrid>();
  G->r = refine(merge(kr), hr);
  G->z = refine(merge(kz), hz);
  if (G->r.size() < 2 || G->z.size() < 2) throw std::invalid_argument("sim truths: the truth grid needs >= 2 nodes per axis");
  const int nr = static_cast<int>(G->r.size()), nz = static_cast<int>(G->z.size());
  G->mean.resize(nr, nz);
  G->sigma.resize(nr, nz);
  for (int i = 0; i < nr; ++i)
    for (int j = 0; j < nz; ++j) {
      G->mean(i, j) = inst.svp.mean_m_s.at(G->r[i], G->z[j]);
      G->sigma(i, j) = inst.svp.sigma_m_s.at(G->r[i], G->z[j]);
    }
  for (int k = 0; k < model.size(); ++k) {
    G->svp_r.push_back(index_of(G->r, model.svp_range(k)));
    G->svp_z.push_back(index_of(G->z, model.svp_depth(k)));
  }
  G->build_index();
  Sr_ = tl::gaussian_corr_factor(G->r, Lr);
  Sz_ = tl::gaussian_corr_factor(G->z, Lz);
  grid_ = std::move(G);
  noise_sd_ = std::sqrt(inst.svp.noise_variance);
  cache_ = std::make_shared<Cache>();
}

struct TruthSet::Cache {
  std::mutex mu;
  std::unordered_map<int, std::shared_ptr<const TruthField>> map;
  std::deque<int> order;
};

TruthField TruthSet::truth(int t) const { return *shared_truth(t); }

std::shared_ptr<const TruthField> TruthSet::shared_truth(int t) const {
  if (t < 0) throw std::invalid_argument("sim truths: truth index " + std::to_string(t) + ": expected >= 0");
  if (opt_.cache_truths <= 0) return std::make_shared<const TruthField>(draw(t));
  {
    std::lock_guard<std::mutex> lock(cache_->mu);
    const auto it = cache_->map.find(t);
    if (it != cache_->map.end()) return it->second;
  }
  auto f = std::make_shared<const TruthField>(draw(t));
  std::lock_guard<std::mutex> lock(cache_->mu);
  const auto [it, inserted] = cache_->map.emplace(t, f);
  std::shared_ptr<const TruthField> out = it->second;
  if (inserted) {
    cache_->order.push_back(t);
    while (static_cast<int>(cache_->order.size()) > opt_.cache_truths) {
      cache_->map.erase(cache_->order.front());
      cache_->order.pop_front();
    }
  }
  return out;
}

TruthField TruthSet::draw(int t) const {
  std::uint64_t h = splitmix64(opt_.seed ^ 0x5157a11ull);
  h = splitmix64(h ^ static_cast<std::uint64_t>(t + 1));
  std::seed_seq seq{static_cast<std::uint32_t>(h), static_cast<std::uint32_t>(h >> 32)};
  std::mt19937_64 rng(seq);
  std::normal_distribution<double> nd;
  Eigen::MatrixXd Z(Sr_.cols(), Sz_.cols());
  for (Eigen::Index j = 0; j < Z.cols(); ++j)
    for (Eigen::Index i = 0; i < Z.rows(); ++i) Z(i, j) = nd(rng);
  Eigen::MatrixXd X = Sr_ * Z * Sz_.transpose();
  return TruthField(grid_, X.cwiseProduct(grid_->sigma));
}

double TruthSet::noise_at(int t, double r_m, double z_m) const {
  std::uint64_t h = splitmix64(opt_.seed ^ 0x9015eull);
  h = splitmix64(h ^ static_cast<std::uint64_t>(t + 1));
  h = splitmix64(h ^ static_cast<std::uint64_t>(std::llround(r_m * 1000.0)));
  h = splitmix64(h ^ (static_cast<std::uint64_t>(std::llround(z_m * 1000.0)) * 0x100000001b3ull));
  const std::uint64_t h2 = splitmix64(h);
  // Box-Muller with u1 in (0, 1], u2 in [0, 1).
  const double u1 = (static_cast<double>(h >> 11) + 1.0) * 0x1.0p-53;
  const double u2 = static_cast<double>(h2 >> 11) * 0x1.0p-53;
  return noise_sd_ * std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

}  // namespace areabench::sim
