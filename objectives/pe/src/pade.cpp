#include "areabench/pe/pade.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>
#include <string>

#include "areabench/errors.hpp"
#include "areabench/pe/input.hpp"

namespace areabench::pe {
namespace {

// Roots of c[0] + c[1] x + ... + c[m] x^m via the companion matrix, Newton-polished.
std::vector<cplx> polynomial_roots(const std::vector<cplx>& c) {
  const int m = static_cast<int>(c.size()) - 1;
  if (std::abs(c[m]) == 0.0) throw NumericalError("pade_coefficients: degenerate Padé polynomial");
  Eigen::MatrixXcd comp = Eigen::MatrixXcd::Zero(m, m);
  for (int i = 1; i < m; ++i) comp(i, i - 1) = 1.0;
  for (int i = 0; i < m; ++i) comp(i, m - 1) = -c[i] / c[m];
  Eigen::ComplexEigenSolver<Eigen::MatrixXcd> es(comp, false);
  if (es.info() != Eigen::Success) throw NumericalError("pade_coefficients: root finder failed");
  std::vector<cplx> roots(m);
  for (int k = 0; k < m; ++k) {
    cplx x = es.eigenvalues()[k];
    for (int it = 0; it < 3; ++it) {
      cplx p = c[m], dp = 0.0;
      for (int i = m - 1; i >= 0; --i) {
        dp = dp * x + p;
        p = p * x + c[i];
      }
      if (std::abs(dp) == 0.0) break;
      const cplx dx = p / dp;
      x -= dx;
      if (std::abs(dx) <= 1e-15 * std::abs(x)) break;
    }
    roots[k] = x;
  }
  return roots;
}

}  // namespace

PadeCoefficients pade_coefficients(int np, int ns, PadeKind kind, double k0, double dr) {
  if (np < 1 || np > kMaxPadeTerms)
    throw std::invalid_argument("pade_coefficients: np = " + std::to_string(np) + ", expected 1.." +
                                std::to_string(kMaxPadeTerms));
  if (ns < 0 || ns > 2) throw std::invalid_argument("pade_coefficients: ns = " + std::to_string(ns) + ", expected 0, 1 or 2");
  const double sig = k0 * dr;
  if (!(sig > 0.0) || !std::isfinite(sig)) throw std::invalid_argument("pade_coefficients: k0*dr must be finite and > 0");
  const int n = 2 * np;
  const double nu = kind == PadeKind::kSelfStarter ? 1.0 : 0.0;
  const double alp = kind == PadeKind::kSelfStarter ? -0.25 : 0.0;

  std::vector<double> fact(n + 1, 1.0);
  for (int i = 1; i <= n; ++i) fact[i] = fact[i - 1] * i;
  std::vector<std::vector<double>> binom(n + 1, std::vector<double>(n + 1, 0.0));
  for (int i = 0; i <= n; ++i) {
    binom[i][0] = binom[i][i] = 1.0;
    for (int j = 1; j < i; ++j) binom[i][j] = binom[i - 1][j - 1] + binom[i - 1][j];
  }

  // h = log g = i·sig·(sqrt(1+x)-1) + alp·ln(1+x) + 2·nu·ln(1-x); dh[k] = h^(k)(0).
  std::vector<cplx> dh(n + 1, 0.0);
  cplx d1 = cplx(0.0, sig);
  for (int k = 1; k <= n; ++k) {
    d1 *= 0.5 - (k - 1);
    const double sign = (k % 2 == 1) ? 1.0 : -1.0;
    dh[k] = d1 + alp * sign * fact[k - 1] - 2.0 * nu * fact[k - 1];
  }
  // dg[k] = g^(k)(0) from g' = h' g (Faà di Bruno recursion).
  std::vector<cplx> dg(n + 1, 0.0);
  dg[0] = 1.0;
  for (int k = 1; k <= n; ++k)
    for (int j = 1; j <= k; ++j) dg[k] += binom[k - 1][j - 1] * dh[j] * dg[k - j];

  // Unknowns x[2(j-1)] = a_j (numerator), x[2(j-1)+1] = b_j (denominator), j = 1..np.
  // Row i (1..n): d^i/dx^i [P - g·Q](0) = 0  ->  i!·a_i - Σ_j C(i,j)·j!·g^(i-j)·b_j = g^(i).
  Eigen::MatrixXcd a = Eigen::MatrixXcd::Zero(n, n);
  Eigen::VectorXcd b(n);
  for (int i = 1; i <= n; ++i) {
    b(i - 1) = dg[i];
    if (i <= np) a(i - 1, 2 * (i - 1)) = fact[i];
    for (int j = 1; j <= std::min(i, np); ++j) a(i - 1, 2 * (j - 1) + 1) = -binom[i][j] * fact[j] * dg[i - j];
  }
  // Stability constraints: P(z1) = 0 replaces the highest-order accuracy conditions.
  const double zeros[2] = {-3.0, -1.5};
  for (int c = 0; c < ns; ++c) {
    const int row = n - 1 - c;
    a.row(row).setZero();
    b(row) = -1.0;
    for (int j = 1; j <= np; ++j) a(row, 2 * (j - 1)) = std::pow(zeros[c], j);
  }
  // Partial pivoting as RAM's gauss: the columns scale like sig^k, so a rank test is meaningless.
  const Eigen::VectorXcd x = a.partialPivLu().solve(b);
  if (!x.allFinite()) throw NumericalError("pade_coefficients: singular Padé system");

  PadeCoefficients out;
  for (int part = 0; part < 2; ++part) {
    std::vector<cplx> poly(np + 1);
    poly[0] = 1.0;
    for (int j = 1; j <= np; ++j) poly[j] = x(2 * (j - 1) + part);
    std::vector<cplx> roots = polynomial_roots(poly);
    auto& dst = part == 0 ? out.num : out.den;
    dst.resize(np);
    for (int j = 0; j < np; ++j) dst[j] = -1.0 / roots[j];
  }
  return out;
}

}  // namespace areabench::pe
