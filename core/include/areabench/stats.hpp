#pragma once
// Small statistics shared by tests, benchmarks and reports.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <random>
#include <stdexcept>
#include <vector>

namespace areabench {

// Spearman rank correlation of two equally long samples: the Pearson correlation of their ranks,
// tied values getting the average of the ranks they span (midranks, as SciPy's spearmanr); 1 when
// b ranks the items exactly as a does, -1 when exactly reversed. NaN when either sample is
// constant (the correlation is undefined) or the lengths differ.
inline std::vector<double> average_ranks(const std::vector<double>& v) {
  std::vector<int> idx(v.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::sort(idx.begin(), idx.end(), [&](int i, int j) { return v[i] < v[j]; });
  std::vector<double> r(v.size());
  for (size_t k = 0; k < idx.size();) {
    size_t e = k + 1;
    while (e < idx.size() && v[idx[e]] == v[idx[k]]) ++e;
    const double mid = (static_cast<double>(k) + static_cast<double>(e - 1)) / 2;
    for (size_t j = k; j < e; ++j) r[idx[j]] = mid;
    k = e;
  }
  return r;
}

inline double spearman_rank_correlation(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size() || a.size() < 2) return std::nan("");
  const auto ra = average_ranks(a), rb = average_ranks(b);
  const double m = (static_cast<double>(a.size()) - 1) / 2;  // midranks keep the mean rank
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    sab += (ra[i] - m) * (rb[i] - m);
    saa += (ra[i] - m) * (ra[i] - m);
    sbb += (rb[i] - m) * (rb[i] - m);
  }
  if (saa == 0 || sbb == 0) return std::nan("");
  return sab / std::sqrt(saa * sbb);
}

// A correlation estimate with its standard error and a 95 % interval.
struct CorrelationEstimate {
  double rho = 0;  // the estimate from the full sample
  double std_error = 0;
  double lo = 0, hi = 0;  // 95 % interval
};

// Bonett & Wright (2000) approximation for Spearman's rho of n pairs: atanh(r) is about normal
// with variance (1 + r^2/2) / (n - 3). std_error is the delta-method sd on the r scale,
// (1 - r^2) sqrt(var); the interval is tanh(atanh r ± 1.96 sd). It treats the n items as a random
// sample of pairs: it does not see the estimation noise of the values themselves. n >= 4.
inline CorrelationEstimate spearman_bonett_wright(double rho, int n) {
  if (n < 4) throw std::invalid_argument("spearman_bonett_wright: needs n >= 4");
  CorrelationEstimate e;
  e.rho = rho;
  const double sd = std::sqrt((1 + rho * rho / 2) / (n - 3));
  const double r = std::clamp(rho, -1 + 1e-15, 1 - 1e-15);
  e.std_error = (1 - rho * rho) * sd;
  e.lo = std::tanh(std::atanh(r) - 1.96 * sd);
  e.hi = std::tanh(std::atanh(r) + 1.96 * sd);
  return e;
}

// Candidate k's estimate is the mean over truths t of a[k][t] (every candidate scored on the
// same T truths: common random numbers). The bootstrap over truths resamples the T truth indices
// with replacement (the same indices for every candidate and both evaluators, which keeps the
// pairing) and recomputes the K means. Replicate b's resample is drawn from mt19937_64(seed) by
// `rng() % T` (portable; bias below 2^-40 for T < 2^24).
inline std::vector<std::vector<int>> bootstrap_truth_indices(int T, int replicates, std::uint64_t seed) {
  if (T < 1 || replicates < 1) throw std::invalid_argument("bootstrap: needs T >= 1 truths and >= 1 replicates");
  std::mt19937_64 rng(seed);
  std::vector<std::vector<int>> out(replicates, std::vector<int>(T));
  for (auto& r : out)
    for (int& i : r) i = static_cast<int>(rng() % static_cast<std::uint64_t>(T));
  return out;
}
inline std::vector<double> resampled_means(const std::vector<std::vector<double>>& a, const std::vector<int>& idx) {
  std::vector<double> m(a.size(), 0.0);
  for (size_t k = 0; k < a.size(); ++k) {
    for (int i : idx) m[k] += a[k].at(static_cast<size_t>(i));
    m[k] /= static_cast<double>(idx.size());
  }
  return m;
}

