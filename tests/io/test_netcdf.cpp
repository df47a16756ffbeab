// NetCDF section import: CF axes, masks, longitude conventions, members and σ, the bundled
// Monterey section (re-imported and compared), and bad input (exit 2 naming file and variable).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "areabench/errors.hpp"
#include "areabench/instance.hpp"
#include "areabench/io/netcdf.hpp"
#include "areabench/io/section_import.hpp"
#include "areabench/io/sound_speed.hpp"
#include "helpers.hpp"

namespace areabench::io {
namespace {

using testing::ncgen;
using testing::run_cli;

// A 4 x 3 grid (lon 236..242 step 2 in 0..360 style, lat 35..39 step 2), depths 0, 50, 100, 200 m,
// 3 monthly members. T = 15 - 0.04 z + m (member m), S = 33.5 + 0.002 z; the cell (lon 242,
// lat 39) is land at every depth and every node is masked below 100 m at lon 242.
std::string ts_cdl(const std::string& zdecl, const std::string& zvals) {
  std::ostringstream t, s;
  const double z[] = {0, 50, 100, 200};
  for (int m = 0; m < 3; ++m)
    for (int k = 0; k < 4; ++k)
      for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 4; ++i) {
          const bool land = (i == 3 && j == 2) || (i == 3 && z[k] > 100);
          const std::string sep = (m == 2 && k == 3 && j == 2 && i == 3) ? " ;\n" : ", ";
          t << (land ? std::string("-1e10") : std::to_string(15 - 0.04 * z[k] + m)) << sep;
          s << (land ? std::string("-1e10") : std::to_string(33.5 + 0.002 * z[k])) << sep;
        }
  return "netcdf ts {\ndimensions:\n  lon = 4 ;\n  lat = 3 ;\n  depth = 4 ;\n  time = UNLIMITED ;\nvariables:\n"
         "  double lon(lon) ;\n    lon:units = \"degrees_east\" ;\n"
         "  double lat(lat) ;\n    lat:units = \"degrees_north\" ;\n" +
         zdecl +
         "  double time(time) ;\n    time:units = \"days since 2000-01-01\" ;\n    time:axis = \"T\" ;\n"
         "  float TEMP(time, depth, lat, lon) ;\n    TEMP:_FillValue = -1.e+10f ;\n"
         "  float SALT(time, depth, lat, lon) ;\n    SALT:missing_value = -1.e+10f ;\n    SALT:_FillValue = -1.e+10f ;\n"
         "data:\n  lon = 236, 238, 240, 242 ;\n  lat = 35, 37, 39 ;\n  depth = " +
         zvals + " ;\n  time = 15, 45, 75 ;\n  TEMP = " + t.str() + "  SALT = " + s.str() + "}\n";
}

const std::string kDepthDown = "  double depth(depth) ;\n    depth:units = \"m\" ;\n    depth:positive = \"down\" ;\n";

// Relief (height, negative under water), longitudes in -180..180: 300 m deep everywhere except
// a land strip at lon -117.
std::string bathy_cdl(double land_height = 10) {
  return "netcdf b {\ndimensions:\n  x = 5 ;\n  y = 3 ;\nvariables:\n"
         "  double x(x) ;\n    x:units = \"degrees_east\" ;\n  double y(y) ;\n    y:units = \"degrees_north\" ;\n"
         "  float ROSE(y, x) ;\n    ROSE:units = \"meters\" ;\n"
         "data:\n  x = -125, -123, -121, -119, -117 ;\n  y = 35, 37, 39 ;\n  ROSE = -300, -300, -300, -300, " +
         std::to_string(land_height) + ", -300, -300, -300, -300, " + std::to_string(land_height) + ", -300, -300, -300, -300, " +
         std::to_string(land_height) + " ;\n}\n";
}

ImportOptions base(const std::string& ts, const std::string& b) {
  ImportOptions o;
  o.temperature = {ts, "TEMP"};
  o.salinity = {ts, "SALT"};
  o.bathymetry = {b, "ROSE"};
  o.from = {37.0, -122.0};
  o.to = {37.0, -121.0};  // about 88.9 km east
  o.stage_spacing_m = 10000;
  o.svp_range_step_m = 10000;
  o.bathymetry_step_m = 5000;
  o.levels_m = {0, 25, 50, 75, 100, 150, 200, 250, 300};
  o.level_spacing_m = 50;
  o.depth_max_m = 205;
  o.oa_range_step_m = 1000;
  o.oa_depth_step_m = 5;
  o.with_date = false;
  return o;
}

class NetcdfImport : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = testing::temp_dir("nc");
    ts = ncgen(dir, "ts", ts_cdl(kDepthDown, "0, 50, 100, 200"));
    bathy = ncgen(dir, "bathy", bathy_cdl());
  }
  void TearDown() override { std::filesystem::remove_all(dir); }
  std::string dir, ts, bathy;
};

