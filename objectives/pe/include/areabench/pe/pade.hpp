// Padé coefficients of the split-step Padé propagator (Collins, JASA 93 (1993) 1736) and of
// Collins' self-starter operator (JASA 92 (1992) 2069), as RAM 1.5's epade computes them.
#pragma once

#include <complex>
#include <vector>

namespace areabench::pe {

using cplx = std::complex<double>;

enum class PadeKind {
  // g(X) = exp(i·k0·dr·(sqrt(1+X) - 1)): one range step of the envelope u, p = u·e^{i k0 r}.
  kPropagator,
  // g(X) = (1-X)^2 (1+X)^{-1/4} exp(i·k0·dr·(sqrt(1+X) - 1)): self-starter (RAM selfs).
  kSelfStarter,
};

// g(X) ≈ Π_{j<np} (1 + num[j]·X) / (1 + den[j]·X)   (RAM's pd1, pd2).
struct PadeCoefficients {
  std::vector<cplx> num;
  std::vector<cplx> den;
};

// [np/np] Padé approximant of g matched to order 2·np at X = 0; with ns >= 1 (ns >= 2) the last
// (last two) accuracy conditions are replaced by numerator zeros at X = -3 (and X = -1.5), which
// annihilate evanescent modes (RAM's stability constraints).
// np in 1..kMaxPadeTerms, ns in 0..2, k0·dr > 0; throws std::invalid_argument otherwise and
// std::runtime_error if the Padé system is singular.
PadeCoefficients pade_coefficients(int np, int ns, PadeKind kind, double k0, double dr);

}  // namespace areabench::pe
