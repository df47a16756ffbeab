#pragma once
// The prior correlation of the SVP error (thesis Eq. 5.16), the one definition every model uses
// (OA, the look-back kernel, the linear and Monte-Carlo TL, the Ipopt surrogate, the simulated
// truths): separable Gaussian in range and depth,
//   rho(dr, dz) = exp(-((dr/Lr)^2 + (dz/Lz)^2) / 2) = rho1(dr, Lr) * rho1(dz, Lz),
// dr, dz and the correlation lengths Lr, Lz in metres (svp.Lr_m, svp.Lz_m). Inline: hot loops
// call it directly or tabulate rho1 at the grid offsets.
#include <cmath>

#include "areabench/instance.hpp"

namespace areabench::oa {

// One factor of Eq. 5.16: the correlation at offset d (m) along an axis of length scale L (m).
inline double prior_correlation_1d(double d, double L) {
  const double x = d / L;
  return std::exp(-0.5 * x * x);
}

// Eq. 5.16 at offsets (dr, dz), metres.
inline double prior_correlation(double dr, double dz, double Lr, double Lz) {
  const double x = dr / Lr, y = dz / Lz;
  return std::exp(-0.5 * (x * x + y * y));
}
inline double prior_correlation(double dr, double dz, const SvpPrior& p) {
  return prior_correlation(dr, dz, p.Lr_m, p.Lz_m);
}

}  // namespace areabench::oa
