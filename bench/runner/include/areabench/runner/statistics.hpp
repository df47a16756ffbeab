#pragma once
// Statistics that decide whether one solver is better than another (issue 14): location with
// bootstrap confidence intervals, paired and unpaired rank tests, multiple-comparison correction,
// the Friedman test with Nemenyi / Holm post-hoc for critical-difference diagrams, and binomial
// proportions with Wilson intervals. Distributions come from Boost.Math; everything else is here.
//
// Conventions: p-values are two-sided unless a name says otherwise; alpha is the family-wise
// level; every function throws std::invalid_argument on input it cannot use (too few values,
// NaN, mismatched lengths), never returns NaN silently.
#include <cstdint>
#include <string>
#include <vector>

namespace areabench::runner::stats {

// Sample quantile, linear interpolation between order statistics (Hyndman & Fan type 7, the
// default of R and numpy). q in [0, 1].
double quantile(std::vector<double> v, double q);
double median(std::vector<double> v);

// Average ranks (1-based) with ties given the mean of the ranks they span.
std::vector<double> average_ranks(const std::vector<double>& v);

struct Interval {
  double lo = 0, hi = 0;
};

// Percentile-bootstrap confidence interval of the median (or of the mean when `mean`), level
// 1 - alpha, B resamples, deterministic in `seed`. With one value the interval is that value.
Interval bootstrap_ci(const std::vector<double>& v, double alpha = 0.05, int B = 2000,
                      std::uint64_t seed = 1, bool mean = false);

struct RankTest {
  double statistic = 0;  // W+ (signed-rank) or U of the first sample (Mann-Whitney)
  double z = 0;          // normal approximation (continuity- and tie-corrected); 0 when exact
  double p = 1;          // two-sided
  int n = 0;             // pairs used (non-zero differences) / total sample size
  bool exact = false;    // p from the exact null distribution (no ties, small n)
};

// Wilcoxon signed-rank test of paired samples x, y (differences d = x - y). Zero differences
// are dropped (Wilcoxon's method), tied |d| get average ranks. Exact null distribution when
// n <= 50 and no ties, else the normal approximation with tie and continuity corrections.
// n = 0 (all pairs equal) gives p = 1.
RankTest wilcoxon_signed_rank(const std::vector<double>& x, const std::vector<double>& y);

// Mann-Whitney U test of independent samples x, y; U = number of pairs (x_i > y_j) + ties/2.
// Exact when n_x + n_y <= 60 and there are no ties, else normal with tie and continuity corrections.
RankTest mann_whitney_u(const std::vector<double>& x, const std::vector<double>& y);

// Holm's step-down adjustment: adjusted p-values (monotone, capped at 1), same order as given.
std::vector<double> holm_adjust(const std::vector<double>& p);

struct FriedmanResult {
  int blocks = 0, treatments = 0;    // N (e.g. instances) and k (solvers)
  std::vector<double> mean_ranks;    // per treatment; rank 1 = best
  double chi2 = 0, p = 1;            // Friedman statistic (tie-corrected), chi-squared(k-1)
  double iman_davenport_f = 0, p_f = 1;  // F = (N-1)chi2/(N(k-1)-chi2), F(k-1, (k-1)(N-1))
};
// Friedman test; data[b][t] = value of treatment t on block b. Ranks within each block, rank 1
// to the best value: the smallest when `smaller_is_better`, else the largest. Needs N >= 2, k >= 2.
FriedmanResult friedman(const std::vector<std::vector<double>>& data, bool smaller_is_better);

// Upper alpha-quantile of the studentized range of k independent N(0,1) variables with
// infinite degrees of freedom (P(range > q) = alpha), by numerical integration.
double studentized_range_quantile(int k, double alpha);
// Nemenyi critical difference of mean ranks: q_alpha(k)/sqrt(2) * sqrt(k(k+1)/(6N)) (Demšar 2006).
double nemenyi_cd(int k, int N, double alpha = 0.05);

struct PairwiseResult {
  int a = 0, b = 0;   // treatment indices, a < b
  double z = 0;       // (R_a - R_b) / sqrt(k(k+1)/(6N))
  double p = 1, p_holm = 1;
  bool significant = false;  // p_holm < alpha
};
// Holm post-hoc after Friedman: every pair of treatments by the rank-difference z statistic.
std::vector<PairwiseResult> friedman_posthoc_holm(const FriedmanResult& f, double alpha = 0.05);

// Wilson score interval of a binomial proportion successes/n at level 1 - alpha.
Interval wilson_interval(int successes, int n, double alpha = 0.05);

}  // namespace areabench::runner::stats
