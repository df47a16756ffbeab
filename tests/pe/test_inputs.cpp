// Input validation, ram.in parsing errors, writers, 2-D water fields and range averaging.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include "areabench/pe/pade.hpp"
#include "areabench/pe/range_average.hpp"
#include "areabench/errors.hpp"
#include "areabench/pe/ramio.hpp"
#include "areabench/pe/solver.hpp"

namespace pe = areabench::pe;

namespace {

const std::string kData = AREABENCH_PE_TEST_DATA;

pe::Problem good_problem() {
  pe::Problem p;
  auto& c = p.config;
  c.frequency_hz = 50.0;
  c.source_depth_m = 50.0;
  c.receiver_depth_m = 50.0;
  c.max_range_m = 5000.0;
  c.dr_m = 100.0;
  c.max_depth_m = 400.0;
  c.dz_m = 1.0;
  c.plot_max_depth_m = 200.0;
  c.c0_mps = 1500.0;
  c.pade_terms = 6;
  c.stability_constraints = 1;
  p.environment.bathymetry = {{0.0, 150.0}, {5000.0, 120.0}};
  pe::RangeProfiles s;
  s.water_c = {{0.0, 1510.0}, {50.0, 1500.0}, {150.0, 1495.0}};
  s.seabed_c = {{0.0, 1650.0}};
  s.seabed_rho = {{0.0, 1.6}};
  s.seabed_attn = pe::ram_absorbing_layer(0.3, 250.0, 380.0);
  p.environment.profiles = {s};
  return p;
}

// Expects std::invalid_argument whose message contains every fragment.
void expect_invalid(const pe::Problem& p, std::initializer_list<const char*> fragments) {
  try {
    pe::validate(p);
    FAIL() << "no exception; expected one mentioning " << *fragments.begin();
  } catch (const std::invalid_argument& e) {
    for (const char* f : fragments) EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what();
  }
}

TEST(Validation, GoodProblemPasses) { EXPECT_NO_THROW(pe::validate(good_problem())); }

TEST(Validation, BadScalarsNameTheField) {
  auto p = good_problem();
  p.config.frequency_hz = 0.0;
  expect_invalid(p, {"Config.frequency_hz", "> 0"});
  p = good_problem();
  p.config.dr_m = -1.0;
  expect_invalid(p, {"Config.dr_m"});
  p = good_problem();
  p.config.dz_m = 0.0;
  expect_invalid(p, {"Config.dz_m"});
  p = good_problem();
  p.config.frequency_hz = 1000.0;  // lambda = 1.5 m, dz = 1 m
  expect_invalid(p, {"Config.dz_m", "lambda_min"});
  p = good_problem();
  p.config.pade_terms = 0;
  expect_invalid(p, {"Config.pade_terms", "1..10"});
  p.config.pade_terms = 11;
  expect_invalid(p, {"Config.pade_terms"});
  p = good_problem();
  p.config.stability_constraints = 3;
  expect_invalid(p, {"Config.stability_constraints"});
  p = good_problem();
  p.config.pade_terms = 1;
  p.config.stability_constraints = 2;
  expect_invalid(p, {"Config.stability_constraints", "<= pade_terms"});
  p = good_problem();
  p.config.max_range_m = 10.0;
  expect_invalid(p, {"Config.max_range_m", ">= dr_m"});
  p = good_problem();
  p.config.ndr = 0;
  expect_invalid(p, {"Config.ndr"});
}

TEST(Validation, SourceAndReceiverPlacement) {
  auto p = good_problem();
  // RAM 1.5 runs a source in the seabed and one shallower than dz: both are valid inputs.
  p.config.source_depth_m = 160.0;
  EXPECT_NO_THROW(validate(p));
  p.config.source_depth_m = 0.5 * p.config.dz_m;
  EXPECT_NO_THROW(validate(p));
  p.config.source_depth_m = 0.0;
  expect_invalid(p, {"Config.source_depth_m", "below the surface"});
  p = good_problem();
  p.environment.bathymetry = {{0.0, 150.0}, {5000.0, 0.0}};  // a wedge reaching the shore
  EXPECT_NO_THROW(validate(p));
  p.environment.bathymetry = {{0.0, 150.0}, {5000.0, -1.0}};
  expect_invalid(p, {"Environment.bathymetry[1].depth_m", ">= 0 m"});
  p = good_problem();
  p.environment.bathymetry = {{0.0, 1000.0}};
  p.config.source_depth_m = 399.5;
  expect_invalid(p, {"Config.source_depth_m", "inside the grid"});
  p = good_problem();
  p.config.receiver_depth_m = 500.0;
  expect_invalid(p, {"Config.receiver_depth_m", "inside the grid"});
}

TEST(Validation, EnvironmentTables) {
  auto p = good_problem();
  p.environment.bathymetry.clear();
  expect_invalid(p, {"Environment.bathymetry"});
  p = good_problem();
  p.environment.bathymetry = {{0.0, 150.0}, {0.0, 120.0}};
  expect_invalid(p, {"Environment.bathymetry[1].range_m", "strictly increasing"});
  p = good_problem();
  p.environment.profiles[0].water_c = {{0.0, 1500.0}, {0.0, 1490.0}};
  expect_invalid(p, {"profiles[0].water_c[1].z_m", "strictly increasing"});
  p = good_problem();
  p.environment.profiles[0].seabed_rho = {{0.0, 0.0}};
  expect_invalid(p, {"seabed_rho[0].value", "> 0"});
  p = good_problem();
  p.environment.profiles[0].seabed_attn = {{0.0, -1.0}};
  expect_invalid(p, {"seabed_attn[0].value", ">= 0"});
  p = good_problem();
  p.environment.profiles[0].seabed_c.clear();
  expect_invalid(p, {"seabed_c", "at least one"});
  p = good_problem();
  p.environment.profiles[0].range_m = 10.0;
  expect_invalid(p, {"profiles[0].range_m", "0 for the first set"});
  p = good_problem();
  pe::SoundSpeedGrid g{{0.0, 1000.0}, {0.0, 100.0}, {1500.0, 1500.0, 1500.0}};
  p.environment.water_field = g;
  expect_invalid(p, {"SoundSpeedGrid.c_mps.size()"});
  g.c_mps = {1500.0, -3.0, 1500.0, 1500.0};
  p.environment.water_field = g;
  expect_invalid(p, {"SoundSpeedGrid.c_mps[1]"});
}

TEST(Validation, RunRequestAndPade) {
  pe::Solver s(good_problem());
  pe::OutputRequest req;
  req.receiver_ranges_m = {50.0};
  req.receiver_depths_m = {10.0};
  EXPECT_THROW(s.run(req), std::invalid_argument);
  req.receiver_ranges_m = {1000.0};
  req.receiver_depths_m = {1000.0};
  EXPECT_THROW(s.run(req), std::invalid_argument);
  EXPECT_THROW(pe::pade_coefficients(0, 0, pe::PadeKind::kPropagator, 0.2, 10.0), std::invalid_argument);
  EXPECT_THROW(pe::pade_coefficients(4, 3, pe::PadeKind::kPropagator, 0.2, 10.0), std::invalid_argument);
  EXPECT_THROW(pe::pade_coefficients(4, 0, pe::PadeKind::kPropagator, 0.2, -1.0), std::invalid_argument);
}

// The product form reproduces exp(i σ (sqrt(1+X) - 1)) for propagating X (-1 < X < 0).
TEST(Pade, ApproximatesPropagator) {
  const double k0 = 2.0 * M_PI * 100.0 / 1500.0, dr = 10.0;
  const auto pc = pe::pade_coefficients(8, 0, pe::PadeKind::kPropagator, k0, dr);
  for (double x : {-0.05, -0.2, -0.5}) {
    std::complex<double> g = 1.0;
    for (int j = 0; j < 8; ++j) g *= (1.0 + pc.num[j] * x) / (1.0 + pc.den[j] * x);
    const auto exact = std::exp(std::complex<double>(0.0, k0 * dr * (std::sqrt(1.0 + x) - 1.0)));
    EXPECT_LT(std::abs(g - exact), 1e-6) << "X = " << x;
  }
  const auto st = pe::pade_coefficients(4, 1, pe::PadeKind::kPropagator, k0, dr);
  std::complex<double> g3 = 1.0;
  for (int j = 0; j < 4; ++j) g3 *= 1.0 + st.num[j] * -3.0;
  EXPECT_LT(std::abs(g3), 1e-9);  // stability constraint: numerator zero at X = -3
}

void expect_parse_error(const std::string& text, std::initializer_list<const char*> fragments) {
  std::istringstream in(text);
  try {
    pe::parse_ram_in(in, "bad.in");
    FAIL() << "no exception";
  } catch (const pe::RamFormatError& e) {
    for (const char* f : fragments) EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what();
  }
}

const char* kHeader =
    "title\n50 50 50\n5000 100 1\n400 1 2 200\n1500 6 1 0\n0 150\n-1 -1\n0 1500\n-1 -1\n"
    "0 1700\n-1 -1\n0 1.5\n-1 -1\n0 0.5\n300 0.5\n390 10\n-1 -1\n";

TEST(RamIo, ParsesStandardFileWithRangeUpdate) {
  const pe::RamInput in = pe::read_ram_in(kData + "/ram.in");
  EXPECT_EQ(in.title, "ram1.5 test problem");
  EXPECT_EQ(in.problem.config.pade_terms, 8);
  EXPECT_EQ(in.problem.environment.bathymetry.size(), 2u);
  ASSERT_EQ(in.problem.environment.profiles.size(), 2u);
  EXPECT_DOUBLE_EQ(in.problem.environment.profiles[1].range_m, 25000.0);
  EXPECT_DOUBLE_EQ(in.problem.environment.profiles[1].water_c.front().value, 1530.0);
  std::istringstream ok(kHeader);
  EXPECT_NO_THROW(pe::parse_ram_in(ok, "ok.in"));
}

TEST(RamIo, ErrorsNameFileLineAndExpectation) {
  expect_parse_error("title\n50 abc 50\n", {"bad.in:2:", "freq, zs, zr", "abc"});
  expect_parse_error("title\n50 50 50\n5000 100 1.5\n", {"bad.in:3:", "integer for ndr"});
  expect_parse_error("title\n50 50 50\n5000 100 1\n400 1 2 200\n1500 6 1 0\n0 150\n",
                     {"bad.in:", "rb, zb", "end of file"});
  std::string t = kHeader;
  t += "2000\n0 1500\n10 1490\n5 1480\n";
  expect_parse_error(t, {"bad.in:21:", "strictly increasing"});
  std::string v = kHeader;
  v.replace(v.find("50 50 50"), 8, "50 500 50");
  expect_parse_error(v, {"bad.in: ", "Config.source_depth_m"});
  EXPECT_THROW(pe::read_ram_in("/nonexistent/ram.in"), pe::RamFormatError);
}

// Every field of ram.in has a physical range, checked as it is read (objectives/pe/README.md).
TEST(RamIo, PhysicalRangesNameTheLineAndTheField) {
  struct C {
    const char* from;
    const char* to;
    const char* line;
    const char* field;
  };
  for (const C& c : std::vector<C>{{"50 50 50\n", "1e-300 50 50\n", "bad.in:2:", "freq = 1e-300"},
                                   {"50 50 50\n", "2e5 50 50\n", "bad.in:2:", "freq = 200000"},
                                   {"50 50 50\n", "50 -1 50\n", "bad.in:2:", "zs = -1"},
                                   {"50 50 50\n", "50 50 1e308\n", "bad.in:2:", "zr = 1e+308"},
                                   {"5000 100 1\n", "1e308 100 1\n", "bad.in:3:", "rmax = 1e+308"},
                                   {"400 1 2 200\n", "1e9 1 2 200\n", "bad.in:4:", "zmax = 1000000000"},
                                   {"1500 6 1 0\n", "300 6 1 0\n", "bad.in:5:", "c0 = 300"},
                                   {"1500 6 1 0\n", "1500 6 1 -5\n", "bad.in:5:", "rs = -5"},
                                   {"0 150\n", "0 1e308\n", "bad.in:6:", "zb = 1e+308"},
                                   {"0 1500\n", "0 1e308\n", "bad.in:8:", "cw = 1e+308"},
                                   {"0 1500\n", "0 1.5\n", "bad.in:8:", "cw = 1.5"},
                                   {"0 1700\n", "0 1e308\n", "bad.in:10:", "cb = 1e+308"},
                                   {"0 1.5\n", "0 1e308\n", "bad.in:12:", "rhob = 1e+308"},
                                   {"0 1.5\n", "0 0.001\n", "bad.in:12:", "rhob = 0.001"},
                                   {"0 0.5\n", "0 1e308\n", "bad.in:14:", "attn = 1e+308"},
                                   {"0 0.5\n", "0 -1\n", "bad.in:14:", "attn = -1"},
                                   {"0 0.5\n", "1e308 0.5\n", "bad.in:14:", "attn profile depth z = 1e+308"}}) {
    std::string t = kHeader;
    const auto at = t.find(c.from);
    ASSERT_NE(at, std::string::npos) << c.from;
    t.replace(at, std::string(c.from).size(), c.to);
    expect_parse_error(t, {c.line, c.field, "expected a value in"});
  }
}

// Last guard: a non-finite TL never reaches tl.line / tl.grid; nothing is written.
TEST(RamIo, WritersRefuseNonFiniteTl) {
  auto run = pe::run_ram_file(kData + "/ram.in");
  const auto dir = std::filesystem::temp_directory_path() / "areabench_pe_test_nan";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string line = (dir / "tl.line").string(), grid = (dir / "tl.grid").string();
  run.result.line_tl_db[3] = std::nan("");
  try {
    pe::write_tl_line(line, run.result);
    FAIL() << "no exception";
  } catch (const areabench::NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("tl.line TL at range"), std::string::npos) << e.what();
  }
  run.result.grid_tl_db(2, 5) = INFINITY;
  EXPECT_THROW(pe::write_tl_grid(grid, run.result), areabench::NumericalError);
  EXPECT_TRUE(std::filesystem::is_empty(dir));
  std::filesystem::remove_all(dir);
}