TEST_F(NetcdfImport, ReadsCfAxesMasksAndMembers) {
  const GriddedField g = read_gridded(ts, "TEMP", true, std::nullopt);
  EXPECT_EQ(g.members, 3);
  EXPECT_EQ(g.member_dim, "time");
  EXPECT_EQ(g.depth_m, (std::vector<double>{0, 50, 100, 200}));
  EXPECT_TRUE(std::isnan(g.at(0, 0, 2, 3)));  // land cell
  EXPECT_NEAR(g.at(2, 1, 0, 0), 15 - 2 + 2, 1e-5);
  // Longitude -122 lies at 238 in 0..360; exactly on a node.
  const auto col = g.column(1, {37.0, -122.0});
  EXPECT_NEAR(col[2], 15 - 4 + 1, 1e-5);
  const GriddedField one = read_gridded(ts, "TEMP", true, 2);
  EXPECT_EQ(one.members, 1);
  EXPECT_NEAR(one.column(0, {37.0, -122.0})[0], 17.0, 1e-5);
  // Bilinear with the masked corner left out: at (38, 241) the corners (240, 37), (242, 37),
  // (240, 39) are valid with T = 15 at the surface (member 0), (242, 39) is land.
  EXPECT_NEAR(g.column(0, {38.0, -119.0})[0], 15.0, 1e-5);
}

TEST_F(NetcdfImport, SectionValuesFormulaAndSpread) {
  ImportOptions o = base(ts, bathy);
  const ImportResult r = import_section(o);
  const Instance inst = parse_instance(format_instance(r.instance), dir + "/x.json");
  EXPECT_NEAR(r.section_m, 80000.0, 1e-9);
  EXPECT_NEAR(inst.geo.origin_lat_deg, 37.0, 1e-9);
  // Initial great-circle bearing towards a point due east at 37° N: a little north of east,
  // atan2(sin Δλ cos φ, cos φ sin φ - sin φ cos φ cos Δλ) = 89.699°.
  EXPECT_NEAR(inst.geo.bearing_deg, 89.699, 0.001);
  EXPECT_TRUE(inst.provenance.present);
  EXPECT_EQ(inst.provenance.sources.size(), 3u);
  // At r = 0 (37 N, 238 E, a node), z = 50: mean over members of c(T = 13 + m, S = 33.6).
  const double z = 50, S = 33.6;
  double mu = 0, ss = 0, c[3];
  for (int m = 0; m < 3; ++m) mu += (c[m] = sound_speed_unesco(S, 13.0 + m, pressure_leroy_parthiot(z, 37.0))) / 3;
  for (double v : c) ss += (v - mu) * (v - mu);
  EXPECT_NEAR(inst.svp.mean_m_s.v(0, 2), mu, 2e-4);
  EXPECT_NEAR(inst.svp.sigma_m_s.v(0, 2), std::sqrt(ss / 2), 2e-4);
  // Depth 75 m between the 50 and 100 m levels: linear in T and S.
  EXPECT_NEAR(inst.svp.mean_m_s.v(0, 3),
              (sound_speed_unesco(33.65, 12.0, pressure_leroy_parthiot(75, 37)) + sound_speed_unesco(33.65, 13.0, pressure_leroy_parthiot(75, 37)) +
               sound_speed_unesco(33.65, 14.0, pressure_leroy_parthiot(75, 37))) / 3,
              2e-4);
  // Below the deepest level (200 m), the 200 m value continues: same T, S, higher pressure.
  EXPECT_GT(inst.svp.mean_m_s.v(0, 8), inst.svp.mean_m_s.v(0, 6));
  // Mackenzie instead: c from depth directly.
  o.formula = SoundSpeedFormula::Mackenzie;
  const Instance mk = parse_instance(format_instance(import_section(o).instance), dir + "/m.json");
  EXPECT_NEAR(mk.svp.mean_m_s.v(0, 0), (sound_speed_mackenzie(33.5, 15, 0) + sound_speed_mackenzie(33.5, 16, 0) + sound_speed_mackenzie(33.5, 17, 0)) / 3, 2e-4);
  // One member selected: the parametric σ, with the floor.
  o.formula = SoundSpeedFormula::Unesco;
  o.time_index = 0;
  o.sigma_floor_m_s = 0.3;
  const Instance one = parse_instance(format_instance(import_section(o).instance), dir + "/o.json");
  EXPECT_NEAR(one.svp.mean_m_s.v(0, 2), c[0], 2e-4);
  for (int j = 0; j < one.svp.sigma_m_s.z.size(); ++j) EXPECT_GE(one.svp.sigma_m_s.v(0, j), 0.3 - 1e-12);
  // Spread from another field with members while the mean is one month.
  o.spread_temperature = {ts, "TEMP"};
  const Instance sp = parse_instance(format_instance(import_section(o).instance), dir + "/s.json");
  EXPECT_NEAR(sp.svp.sigma_m_s.v(0, 2), std::sqrt(ss / 2), 2e-4);
}

