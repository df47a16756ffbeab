// RAM 1.5's standard test problem against RAM's own tl.line.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "areabench/pe/ramio.hpp"

namespace {

const std::string kData = AREABENCH_PE_TEST_DATA;

std::vector<std::pair<double, double>> read_two_columns(const std::string& path) {
  std::ifstream f(path);
  std::vector<std::pair<double, double>> v;
  double r, tl;
  while (f >> r >> tl) v.emplace_back(r, tl);
  return v;
}

TEST(RamStandard, MatchesRamTlLine) {
  const auto run = areabench::pe::run_ram_file(kData + "/ram.in");
  const auto ref = read_two_columns(kData + "/tl_ref.line");
  ASSERT_EQ(ref.size(), 100u);
  ASSERT_EQ(run.result.line_range_m.size(), ref.size());
  double sum = 0.0, worst = 0.0;
  for (std::size_t k = 0; k < ref.size(); ++k) {
    EXPECT_NEAR(run.result.line_range_m[k], ref[k].first, 1e-6);
    const double d = std::abs(run.result.line_tl_db[k] - ref[k].second);
    sum += d;
    worst = std::max(worst, d);
  }
  const double mean = sum / ref.size();
  RecordProperty("mean_abs_dtl_db", std::to_string(mean));
  RecordProperty("max_abs_dtl_db", std::to_string(worst));
  std::printf("RAM standard test: mean |dTL| = %.5f dB, max = %.5f dB\n", mean, worst);
  EXPECT_LE(mean, 0.05);
}

}  // namespace