TEST(RamIo, AtomicWritersRoundTrip) {
  const auto run = pe::run_ram_file(kData + "/ram.in");
  const auto dir = std::filesystem::temp_directory_path() / "areabench_pe_test_out";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string line = (dir / "tl.line").string(), grid = (dir / "tl.grid").string();
  std::ofstream(line) << "old contents\n";
  pe::write_tl_line(line, run.result);
  pe::write_tl_grid(grid, run.result);
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 2);  // no temporaries left behind
  std::ifstream lf(line);
  double r, tl;
  std::size_t k = 0;
  while (lf >> r >> tl) {
    ASSERT_LT(k, run.result.line_tl_db.size());
    EXPECT_NEAR(r, run.result.line_range_m[k], 1e-6);
    EXPECT_NEAR(tl, run.result.line_tl_db[k], 1e-6);
    ++k;
  }
  EXPECT_EQ(k, run.result.line_tl_db.size());
  std::ifstream gf(grid);
  std::string comment;
  std::getline(gf, comment);
  std::size_t nr, nd;
  gf >> nr >> nd;
  EXPECT_EQ(nr, 100u);  // ndr = 1
  EXPECT_EQ(nd, 124u);  // ndz = 2, zmplt = 500, dz = 2: I = 2, 4, .., 248
  EXPECT_THROW(pe::write_tl_line("/nonexistent_dir/tl.line", run.result), std::runtime_error);
}

