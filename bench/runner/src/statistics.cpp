#include "areabench/runner/statistics.hpp"

#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>

namespace areabench::runner::stats {

namespace {

void require_finite(const std::vector<double>& v, const char* who) {
  for (double x : v)
    if (!std::isfinite(x)) throw std::invalid_argument(std::string(who) + ": expected finite values, got " + std::to_string(x));
}

double normal_sf(double z) {  // P(Z > z)
  return boost::math::cdf(boost::math::complement(boost::math::normal(), z));
}
double normal_quantile(double p) { return boost::math::quantile(boost::math::normal(), p); }

// Σ (t³ - t) over groups of tied values of a sorted-or-not sample.
double tie_sum(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  double s = 0;
  for (size_t i = 0; i < v.size();) {
    size_t j = i;
    while (j < v.size() && v[j] == v[i]) ++j;
    const double t = static_cast<double>(j - i);
    s += t * t * t - t;
    i = j;
  }
  return s;
}

// Two-sided p from an exact null distribution given as counts over statistic values 0..max.
double exact_two_sided(const std::vector<double>& counts, double stat) {
  const double total = std::accumulate(counts.begin(), counts.end(), 0.0);
  const int s = static_cast<int>(std::llround(stat * 2)) / 2;  // integer statistics only
  double lower = 0, upper = 0;
  for (int u = 0; u < static_cast<int>(counts.size()); ++u) {
    if (u <= s) lower += counts[u];
    if (u >= s) upper += counts[u];
  }
  return std::min(1.0, 2 * std::min(lower, upper) / total);
}

}  // namespace

double quantile(std::vector<double> v, double q) {
  if (v.empty()) throw std::invalid_argument("quantile: empty sample");
  if (!(q >= 0 && q <= 1)) throw std::invalid_argument("quantile: q must be in [0, 1]");
  require_finite(v, "quantile");
  std::sort(v.begin(), v.end());
  const double h = q * static_cast<double>(v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(h));
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

double median(std::vector<double> v) { return quantile(std::move(v), 0.5); }

std::vector<double> average_ranks(const std::vector<double>& v) {
  std::vector<size_t> idx(v.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::stable_sort(idx.begin(), idx.end(), [&](size_t a, size_t b) { return v[a] < v[b]; });
  std::vector<double> r(v.size());
  for (size_t i = 0; i < idx.size();) {
    size_t j = i;
    while (j < idx.size() && v[idx[j]] == v[idx[i]]) ++j;
    const double avg = (static_cast<double>(i + 1) + static_cast<double>(j)) / 2;
    for (size_t k = i; k < j; ++k) r[idx[k]] = avg;
    i = j;
  }
  return r;
}

Interval bootstrap_ci(const std::vector<double>& v, double alpha, int B, std::uint64_t seed, bool mean) {
  if (v.empty()) throw std::invalid_argument("bootstrap_ci: empty sample");
  if (!(alpha > 0 && alpha < 1)) throw std::invalid_argument("bootstrap_ci: alpha must be in (0, 1)");
  if (B < 100) throw std::invalid_argument("bootstrap_ci: expected at least 100 resamples");
  require_finite(v, "bootstrap_ci");
  if (v.size() == 1) return {v[0], v[0]};
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<size_t> pick(0, v.size() - 1);
  std::vector<double> stat(B), s(v.size());
  for (int b = 0; b < B; ++b) {
    for (auto& x : s) x = v[pick(rng)];
    if (mean) {
      stat[b] = std::accumulate(s.begin(), s.end(), 0.0) / static_cast<double>(s.size());
    } else {
      stat[b] = median(s);
    }
  }
  return {quantile(stat, alpha / 2), quantile(stat, 1 - alpha / 2)};
}

RankTest wilcoxon_signed_rank(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size()) throw std::invalid_argument("wilcoxon_signed_rank: samples of different length");
  require_finite(x, "wilcoxon_signed_rank");
  require_finite(y, "wilcoxon_signed_rank");
  std::vector<double> d, ad;
  for (size_t i = 0; i < x.size(); ++i)
    if (x[i] != y[i]) {
      d.push_back(x[i] - y[i]);
      ad.push_back(std::abs(x[i] - y[i]));
    }
  RankTest t;
  t.n = static_cast<int>(d.size());
  if (t.n == 0) return t;
  const auto r = average_ranks(ad);
  for (size_t i = 0; i < d.size(); ++i)
    if (d[i] > 0) t.statistic += r[i];
  const double ties = tie_sum(ad);
  const double n = t.n;
  if (ties == 0 && t.n <= 50) {
    // counts[w] = number of subsets of {1..n} with sum w.
    const int max = t.n * (t.n + 1) / 2;
    std::vector<double> counts(max + 1, 0.0);
    counts[0] = 1;
    for (int k = 1; k <= t.n; ++k)
      for (int w = max; w >= k; --w) counts[w] += counts[w - k];
    t.exact = true;
    t.p = exact_two_sided(counts, t.statistic);
    return t;
  }
  const double mu = n * (n + 1) / 4;
  const double var = n * (n + 1) * (2 * n + 1) / 24 - ties / 48;
  const double diff = t.statistic - mu;
  const double cc = diff > 0 ? 0.5 : diff < 0 ? -0.5 : 0.0;
  t.z = var > 0 ? (diff - cc) / std::sqrt(var) : 0.0;
  t.p = std::min(1.0, 2 * normal_sf(std::abs(t.z)));
  return t;
}

RankTest mann_whitney_u(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.empty() || y.empty()) throw std::invalid_argument("mann_whitney_u: both samples must be non-empty");
  require_finite(x, "mann_whitney_u");
  require_finite(y, "mann_whitney_u");
  std::vector<double> all(x);
  all.insert(all.end(), y.begin(), y.end());
  const auto r = average_ranks(all);
  const double n1 = static_cast<double>(x.size()), n2 = static_cast<double>(y.size());
  double r1 = 0;
  for (size_t i = 0; i < x.size(); ++i) r1 += r[i];
  RankTest t;
  t.n = static_cast<int>(all.size());
  t.statistic = r1 - n1 * (n1 + 1) / 2;
  const double ties = tie_sum(all);
  if (ties == 0 && t.n <= 60) {
    // Null distribution of U by the recurrence f(u; m, n) = f(u - n; m - 1, n) + f(u; m, n - 1).
    const int m = static_cast<int>(x.size()), k = static_cast<int>(y.size());
    std::vector<std::vector<std::vector<double>>> f(m + 1, std::vector<std::vector<double>>(k + 1));
    for (int a = 0; a <= m; ++a)
      for (int b = 0; b <= k; ++b) {
        f[a][b].assign(a * b + 1, 0.0);
        if (a == 0 || b == 0) {
          f[a][b][0] = 1;
          continue;
        }
        for (int u = 0; u <= a * b; ++u) {
          double c = 0;
          if (u - b >= 0 && u - b <= (a - 1) * b) c += f[a - 1][b][u - b];
          if (u <= a * (b - 1)) c += f[a][b - 1][u];
          f[a][b][u] = c;
        }
      }
    t.exact = true;
    t.p = exact_two_sided(f[m][k], t.statistic);
    return t;
  }
  const double N = n1 + n2;
  const double mu = n1 * n2 / 2;
  const double var = n1 * n2 / 12 * ((N + 1) - ties / (N * (N - 1)));
  const double diff = t.statistic - mu;
  const double cc = diff > 0 ? 0.5 : diff < 0 ? -0.5 : 0.0;
  t.z = var > 0 ? (diff - cc) / std::sqrt(var) : 0.0;
  t.p = std::min(1.0, 2 * normal_sf(std::abs(t.z)));
  return t;
}

std::vector<double> holm_adjust(const std::vector<double>& p) {
  for (double v : p)
    if (!(v >= 0 && v <= 1)) throw std::invalid_argument("holm_adjust: p-values must be in [0, 1]");
  const size_t m = p.size();
  std::vector<size_t> idx(m);
  std::iota(idx.begin(), idx.end(), 0);
  std::stable_sort(idx.begin(), idx.end(), [&](size_t a, size_t b) { return p[a] < p[b]; });
  std::vector<double> out(m);
  double running = 0;
  for (size_t i = 0; i < m; ++i) {
    running = std::max(running, std::min(1.0, static_cast<double>(m - i) * p[idx[i]]));
    out[idx[i]] = running;
  }
  return out;
}

FriedmanResult friedman(const std::vector<std::vector<double>>& data, bool smaller_is_better) {
  FriedmanResult f;
  f.blocks = static_cast<int>(data.size());
  if (f.blocks < 2) throw std::invalid_argument("friedman: expected at least 2 blocks");
  f.treatments = static_cast<int>(data[0].size());
  if (f.treatments < 2) throw std::invalid_argument("friedman: expected at least 2 treatments");
  const double N = f.blocks, k = f.treatments;
  std::vector<double> rank_sum(f.treatments, 0.0);
  double ties = 0;
  for (const auto& row : data) {
    if (static_cast<int>(row.size()) != f.treatments)
      throw std::invalid_argument("friedman: every block needs a value for every treatment");
    require_finite(row, "friedman");
    std::vector<double> v(row);
    if (!smaller_is_better)
      for (auto& x : v) x = -x;
    const auto r = average_ranks(v);
    for (int t = 0; t < f.treatments; ++t) rank_sum[t] += r[t];
    ties += tie_sum(v);
  }
  f.mean_ranks.resize(f.treatments);
  double ss = 0;
  for (int t = 0; t < f.treatments; ++t) {
    f.mean_ranks[t] = rank_sum[t] / N;
    ss += rank_sum[t] * rank_sum[t];
  }
  const double chi2 = 12.0 / (N * k * (k + 1)) * ss - 3 * N * (k + 1);
  const double correction = 1 - ties / (N * (k * k * k - k));
  f.chi2 = correction > 0 ? chi2 / correction : 0.0;
  f.p = f.chi2 > 0 ? boost::math::cdf(boost::math::complement(boost::math::chi_squared(k - 1), f.chi2)) : 1.0;
  const double denom = N * (k - 1) - f.chi2;
  if (denom > 0) {
    f.iman_davenport_f = (N - 1) * f.chi2 / denom;
    f.p_f = f.iman_davenport_f > 0
                ? boost::math::cdf(boost::math::complement(boost::math::fisher_f(k - 1, (k - 1) * (N - 1)), f.iman_davenport_f))
                : 1.0;
  } else {
    f.iman_davenport_f = std::numeric_limits<double>::infinity();
    f.p_f = 0;
  }
  return f;
}

double studentized_range_quantile(int k, double alpha) {
  if (k < 2) throw std::invalid_argument("studentized_range_quantile: expected k >= 2");
  if (!(alpha > 0 && alpha < 1)) throw std::invalid_argument("studentized_range_quantile: alpha must be in (0, 1)");
  // P(range <= q) = k ∫ φ(z) [Φ(z) - Φ(z - q)]^(k-1) dz, composite Simpson on [-9, 9].
  auto cdf = [k](double q) {
    const int n = 2400;
    const double a = -9, b = 9, h = (b - a) / n;
    double s = 0;
    for (int i = 0; i <= n; ++i) {
      const double z = a + i * h;
      const double phi = std::exp(-0.5 * z * z) / std::sqrt(2 * M_PI);
      const double Phi = 0.5 * std::erfc(-z / std::sqrt(2.0)), Phi_q = 0.5 * std::erfc(-(z - q) / std::sqrt(2.0));
      const double g = phi * std::pow(std::max(0.0, Phi - Phi_q), k - 1);
      s += g * (i == 0 || i == n ? 1 : (i % 2 ? 4 : 2));
    }
    return k * s * h / 3;
  };
  double lo = 0, hi = 20;
  for (int it = 0; it < 100 && hi - lo > 1e-11; ++it) {
    const double mid = (lo + hi) / 2;
    (1 - cdf(mid) > alpha ? lo : hi) = mid;
  }
  return (lo + hi) / 2;
}

double nemenyi_cd(int k, int N, double alpha) {
  if (N < 1) throw std::invalid_argument("nemenyi_cd: expected N >= 1");
  return studentized_range_quantile(k, alpha) / std::sqrt(2.0) * std::sqrt(k * (k + 1.0) / (6.0 * N));
}

std::vector<PairwiseResult> friedman_posthoc_holm(const FriedmanResult& f, double alpha) {
  std::vector<PairwiseResult> out;
  const double se = std::sqrt(f.treatments * (f.treatments + 1.0) / (6.0 * f.blocks));
  std::vector<double> ps;
  for (int a = 0; a < f.treatments; ++a)
    for (int b = a + 1; b < f.treatments; ++b) {
      PairwiseResult r;
      r.a = a;
      r.b = b;
      r.z = (f.mean_ranks[a] - f.mean_ranks[b]) / se;
      r.p = std::min(1.0, 2 * normal_sf(std::abs(r.z)));
      ps.push_back(r.p);
      out.push_back(r);
    }
  const auto adj = holm_adjust(ps);
  for (size_t i = 0; i < out.size(); ++i) {
    out[i].p_holm = adj[i];
    out[i].significant = adj[i] < alpha;
  }
  return out;
}

Interval wilson_interval(int successes, int n, double alpha) {
  if (n <= 0 || successes < 0 || successes > n) throw std::invalid_argument("wilson_interval: expected 0 <= successes <= n, n > 0");
  const double z = normal_quantile(1 - alpha / 2), nn = n, ph = successes / nn;
  const double denom = 1 + z * z / nn;
  const double center = (ph + z * z / (2 * nn)) / denom;
  const double half = z * std::sqrt(ph * (1 - ph) / nn + z * z / (4 * nn * nn)) / denom;
  return {std::max(0.0, center - half), std::min(1.0, center + half)};
}

}  // namespace areabench::runner::stats
