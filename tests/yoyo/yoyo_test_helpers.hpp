#pragma once
// Shared by the yoyo tests (tests/yoyo).
#include "areabench/solution.hpp"

namespace areabench::test {

// A yoyo_params decision: {p (CTD samples in the |dc/dz| fit), γ (s⁻¹)}.
inline Solution params(double p, double g) {
  Solution s;
  s.params = {p, g};
  return s;
}

}  // namespace areabench::test
