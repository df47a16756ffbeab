// lru_cache.hpp (byte cap, least-recently-used eviction, newest entry kept) and the study
// statistics of stats.hpp (Bonett-Wright, paired bootstrap over truths, paired differences).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "areabench/lru_cache.hpp"
#include "areabench/stats.hpp"

namespace areabench {
namespace {

// Every entry is charged 100 payload bytes + the node overhead.
using Cache = LruCache<int, std::string>;
Cache make_cache(std::size_t entries) {
  return Cache(entries * (100 + Cache::kNodeOverhead), [](const int&, const std::string&) { return std::size_t{100}; });
}

TEST(LruCache, CapHoldsAndEvictsLeastRecentlyUsed) {
  Cache c = make_cache(3);
  c.put(1, "a");
  c.put(2, "b");
  c.put(3, "c");
  ASSERT_EQ(c.get(1).value(), "a");  // 1 is now the most recently used; 2 the least
  c.put(4, "d");
  EXPECT_FALSE(c.get(2).has_value());
  EXPECT_EQ(c.get(1).value(), "a");
  EXPECT_EQ(c.get(3).value(), "c");
  EXPECT_EQ(c.get(4).value(), "d");
  const LruCacheStats s = c.stats();
  EXPECT_EQ(s.entries, 3u);
  EXPECT_EQ(s.bytes, 3 * (100 + Cache::kNodeOverhead));
  EXPECT_LE(s.bytes, s.capacity_bytes);
  EXPECT_EQ(s.evictions, 1);
  EXPECT_EQ(s.misses, 1);
  EXPECT_EQ(s.hits, 4);
  for (int k = 10; k < 1000; ++k) {
    c.put(k, std::to_string(k));
    ASSERT_LE(c.stats().bytes, c.capacity_bytes());
    ASSERT_EQ(c.stats().entries, 3u);
  }
  EXPECT_EQ(c.get(999).value(), "999");
  EXPECT_EQ(c.stats().evictions, 1 + 990);
}

TEST(LruCache, ReplacingAKeyRechargesItAndAnOversizedEntryIsKeptAlone) {
  LruCache<int, std::vector<double>> c(1000, [](const int&, const std::vector<double>& v) { return v.size() * sizeof(double); });
  c.put(1, std::vector<double>(10, 1.0));  // 80 + overhead
  c.put(1, std::vector<double>(20, 2.0));  // replaced: charged once, at the new size
  EXPECT_EQ(c.stats().entries, 1u);
  EXPECT_EQ(c.stats().bytes, 160 + decltype(c)::kNodeOverhead);
  EXPECT_EQ(c.get(1).value()[0], 2.0);
  // Larger than the whole cap: everything else goes, the newest stays (so a value just computed
  // can always be read back once).
  c.put(2, std::vector<double>(500, 3.0));
  EXPECT_EQ(c.stats().entries, 1u);
  EXPECT_FALSE(c.get(1).has_value());
  EXPECT_EQ(c.get(2).value().size(), 500u);
  c.put(3, std::vector<double>(1, 4.0));  // the oversized one is evicted as soon as it is not alone
  EXPECT_EQ(c.stats().entries, 1u);
  EXPECT_TRUE(c.get(3).has_value());
  c.clear();
  EXPECT_EQ(c.stats().entries, 0u);
  EXPECT_EQ(c.stats().bytes, 0u);
}

TEST(LruCache, ConcurrentUseKeepsTheCap) {
  Cache c = make_cache(50);
  std::vector<std::thread> th;
  for (int w = 0; w < 4; ++w)
    th.emplace_back([&c, w] {
      for (int k = 0; k < 2000; ++k) {
        const int key = (k * 7 + w) % 300;
        if (auto v = c.get(key)) EXPECT_EQ(*v, std::to_string(key));
        else c.put(key, std::to_string(key));
      }
    });
  for (auto& t : th) t.join();
  const LruCacheStats s = c.stats();
  EXPECT_LE(s.bytes, s.capacity_bytes);
  EXPECT_LE(s.entries, 50u);
  EXPECT_EQ(s.hits + s.misses, 8000);
}

TEST(Stats, BonettWrightMatchesTheFormula) {
  // rho = 0.5, n = 16: var(atanh r) = (1 + 0.125) / 13.
  const CorrelationEstimate e = spearman_bonett_wright(0.5, 16);
  const double sd = std::sqrt(1.125 / 13);
  EXPECT_NEAR(e.std_error, 0.75 * sd, 1e-12);
  EXPECT_NEAR(e.lo, std::tanh(std::atanh(0.5) - 1.96 * sd), 1e-12);
  EXPECT_NEAR(e.hi, std::tanh(std::atanh(0.5) + 1.96 * sd), 1e-12);
  EXPECT_NEAR(e.lo, -0.0273, 1e-3);
  EXPECT_NEAR(e.hi, 0.8097, 1e-3);
  EXPECT_THROW(spearman_bonett_wright(0.5, 3), std::invalid_argument);
}

// a[k][t] = k + u_t: a common truth effect (common random numbers) never changes the ranking, so
// every bootstrap replicate has rho = 1 and the SE is 0; b = -a ranks exactly reversed.
TEST(Stats, BootstrapOverTruthsSeesOnlyWhatChangesTheRanking) {
  const int K = 6, T = 30;
  std::vector<std::vector<double>> a(K, std::vector<double>(T)), b = a, c = a;
  for (int t = 0; t < T; ++t) {
    const double u = 10 * std::sin(1.7 * t);
    for (int k = 0; k < K; ++k) {
      a[k][t] = k + u;
      b[k][t] = -a[k][t];
      c[k][t] = 2 * k + 3 * u;
    }
  }
  const CorrelationEstimate same = spearman_bootstrap_over_truths(a, c, 500, 7);
  EXPECT_DOUBLE_EQ(same.rho, 1.0);
  EXPECT_NEAR(same.std_error, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(same.lo, 1.0);
  const CorrelationEstimate rev = spearman_bootstrap_over_truths(a, b, 500, 7);
  EXPECT_DOUBLE_EQ(rev.rho, -1.0);
  // Independent noise per (candidate, truth) larger than the spacing of the means: the ranking is
  // not resolved, the SE is large and the interval is wide; reproducible for a seed.
  std::vector<std::vector<double>> d = a;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, 3.0);  // SE of a mean 0.55, means 0.05 apart
  for (int k = 0; k < K; ++k)
    for (int t = 0; t < T; ++t) d[k][t] = 0.05 * k + noise(rng);
  const CorrelationEstimate noisy = spearman_bootstrap_over_truths(a, d, 500, 7);
  EXPECT_GT(noisy.std_error, 0.15);
  EXPECT_LT(noisy.lo, noisy.rho);
  EXPECT_GT(noisy.hi, noisy.rho);
  EXPECT_DOUBLE_EQ(spearman_bootstrap_over_truths(a, d, 500, 7).std_error, noisy.std_error);
  // argmin frequency: candidate 0 is always the minimum of a.
  const auto f = bootstrap_argmin_frequency(a, 200, 3);
  EXPECT_DOUBLE_EQ(f[0], 1.0);
  EXPECT_THROW(spearman_bootstrap_over_truths(a, std::vector<std::vector<double>>(K, std::vector<double>(T - 1)), 10, 1),
               std::invalid_argument);
}

TEST(Stats, PairedDifferenceCancelsTheCommonPart) {
  std::vector<double> a{10, 20, 30, 40}, b{9, 19.5, 29, 38.5};  // differences 1, 0.5, 1, 1.5
  const PairedDifference d = paired_difference(a, b);
  EXPECT_DOUBLE_EQ(d.mean, 1.0);
  EXPECT_NEAR(d.std_error, std::sqrt((0 + 0.25 + 0 + 0.25) / 3 / 4), 1e-12);
}

}  // namespace
}  // namespace areabench
