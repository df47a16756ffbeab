#pragma once
// A smooth surrogate of the SVP-variance reduction (Eq. 5.19) for continuous depths, for
// gradient-based solvers (Ipopt). The shared objective snaps every CTD sample to its nearest OA
// node (Eq. 5.6), so it is piecewise constant in the waypoint depths; the surrogate keeps the
// samples at their true positions instead and groups them: segment k is cut into K equal pieces
// (in range), each piece is one super-observation at the mean position of its samples (the
// piece's midpoint, the samples being equally spaced) carrying n = L_k / (h K) samples, L_k the
// segment length and h = v·dt the sample spacing, so its noise variance is Rω / n (the count is
// relaxed to a real number to keep it smooth); the final waypoint adds one sample with noise Rω.
// Prior covariances follow Eq. 5.14-5.18 with σ(r, z) = the instance's bilinear σ field
// (instance.svp.sigma_m_s.at) and the Gaussian correlation of Eq. 5.16 (Lr, Lz), and the value is
// Σ_i w_i UR_ii over the active SVP points with the OA model's weights w_i, (m/s)²·m².
//
// The gradient is analytic: with K = Cov(d,d), G = Cov(d,c1), B = K⁻¹G, P = B W Bᵀ,
//   ∂f/∂z_a = 2 Σ_i w_i B_ai ∂G_ai/∂z_a − 2 Σ_b P_ab ∂S_ab/∂z_a,   ∂f/∂n_a = P_aa Rω / n_a²,
// chained to the waypoints through z_a = (1−t) z_k + t z_{k+1} and n_a(L_k). σ is bilinear, so
// the gradient jumps across SVP grid lines (the surrogate is C⁰ there, smooth elsewhere).
// Failure mode: throws NotPositiveDefinite if Cov(d,d) is not positive definite (Rω <= 0).
#include <vector>

#include "areabench/instance.hpp"
#include "areabench/oa/oa.hpp"

namespace areabench::solvers {

class SvpSurrogate {
 public:
  // groups = K per segment; 0 picks 2·ceil(Δr / OA range step).
  SvpSurrogate(const Instance& inst, int groups = 0);
  int groups() const { return K_; }
  // f(z0..zN), (m/s)²·m² (or (m/s)² with uniform weights). grad, if given, gets ∂f/∂z_k for
  // k = 0..N, (m/s)²·m²/m.
  double value(const std::vector<double>& z, std::vector<double>* grad = nullptr) const;

 private:
  const Instance* inst_;
  oa::OaModel model_;
  int K_ = 1;
};

}  // namespace areabench::solvers
