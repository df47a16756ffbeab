// Range averaging of intensity, thesis Eq. 5.22:
//   Ir(r0) = ∫ I(r) w(r) dr / ∫ w(r) dr,  w(r) = exp(-(r - r0)² / (α·r0)²),  TLr = -10·log10 Ir.
// Discretisation: both integrals by the rectangle rule on the march ranges r_k = k·dr
// (k = 1..n_steps), so dr cancels and the weights are normalised exactly; the window is
// truncated to |r_k - r0| <= n_sigma·α·r0 and to the march ranges that exist (a window that
// runs past the first or last march range is renormalised over what is left). If no march range
// falls inside the window (α·r0 small against dr, or α = 0), Ir is the linear interpolation of
// I between the two march ranges around r0 — i.e. plain TL.
#pragma once

#include <vector>

namespace areabench::pe {

// Normalised weights (sum 1) of the march ranges k_first .. k_first + weights.size() - 1.
struct RangeWindow {
  int k_first = 1;
  std::vector<double> weights;
};

// Linear interpolation between the march ranges around r0 (plain TL at r0).
// Requires dr <= r0 <= n_steps·dr; throws std::invalid_argument otherwise.
RangeWindow interpolation_window(double r0_m, double dr_m, int n_steps);

// Eq. 5.22 window (see above). alpha >= 0, n_sigma > 0; r0 as for interpolation_window.
RangeWindow range_average_window(double r0_m, double alpha, double n_sigma, double dr_m, int n_steps);

}  // namespace areabench::pe