// Spearman's rho between the candidate means of two evaluators, a[k][t] and b[k][t] on the same
// truths, with the paired bootstrap over truths: std_error is the sd of the replicates' rho, the
// interval their 2.5 and 97.5 percentiles. This is the error of rho caused by the finite number
// of truths (and, inside each truth's value, of realizations). K >= 2, T >= 2.
inline CorrelationEstimate spearman_bootstrap_over_truths(const std::vector<std::vector<double>>& a,
                                                          const std::vector<std::vector<double>>& b, int replicates,
                                                          std::uint64_t seed) {
  if (a.size() != b.size() || a.size() < 2) throw std::invalid_argument("spearman_bootstrap: needs K >= 2 candidates in both");
  const size_t T = a[0].size();
  for (size_t k = 0; k < a.size(); ++k)
    if (a[k].size() != T || b[k].size() != T || T < 2)
      throw std::invalid_argument("spearman_bootstrap: every candidate needs the same T >= 2 truths in both evaluators");
  std::vector<int> all(T);
  std::iota(all.begin(), all.end(), 0);
  CorrelationEstimate e;
  e.rho = spearman_rank_correlation(resampled_means(a, all), resampled_means(b, all));
  std::vector<double> reps;
  reps.reserve(static_cast<size_t>(replicates));
  for (const auto& idx : bootstrap_truth_indices(static_cast<int>(T), replicates, seed))
    reps.push_back(spearman_rank_correlation(resampled_means(a, idx), resampled_means(b, idx)));
  const double mean = std::accumulate(reps.begin(), reps.end(), 0.0) / static_cast<double>(reps.size());
  double ss = 0;
  for (double r : reps) ss += (r - mean) * (r - mean);
  e.std_error = reps.size() > 1 ? std::sqrt(ss / static_cast<double>(reps.size() - 1)) : 0.0;
  std::sort(reps.begin(), reps.end());
  auto pct = [&](double q) {
    const double x = q * static_cast<double>(reps.size() - 1);
    const size_t i = static_cast<size_t>(std::floor(x));
    const size_t j = std::min(i + 1, reps.size() - 1);
    return reps[i] + (x - static_cast<double>(i)) * (reps[j] - reps[i]);
  };
  e.lo = pct(0.025);
  e.hi = pct(0.975);
  return e;
}

// Fraction of bootstrap replicates (over truths, as above) in which candidate k has the smallest
// mean: how well the argmin of the K means is resolved by T truths.
inline std::vector<double> bootstrap_argmin_frequency(const std::vector<std::vector<double>>& a, int replicates,
                                                      std::uint64_t seed) {
  if (a.empty() || a[0].empty()) throw std::invalid_argument("bootstrap_argmin_frequency: no candidates or truths");
  std::vector<double> f(a.size(), 0.0);
  const auto reps = bootstrap_truth_indices(static_cast<int>(a[0].size()), replicates, seed);
  for (const auto& idx : reps) {
    const auto m = resampled_means(a, idx);
    f[static_cast<size_t>(std::min_element(m.begin(), m.end()) - m.begin())] += 1.0;
  }
  for (double& x : f) x /= static_cast<double>(reps.size());
  return f;
}

// Mean and standard error of the paired difference a[t] - b[t] over truths (common random
// numbers: the truth-to-truth variation common to both cancels). T >= 2.
struct PairedDifference {
  double mean = 0, std_error = 0;
};
inline PairedDifference paired_difference(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size() || a.size() < 2)
    throw std::invalid_argument("paired_difference: needs two samples of equal size >= 2");
  const double n = static_cast<double>(a.size());
  PairedDifference d;
  for (size_t i = 0; i < a.size(); ++i) d.mean += (a[i] - b[i]) / n;
  double ss = 0;
  for (size_t i = 0; i < a.size(); ++i) ss += (a[i] - b[i] - d.mean) * (a[i] - b[i] - d.mean);
  d.std_error = std::sqrt(ss / (n - 1) / n);
  return d;
}

}  // namespace areabench