TEST_F(NetcdfImport, HeightAxisEqualsDepthAxis) {
  const std::string up = ncgen(dir, "up",
                               ts_cdl("  double depth(depth) ;\n    depth:units = \"m\" ;\n    depth:positive = \"up\" ;\n", "0, -50, -100, -200"));
  const auto a = format_instance(import_section(base(ts, bathy)).instance);
  auto o = base(up, bathy);
  const auto b = format_instance(import_section(o).instance);
  nlohmann::json ja = nlohmann::json::parse(a), jb = nlohmann::json::parse(b);
  EXPECT_EQ(ja["svp"], jb["svp"]);
}

void expect_input_error(const ImportOptions& o, const std::vector<std::string>& parts) {
  try {
    import_section(o);
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    for (const auto& p : parts) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what() << " lacks " << p;
  }
}

TEST_F(NetcdfImport, BadInputNamesFileVariableAndExpectation) {
  auto o = base(ts, bathy);
  o.temperature.variable = "THETA";
  expect_input_error(o, {ts, "THETA", "the file has: lon, lat, depth, time, TEMP, SALT"});
  // No depth axis: the bathymetry file has none.
  o = base(ts, bathy);
  o.temperature = {bathy, "ROSE"};
  expect_input_error(o, {bathy, "ROSE", "depth axis"});
  // A point outside the grid (lat 41 > 39).
  o = base(ts, bathy);
  o.from = {41.0, -122.0};
  o.to = {41.0, -121.0};
  expect_input_error(o, {"points inside the grid"});
  // All land: a file whose TEMP is fill everywhere.
  std::string cdl = ts_cdl(kDepthDown, "0, 50, 100, 200");
  const auto p = cdl.find("TEMP = "), q = cdl.find("SALT = ");
  std::string fills;
  for (int k = 0; k < 144; ++k) fills += k + 1 < 144 ? "-1e10, " : "-1e10 ;\n  ";
  cdl = cdl.substr(0, p) + "TEMP = " + fills + cdl.substr(q);
  const std::string land = ncgen(dir, "land", cdl);
  o = base(land, bathy);
  expect_input_error(o, {land, "TEMP", "water along the section", "masked"});
  // The section crossing land in the bathymetry (lon -117 is land; run towards it).
  o = base(ts, bathy);
  o.to = {37.0, -116.0};
  o.stage_spacing_m = 50000;
  expect_input_error(o, {bathy, "ROSE", "reaches land"});
  // Not a NetCDF file.
  const std::string txt = dir + "/not.nc";
  std::ofstream(txt) << "this is text\n";
  o = base(txt, bathy);
  expect_input_error(o, {txt, "TEMP", "a NetCDF file"});
  // Time index out of range.
  o = base(ts, bathy);
  o.time_index = 3;
  expect_input_error(o, {ts, "TEMP", "index in [0, 3)", "'time'"});
}

