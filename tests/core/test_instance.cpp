#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "areabench/errors.hpp"
#include "areabench/oa/oa.hpp"
#include "helpers.hpp"

namespace areabench {
namespace {

std::string expect_input_error(const std::string& text, const std::string& field_part) {
  try {
    parse_instance(text, "mutated.json");
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "mutated.json");
    EXPECT_NE(e.field().find(field_part), std::string::npos) << "field was '" << e.field() << "': " << e.what();
    return e.what();
  }
  ADD_FAILURE() << "expected an InputError on field " << field_part;
  return "";
}

std::string sub(std::string s, const std::string& from, const std::string& to) {
  const auto p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  if (p != std::string::npos) s.replace(p, from.size(), to);
  return s;
}

TEST(Instance, BundledFilesArePlausible) {
  for (const char* f : {"fig7-10.json", "small.json", "mb06-b5.json", "mb06-b5-lr400.json", "deep-shelf.json"}) {
    const Instance inst = test::bundled(f);
    const auto& c = inst.svp.mean_m_s.v;
    EXPECT_GE(c.minCoeff(), 1480) << f;
    EXPECT_LE(c.maxCoeff(), 1540) << f;
    // A real thermocline: the speed drops by at least 10 m/s within 40 m somewhere.
    double drop = 0;
    const auto& z = inst.svp.mean_m_s.z.x;
    for (int i = 0; i < c.rows(); ++i)
      for (size_t j = 0; j < z.size(); ++j)
        for (size_t k = j + 1; k < z.size() && z[k] - z[j] <= 40; ++k) drop = std::max(drop, c(i, j) - c(i, k));
    EXPECT_GE(drop, 10) << f;
    EXPECT_GT(inst.svp.sigma_m_s.v.maxCoeff(), 1.0) << f;
    EXPECT_LE(inst.svp.sigma_m_s.v.maxCoeff(), 2.6) << f;
    EXPECT_EQ(inst.content_hash.size(), 16u);
  }
}

TEST(Instance, Mb06LikeGeometry) {
  const Instance inst = test::bundled("mb06-b5.json");
  EXPECT_EQ(inst.svp.mean_m_s.r.size() * inst.svp.mean_m_s.z.size(), 352);
  EXPECT_DOUBLE_EQ(inst.svp.Lr_m, 1000);
  EXPECT_DOUBLE_EQ(test::bundled("mb06-b5-lr400.json").svp.Lr_m, 400);
  // σ peaks in the thermocline (15-40 m), not near the surface or the seabed.
  const auto& s = inst.svp.sigma_m_s;
  for (int i = 0; i < s.r.size(); ++i) {
    int jmax = 0;
    for (int j = 0; j < s.z.size(); ++j)
      if (s.v(i, j) > s.v(i, jmax)) jmax = j;
    EXPECT_GE(s.z.x[jmax], 15);
    EXPECT_LE(s.z.x[jmax], 40);
  }
  // Shelf break: deeper offshore.
  EXPECT_LT(inst.section.seabed_depth(0), inst.section.seabed_depth(10000) - 30);
}

TEST(Instance, BadInputNamesTheField) {
  const std::string ok = test::tiny_instance_text();
  EXPECT_NO_THROW(parse_instance(ok, "ok.json"));
  expect_input_error("{ \"name\": ", "(document)");                                         // malformed
  expect_input_error(sub(ok, "\"Lr_m\": 500.000000,", ""), "svp.Lr_m");                     // missing
  expect_input_error(sub(ok, "\"Lr_m\": 500.000000", "\"Lr_m\": \"long\""), "svp.Lr_m");   // wrong type
  expect_input_error(sub(ok, "\"max_range_m\": 2000", "\"max_range_m\": -2000"), "section.max_range_m");  // negative
  expect_input_error(sub(ok, "\"Lz_m\": 5.000000", "\"Lz_m\": \"NaN\""), "svp.Lz_m");      // NaN
  const std::string m = expect_input_error(sub(ok, "\"depth_max_m\": 45", "\"depth_max_m\": 3"), "auv.depth_max_m");  // LB < UB
  EXPECT_NE(m.find("LB"), std::string::npos) << m;
  expect_input_error(sub(ok, "\"stage_spacing_m\": 500", "\"stage_spacing_m\": 700"), "graph.stage_spacing_m");
  expect_input_error(sub(ok, "\"Lr_m\"", "\"Lr\""), "svp.Lr");                                // unknown (typo)
  expect_input_error(sub(ok, "\"start\": 0, \"stop\": 100, \"step\": 5", "\"start\": 0, \"stop\": 100, \"step\": 0"), "depths_m.step");
  // σ < 0 through explicit arrays.
  std::string arr = sub(ok, "\"model\": {\"type\": \"thermocline\", \"thermocline_depth_m\": 25, \"thermocline_thickness_m\": 10, \"speed_drop_m_s\": 25}",
                        "\"mean_m_s\": [" + std::string(9 * 0, ' ') + "], \"sigma_m_s\": []");
  expect_input_error(arr, "svp.mean_m_s");
  // Comments are allowed.
  EXPECT_NO_THROW(parse_instance("// header\n" + ok, "c.json"));
}

TEST(Instance, SidecarCsvAndNegativeSigma) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "areabench_csv_test";
  fs::create_directories(dir);
  const Instance base = parse_instance(test::tiny_instance_text(), "tiny.json");
  auto write = [&](const char* name, const Eigen::MatrixXd& v) {
    std::ofstream o(dir / name);
    o.precision(17);
    o << "# one line per range\n";
    for (int i = 0; i < v.rows(); ++i) {
      for (int j = 0; j < v.cols(); ++j) o << (j ? "," : "") << v(i, j);
      o << "\n";
    }
  };
  write("mean.csv", base.svp.mean_m_s.v);
  write("sigma.csv", base.svp.sigma_m_s.v);
  std::string t = test::tiny_instance_text();
  t = sub(t, "\"model\": {\"type\": \"thermocline\", \"thermocline_depth_m\": 25, \"thermocline_thickness_m\": 10, \"speed_drop_m_s\": 25}",
          "\"mean_m_s\": {\"csv\": \"mean.csv\"}, \"sigma_m_s\": {\"csv\": \"sigma.csv\"}");
  std::ofstream(dir / "inst.json") << t;
  const Instance csv = load_instance((dir / "inst.json").string());
  EXPECT_LT((csv.svp.mean_m_s.v - base.svp.mean_m_s.v).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(csv.svp.model, "csv");
  Eigen::MatrixXd neg = base.svp.sigma_m_s.v;
  neg(2, 3) = -0.5;
  write("sigma.csv", neg);
  try {
    load_instance((dir / "inst.json").string());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "svp.sigma_m_s[2][3]");
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace areabench
