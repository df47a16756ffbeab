// Internal: bracketing used for SoundSpeedGrid interpolation (shared by the march and its
// tangent so that both see the same weights).
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace areabench::pe::detail {

// Bracket of x in increasing knots: index i and weight w of knot i+1 (value = (1-w)·v[i] +
// w·v[i+1]); constant extrapolation outside (w = 0 at the end knot).
inline void bracket(const std::vector<double>& knots, double x, std::size_t& i, double& w) {
  if (knots.size() == 1 || x <= knots.front()) {
    i = 0;
    w = 0.0;
    return;
  }
  if (x >= knots.back()) {
    i = knots.size() - 1;
    w = 0.0;
    return;
  }
  i = static_cast<std::size_t>(std::upper_bound(knots.begin(), knots.end(), x) - knots.begin()) - 1;
  w = (x - knots[i]) / (knots[i + 1] - knots[i]);
}

}  // namespace areabench::pe::detail
