#include "areabench/pe/range_average.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "num.hpp"

namespace areabench::pe {

RangeWindow interpolation_window(double r0, double dr, int n_steps) {
  if (!(dr > 0.0) || n_steps < 1) throw std::invalid_argument("interpolation_window: dr must be > 0 and n_steps >= 1");
  const double r_last = n_steps * dr;
  const double tol = 1e-9 * r_last;
  if (!(r0 >= dr - tol && r0 <= r_last + tol))
    throw std::invalid_argument("receiver range " + detail::num(r0) + " m is outside the march ranges [" + detail::num(dr) +
                                ", " + detail::num(r_last) + "] m");
  RangeWindow w;
  const double x = std::clamp(r0 / dr, 1.0, static_cast<double>(n_steps));
  int k = static_cast<int>(std::floor(x));
  if (k >= n_steps) k = n_steps - 1;
  if (k < 1) k = 1;
  if (n_steps == 1) {
    w.k_first = 1;
    w.weights = {1.0};
    return w;
  }
  const double t = x - k;
  w.k_first = k;
  w.weights = {1.0 - t, t};
  return w;
}

RangeWindow range_average_window(double r0, double alpha, double n_sigma, double dr, int n_steps) {
  if (!(alpha >= 0.0) || !(n_sigma > 0.0))
    throw std::invalid_argument("range_average_window: alpha must be >= 0 and n_sigma > 0");
  RangeWindow interp = interpolation_window(r0, dr, n_steps);
  const double width = alpha * r0;
  if (width <= 0.0) return interp;
  const double half = n_sigma * width;
  const int k_lo = std::max(1, static_cast<int>(std::ceil((r0 - half) / dr)));
  const int k_hi = std::min(n_steps, static_cast<int>(std::floor((r0 + half) / dr)));
  if (k_hi < k_lo) return interp;
  RangeWindow w;
  w.k_first = k_lo;
  w.weights.resize(k_hi - k_lo + 1);
  double sum = 0.0;
  for (int k = k_lo; k <= k_hi; ++k) {
    const double x = (k * dr - r0) / width;
    sum += w.weights[k - k_lo] = std::exp(-x * x);
  }
  for (double& x : w.weights) x /= sum;
  return w;
}

}  // namespace areabench::pe
