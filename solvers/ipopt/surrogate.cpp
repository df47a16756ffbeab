#include "areabench/solvers/surrogate.hpp"

#include <Eigen/Cholesky>
#include <cmath>

#include "areabench/errors.hpp"
#include "areabench/oa/correlation.hpp"

namespace areabench::solvers {

namespace {
// Bilinear σ(r, z) of Field2D::at and its z-derivative (zero where z is clamped to the grid).
void sigma_dz(const Field2D& f, double r, double z, double& s, double& ds) {
  s = f.at(r, z);
  ds = 0;
  if (f.z.size() < 2 || z <= f.z.x.front() || z >= f.z.x.back()) return;
  auto [i, t] = f.r.locate(r);
  auto [j, u] = f.z.locate(z);
  (void)u;
  const int i1 = f.r.size() > 1 ? i + 1 : i;
  const double dz = f.z.x[j + 1] - f.z.x[j];
  ds = ((1 - t) * (f.v(i, j + 1) - f.v(i, j)) + t * (f.v(i1, j + 1) - f.v(i1, j))) / dz;
}
}  // namespace

SvpSurrogate::SvpSurrogate(const Instance& inst, int groups) : inst_(&inst), model_(inst) {
  K_ = groups > 0 ? groups
                  : 2 * static_cast<int>(std::ceil(inst.graph.stage_spacing_m / inst.oa.range_step_m - 1e-9));
  K_ = std::max(1, K_);
}

double SvpSurrogate::value(const std::vector<double>& z, std::vector<double>* grad) const {
  const Instance& I = *inst_;
  const int N = static_cast<int>(z.size()) - 1;
  const double dr = I.graph.stage_spacing_m, h = I.auv.sample_spacing_m();
  const double Rw = I.svp.noise_variance, Lr = I.svp.Lr_m, Lz = I.svp.Lz_m;
  const int m = N * K_ + 1;
  // Super-observations: position, σ, ∂σ/∂z, count, and their derivatives wrt the two waypoints.
  Eigen::VectorXd ra(m), za(m), sa(m), dsa(m), na(m), dn1(m), t(m);
  std::vector<int> seg(m);
  for (int k = 0; k < N; ++k) {
    const double L = std::hypot(dr, z[k + 1] - z[k]);
    for (int g = 0; g < K_; ++g) {
      const int a = k * K_ + g;
      t[a] = (g + 0.5) / K_;
      seg[a] = k;
      ra[a] = (k + t[a]) * dr;
      za[a] = (1 - t[a]) * z[k] + t[a] * z[k + 1];
      na[a] = L / (h * K_);
      dn1[a] = (z[k + 1] - z[k]) / (L * h * K_);  // ∂n/∂z_{k+1} = −∂n/∂z_k
    }
  }
  {
    const int a = m - 1;  // the final waypoint's own sample
    t[a] = 1;
    seg[a] = N - 1;
    ra[a] = N * dr;
    za[a] = z[N];
    na[a] = 1;
    dn1[a] = 0;
  }
  for (int a = 0; a < m; ++a) sigma_dz(I.svp.sigma_m_s, ra[a], za[a], sa[a], dsa[a]);

  const int n = model_.size();
  const Eigen::VectorXd& w = model_.weights();
  const Eigen::VectorXd& si = model_.sigma();
  Eigen::MatrixXd E(m, n);  // E_ai = σ_i ρ_ai, so G_ai = σ_a E_ai
  for (int i = 0; i < n; ++i) {
    const double rr = model_.svp_range(i), zz = model_.svp_depth(i);
    for (int a = 0; a < m; ++a) E(a, i) = si[i] * oa::prior_correlation(ra[a] - rr, za[a] - zz, Lr, Lz);
  }
  Eigen::MatrixXd Rho(m, m);
  for (int b = 0; b < m; ++b)
    for (int a = 0; a < m; ++a) Rho(a, b) = oa::prior_correlation(ra[a] - ra[b], za[a] - za[b], Lr, Lz);
  Eigen::MatrixXd Kd = sa.asDiagonal() * Rho * sa.asDiagonal();
  for (int a = 0; a < m; ++a) Kd(a, a) += Rw / na[a];
  Eigen::LLT<Eigen::MatrixXd> llt(Kd);
  if (llt.info() != Eigen::Success)
    throw NotPositiveDefinite("surrogate Cov(d', d') (Eq. 5.15) is not positive definite (check Rω > 0)");
  const Eigen::MatrixXd G = sa.asDiagonal() * E;
  const Eigen::MatrixXd B = llt.solve(G);
  const double f = (G.cwiseProduct(B) * w).sum();
  if (!grad) return f;

  const Eigen::MatrixXd BW = B * w.asDiagonal();
  const Eigen::MatrixXd P = BW * B.transpose();
  // ∂f/∂z_a and ∂f/∂n_a.
  Eigen::VectorXd dfz(m), dfn(m);
  Eigen::VectorXd svp_z(n);
  for (int i = 0; i < n; ++i) svp_z[i] = model_.svp_depth(i);
  for (int a = 0; a < m; ++a) {
    double s1 = 0, s2 = 0;  // Σ_i w B E and Σ_i w B E (z_a − z_i)
    for (int i = 0; i < n; ++i) {
      const double q = BW(a, i) * E(a, i);
      s1 += q;
      s2 += q * (za[a] - svp_z[i]);
    }
    double p1 = 0, p2 = 0;  // Σ_b P_ab σ_b ρ_ab and Σ_b P_ab σ_b ρ_ab (z_a − z_b)
    for (int b = 0; b < m; ++b) {
      const double q = P(a, b) * sa[b] * Rho(a, b);
      p1 += q;
      p2 += q * (za[a] - za[b]);
    }
    const double c = sa[a] / (Lz * Lz);
    dfz[a] = 2 * (dsa[a] * s1 - c * s2) - 2 * (dsa[a] * p1 - c * p2);
    dfn[a] = P(a, a) * Rw / (na[a] * na[a]);
  }
  grad->assign(N + 1, 0.0);
  for (int a = 0; a < m; ++a) {
    const int k = seg[a];
    if (a == m - 1) {
      (*grad)[N] += dfz[a];
      continue;
    }
    (*grad)[k] += dfz[a] * (1 - t[a]) - dfn[a] * dn1[a];
    (*grad)[k + 1] += dfz[a] * t[a] + dfn[a] * dn1[a];
  }
  return f;
}

}  // namespace areabench::solvers
