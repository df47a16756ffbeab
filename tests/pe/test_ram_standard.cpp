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

namespace {

// Variants of the standard input: two stability constraints switched off at 10 km, a range
// that is not a multiple of dr, a receiver in the seabed, tl.line decimation.
TEST(RamStandard, VariantsRun) {
  auto in = areabench::pe::read_ram_in(kData + "/ram.in");
  auto& c = in.problem.config;
  c.stability_constraints = 2;
  c.stability_range_m = 10000.0;
  c.max_range_m = 50250.0;
  c.ndr = 4;
  areabench::pe::Solver s(in.problem);
  areabench::pe::OutputRequest req;
  req.ram_grid = true;
  req.receiver_ranges_m = {20000.0, 50500.0};
  req.receiver_depths_m = {50.0, 450.0};
  const auto res = s.run(req);
  ASSERT_EQ(res.line_range_m.size(), 101u);
  EXPECT_DOUBLE_EQ(res.line_range_m.back(), 50500.0);
  EXPECT_EQ(res.grid_tl_db.cols(), 25);
  EXPECT_TRUE(res.tl_db.allFinite());
  EXPECT_GT(res.tl_db(1, 0), res.tl_db(0, 0));  // deep in the absorbing seabed: more loss
  const auto ref = read_two_columns(kData + "/tl_ref.line");
  double sum = 0.0;
  for (std::size_t k = 0; k < ref.size(); ++k) sum += std::abs(res.line_tl_db[k] - ref[k].second);
  std::printf("ns = 2 until 10 km: mean |dTL| vs RAM (ns = 1) %.3f dB\n", sum / ref.size());
  EXPECT_LT(sum / ref.size(), 1.0);
  areabench::pe::OutputRequest dec;
  dec.line_every_ndr = true;
  EXPECT_EQ(s.run(dec).line_range_m.size(), 25u);
}

}  // namespace