TEST_F(NetcdfImport, CliExitCodesAndAtomicOutput) {
  const std::string out = dir + "/cut.json";
  const std::string common = " --bathymetry " + bathy + " --from 37,-122 --to 37,-121 --stage-spacing 10000 --dr 10000 "
                             "--bathymetry-step 5000 --levels 0:300:25 --level-spacing 50 --depth-max 205 --oa-dr 1000 --oa-dz 5 ";
  auto r = run_cli("import netcdf --temp " + ts + " --salt " + ts + common + "--out " + out, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NO_THROW(load_instance(out));
  EXPECT_EQ(run_cli("validate " + out, dir).code, 0);
  // Bad input: exit 2, file and variable named, nothing written.
  std::filesystem::remove(out);
  r = run_cli("import netcdf --temp " + ts + ":NOPE --salt " + ts + common + "--out " + out, dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(ts), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("NOPE"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  r = run_cli("import netcdf --temp " + ts + " --salt " + ts + common + "--from 95,0 --out " + out, dir);
  EXPECT_EQ(r.code, 2) << r.err;
  for (const auto& e : std::filesystem::directory_iterator(dir)) EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos);
}

// The bundled Monterey section, re-imported with the command documented in instances/README.md.
TEST(BundledMonterey, ReimportEqualsTheBundledFile) {
  const std::string D = AREABENCH_FERRET_DATA;
  ASSERT_TRUE(std::filesystem::exists(D + "/levitus_climatology.cdf")) << "ferret-datasets is installed by scripts/setup.sh";
  const std::string dir = testing::temp_dir("mb");
  const std::string out = dir + "/monterey.json";
  const std::string bundled = std::string(AREABENCH_INSTANCES) + "/monterey-levitus.json";
  const nlohmann::json b = nlohmann::json::parse(testing::slurp(bundled), nullptr, true, true);
  const std::string cmd = b["provenance"]["command"].get<std::string>();
  ASSERT_EQ(cmd.rfind("areabench import netcdf ", 0), 0u) << cmd;
  const auto r = run_cli(cmd.substr(std::string("areabench ").size()) + " --out " + out, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  nlohmann::json a = nlohmann::json::parse(testing::slurp(out)), bb = b;
  a["provenance"].erase("date");
  bb["provenance"].erase("date");
  EXPECT_EQ(a, bb);
  const Instance inst = load_instance(bundled);
  EXPECT_TRUE(inst.geo.present);
  EXPECT_GE(inst.svp.sigma_m_s.v.minCoeff(), 0.1 - 1e-12);
  std::filesystem::remove_all(dir);
}


// The North Sea length family (instances/families/README.md): every file re-imports with its stored
// command to the bundled file, passes `validate`, and is the section its name says (N km of 1-km
// stages at the importer's default resolution, with the acoustic block).
TEST(BundledNorthSea, EveryLengthReimportsValidatesAndHasItsLength) {
  const std::string D = AREABENCH_FERRET_DATA;
  ASSERT_TRUE(std::filesystem::exists(D + "/levitus_climatology.cdf")) << "ferret-datasets is installed by scripts/setup.sh";
  const std::string dir = testing::temp_dir("ns");
  for (int km : {10, 25, 50, 100, 200}) {
    const std::string name = "northsea-" + std::to_string(km);
    const std::string bundled = std::string(AREABENCH_INSTANCES) + "/families/" + name + ".json", out = dir + "/" + name + ".json";
    const nlohmann::json b = nlohmann::json::parse(testing::slurp(bundled), nullptr, true, true);
    const std::string cmd = b["provenance"]["command"].get<std::string>();
    ASSERT_EQ(cmd.rfind("areabench import netcdf ", 0), 0u) << cmd;
    const auto r = run_cli(cmd.substr(std::string("areabench ").size()) + " --out " + out, dir);
    ASSERT_EQ(r.code, 0) << name << ": " << r.err;
    EXPECT_EQ(nlohmann::json::parse(testing::slurp(out)), b) << name;
    const auto v = run_cli("validate " + bundled, dir);
    EXPECT_EQ(v.code, 0) << name << ": " << v.err;
    EXPECT_NE(v.out.find("valid instance '" + name + "'"), std::string::npos) << v.out;
    const Instance inst = load_instance(bundled);
    EXPECT_EQ(inst.name, name);
    EXPECT_DOUBLE_EQ(inst.section.max_range_m, 1000.0 * km) << name;
    EXPECT_DOUBLE_EQ(inst.graph.stage_spacing_m, 1000.0);
    EXPECT_DOUBLE_EQ(inst.oa.range_step_m, 125.0);
    EXPECT_DOUBLE_EQ(inst.oa.depth_step_m, 2.5);
    EXPECT_TRUE(inst.has_acoustics) << name;
    EXPECT_TRUE(inst.geo.present);
    EXPECT_NEAR(inst.geo.origin_lat_deg, 56.0, 1e-12);
    EXPECT_GE(inst.svp.sigma_m_s.v.minCoeff(), 0.1 - 1e-12);
    EXPECT_GT(inst.section.seabed_depth(0), 60.0);
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace areabench::io