// A range-independent 2-D field equal to the profile gives the profile result (field nodes on
// grid points, so RAM's snapping and bilinear interpolation agree).
TEST(WaterField, GridAndCallableMatchProfiles) {
  pe::Problem p = good_problem();
  pe::OutputRequest req;
  for (double r = 1000.0; r <= 5000.0; r += 500.0) req.receiver_ranges_m.push_back(r);
  req.receiver_depths_m = {20.0, 80.0};
  const pe::Result ref = pe::Solver(p).run(req);

  pe::SoundSpeedGrid g;
  g.ranges_m = {0.0, 2500.0, 6000.0};
  g.depths_m = {0.0, 50.0, 150.0};
  for (int i = 0; i < 3; ++i) g.c_mps.insert(g.c_mps.end(), {1510.0, 1500.0, 1495.0});
  pe::Problem pg = p;
  pg.environment.water_field = g;
  const pe::Result rg = pe::Solver(pg).run(req);
  EXPECT_LT((rg.tl_db - ref.tl_db).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT(std::abs(rg.line_tl_db.back() - ref.line_tl_db.back()), 1e-8);

  pe::Problem pf = p;
  pf.environment.water_field = pe::SoundSpeedFunction([](double, double z) {
    return z <= 50.0 ? 1510.0 - 0.2 * z : (z <= 150.0 ? 1500.0 - 0.05 * (z - 50.0) : 1495.0);
  });
  const pe::Result rf = pe::Solver(pf).run(req);
  EXPECT_LT((rf.tl_db - ref.tl_db).cwiseAbs().maxCoeff(), 1e-8);

  // set_water_grid_values changes the answer and can be reset.
  pe::Solver s(pg);
  std::vector<double> c2 = g.c_mps;
  for (double& c : c2) c += 5.0;
  s.set_water_grid_values(c2);
  EXPECT_GT((s.run(req).tl_db - ref.tl_db).cwiseAbs().maxCoeff(), 0.1);
  s.set_water_grid_values(g.c_mps);
  EXPECT_LT((s.run(req).tl_db - ref.tl_db).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_THROW(s.set_water_grid_values(std::vector<double>(3, 1500.0)), std::invalid_argument);
}

TEST(RangeAverage, WindowAndTlr) {
  const auto w = pe::range_average_window(5000.0, 0.1, 3.0, 10.0, 1000);
  double sum = 0.0;
  for (double x : w.weights) sum += x;
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_EQ(w.k_first, 350);                        // 5000 - 1500 m
  EXPECT_EQ(w.weights.size(), 301u);                // 3500..6500 m
  EXPECT_NEAR(w.weights.front(), w.weights.back(), 1e-15);
  const auto wi = pe::range_average_window(5005.0, 0.0, 3.0, 10.0, 1000);
  ASSERT_EQ(wi.weights.size(), 2u);
  EXPECT_EQ(wi.k_first, 500);
  EXPECT_NEAR(wi.weights[1], 0.5, 1e-12);
  EXPECT_THROW(pe::range_average_window(20000.0, 0.1, 3.0, 10.0, 1000), std::invalid_argument);

  // TLr from run() equals Eq. 5.22 evaluated on the tl.line intensities.
  pe::Problem p = good_problem();
  p.config.receiver_depth_m = 30.0;
  pe::Solver s(p);
  pe::OutputRequest req;
  req.receiver_ranges_m = {2000.0, 4000.0};
  req.receiver_depths_m = {30.0};
  req.range_average_alpha = 0.1;
  const pe::Result res = s.run(req);
  for (int q = 0; q < 2; ++q) {
    const double r0 = req.receiver_ranges_m[q];
    double num = 0.0, den = 0.0;
    for (std::size_t k = 0; k < res.line_range_m.size(); ++k) {
      const double r = res.line_range_m[k], x = (r - r0) / (0.1 * r0);
      if (std::abs(x) > 3.0) continue;
      num += std::exp(-x * x) * std::pow(10.0, -res.line_tl_db[k] / 10.0);
      den += std::exp(-x * x);
    }
    EXPECT_NEAR(res.tlr_db(0, q), -10.0 * std::log10(num / den), 1e-6);
    EXPECT_NEAR(res.tl_db(0, q), res.line_tl_db[static_cast<std::size_t>(r0 / 100.0) - 1], 1e-9);
  }
}

}  // namespace
