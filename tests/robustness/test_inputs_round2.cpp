// Issue 22, the input classes: import sizes estimated from the options (no bad_alloc, refused in
// milliseconds), physical ranges of ram.in, policy files and CTD logs (no NaN with exit 0),
// silently accepted input (duplicate or empty --params items, replaced option values, environment
// variables, non-monotonic NetCDF axes, CTD logs that are not a mission), and import messages
// that name the place and a fix that works. Every refusal: exit 2 naming the file or option and
// the field, under 2 s and 1 GB (robust::refused_cleanly).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "robust_helpers.hpp"

namespace areabench::robust {
namespace {

// import netcdf reads files only in a build with the NetCDF reader (AREABENCH_WITH_NETCDF).
#define SKIP_WITHOUT_NETCDF() \
  if (!AREABENCH_TEST_WITH_NETCDF) GTEST_SKIP() << "built without the NetCDF reader (AREABENCH_WITH_NETCDF=OFF)"

using json = nlohmann::json;

const std::string kFerret = "/usr/share/ferret-vis/data";

// The bundled Monterey section's import (instances/monterey-levitus.json), with extra options.
std::vector<std::string> monterey(const std::string& out, const std::vector<std::string>& extra) {
  std::vector<std::string> a = {"import",      "netcdf",      "--temp",     kFerret + "/levitus_climatology.cdf:TEMP",
                                "--salt",      kFerret + "/levitus_climatology.cdf:SALT", "--bathymetry",
                                kFerret + "/etopo5.cdf:ROSE", "--from",     "36.8,-121.9", "--to", "36.8,-122.0",
                                "--no-date",   "--out",       out};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

std::string ncgen(const std::string& dir, const std::string& name, const std::string& cdl) {
  const std::string c = dir + "/" + name + ".cdl", nc = dir + "/" + name + ".nc";
  write_file(c, cdl);
  const std::string cmd = "ncgen -o '" + nc + "' '" + c + "'";
  if (std::system(cmd.c_str()) != 0) ADD_FAILURE() << "ncgen failed on " + c;
  return nc;
}

// ---- class 1: import sizes from the options alone ----

TEST(ImportSizes, FineStepsAreRefusedInMillisecondsNamingTheOption) {
  SKIP_WITHOUT_NETCDF();
  const std::string dir = temp_dir("imp-size");
  const std::string out = dir + "/x.json";
  struct C {
    std::vector<std::string> opts;
    std::string option;
  };
  for (const C& c : std::vector<C>{{{"--dr", "0.01"}, "--dr"},
                                   {{"--dr", "1e-5"}, "--dr"},
                                   {{"--dr", "0.05"}, "--dr"},
                                   {{"--bathymetry-step", "1e-5"}, "--bathymetry-step"},
                                   {{"--bathymetry-step", "0.01"}, "--bathymetry-step"},
                                   {{"--stage-spacing", "0.5"}, "--stage-spacing"},
                                   {{"--dr", "1", "--levels", "0:200:1"}, "--dr"},
                                   {{"--levels", "0:11000:0.0001"}, "--levels"}}) {
    const CliRun r = cli(monterey(out, c.opts), 20, 4096);
    EXPECT_EQ(refused_cleanly(r, "", c.option), "") << c.opts[0] << " " << c.opts[1];
    // Refused from the options alone: well below the issue's 2 s.
    EXPECT_LT(r.wall_s, 1.0) << r.out;
    EXPECT_LT(r.max_rss_mb, 200) << r.out;
    EXPECT_EQ(r.out.find(out), std::string::npos) << "names the output as the bad input: " << r.out;
    EXPECT_FALSE(std::filesystem::exists(out));
  }
}

// A section too long for the OA / TL set-up: refused before any T/S field is read, naming the
// options that make it fit, not the output file.
TEST(ImportSizes, LongSectionNamesTheOptionsThatMakeItFit) {
  SKIP_WITHOUT_NETCDF();
  const std::string dir = temp_dir("imp-long");
  const std::string out = dir + "/x.json";
  std::vector<std::string> a = monterey(out, {"--oa-dr", "0.5", "--oa-dz", "0.05"});
  const CliRun r = cli(a, 20, 4096);
  EXPECT_EQ(refused_cleanly(r, "", "oa_grid"), "");
  EXPECT_NE(r.out.find("--oa-dr"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find(out), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(out));
}

// ---- class 3 (import side): option values are never replaced by defaults ----

TEST(ImportOptions, OutOfRangeOrMalformedValuesAreRefusedNamingTheOption) {
  SKIP_WITHOUT_NETCDF();
  const std::string dir = temp_dir("imp-opt");
  const std::string out = dir + "/x.json";
  struct C {
    std::string option, value;
  };
  for (const C& c : std::vector<C>{{"--hydrophone-depth", "-1"},
                                   {"--hydrophone-depth", "nan"},
                                   {"--hydrophone-depth", "0"},
                                   {"--sigma-floor", "-1"},
                                   {"--sigma-floor", "nan"},
                                   {"--sigma-floor", "1e308"},
                                   {"--dr", "0x10"},
                                   {"--dr", "-5"},
                                   {"--depth-max", "nan"},
                                   {"--depth-max", "-1"},
                                   {"--frequency", "inf"},
                                   {"--noise", "0"},
                                   {"--max-pitch", "90"},
                                   {"--speed", "+1.5"},
                                   {"--time", "-1"},
                                   {"--time", "0x1"},
                                   {"--min-seabed", "-3"},
                                   {"--levels", "0:200:0x5"},
                                   {"--levels", "0,10,,20"},
                                   {"--from", "36.8,nan"}}) {
    std::vector<std::string> a = monterey(out, {});
    if (c.option == "--from") {
      a[9] = c.value;
    } else {
      a.push_back(c.option);
      a.push_back(c.value);
    }
    const CliRun r = cli(a);
    EXPECT_EQ(refused_cleanly(r, "", c.option), "") << c.option << " " << c.value;
    EXPECT_EQ(r.out.find(out), std::string::npos) << "points at the output file: " << r.out;
    EXPECT_FALSE(std::filesystem::exists(out));
  }
}

// ---- class 4: the shallow-seabed refusal says where and offers fixes that work ----

// A relief with a 5 m shoal at lon -121.5 in a 300 m sea.
std::string shoal_cdl() {
  return "netcdf b {\ndimensions:\n  x = 5 ;\n  y = 3 ;\nvariables:\n"
         "  double x(x) ;\n    x:units = \"degrees_east\" ;\n  double y(y) ;\n    y:units = \"degrees_north\" ;\n"
         "  float ROSE(y, x) ;\n    ROSE:units = \"meters\" ;\n"
         "data:\n  x = -123, -122.5, -122, -121.5, -121 ;\n  y = 35, 37, 39 ;\n"
         "  ROSE = -300, -300, -300, -5, -300, -300, -300, -300, -5, -300, -300, -300, -300, -5, -300 ;\n}\n";
}

std::string ts_cdl() {
  std::ostringstream t, s;
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 5; ++i) {
        const char* sep = (k == 2 && j == 2 && i == 4) ? " ;\n" : ", ";
        t << 15 - 0.04 * 100 * k << sep;
        s << 33.5 + 0.2 * k << sep;
      }
  return "netcdf ts {\ndimensions:\n  lon = 5 ;\n  lat = 3 ;\n  depth = 3 ;\nvariables:\n"
         "  double lon(lon) ;\n    lon:units = \"degrees_east\" ;\n  double lat(lat) ;\n    lat:units = \"degrees_north\" ;\n"
         "  double depth(depth) ;\n    depth:units = \"m\" ;\n    depth:positive = \"down\" ;\n"
         "  float TEMP(depth, lat, lon) ;\n  float SALT(depth, lat, lon) ;\n"
         "data:\n  lon = -123, -122.5, -122, -121.5, -121 ;\n  lat = 35, 37, 39 ;\n  depth = 0, 100, 300 ;\n"
         "  TEMP = " + t.str() + "  SALT = " + s.str() + "}\n";
}

TEST(ImportMessages, ShallowCellIsLocatedAndTheOfferedFixesWork) {
  SKIP_WITHOUT_NETCDF();
  const std::string dir = temp_dir("imp-shoal");
  const std::string b = ncgen(dir, "shoal", shoal_cdl()), ts = ncgen(dir, "ts", ts_cdl());
  const std::string out = dir + "/x.json";
  auto args = [&](const std::vector<std::string>& extra) {
    std::vector<std::string> a = {"import", "netcdf", "--temp", ts + ":TEMP", "--salt", ts + ":SALT", "--bathymetry", b + ":ROSE",
                                  "--from", "37,-122.9", "--to", "37,-121.2", "--stage-spacing", "2000", "--dr", "2000",
                                  "--oa-dr", "500", "--oa-dz", "5", "--no-acoustics", "--no-date", "--out", out};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  CliRun r = cli(args({}));
  EXPECT_EQ(refused_cleanly(r, "", "--depth-max"), "");
  // Where: the range and the position of the shoal; what works: a cut (--to), --min-seabed.
  EXPECT_NE(r.out.find("r = "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("-121.5"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--min-seabed 20"), std::string::npos) << r.out;
  const auto to = r.out.find("--to ");
  ASSERT_NE(to, std::string::npos) << r.out;
  std::string cut = r.out.substr(to + 5);
  cut = cut.substr(0, cut.find(' '));
  EXPECT_FALSE(std::filesystem::exists(out));
  // The offered cut works.
  std::vector<std::string> a = args({});
  a[11] = cut;
  r = cli(a);
  EXPECT_EQ(r.code, 0) << cut << ": " << r.out;
  EXPECT_EQ(cli({"validate", out}).code, 0);
  std::filesystem::remove(out);
  // The offered --min-seabed works and is recorded.
  r = cli(args({"--min-seabed", "20"}));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(cli({"validate", out}).code, 0);
  const json j = json::parse(read_file(out));
  EXPECT_EQ(j["provenance"]["min_seabed"]["min_seabed_m"], 20.0);
  EXPECT_GT(j["provenance"]["min_seabed"]["raised_samples"].get<int>(), 0);
  for (const auto& p : j["section"]["bathymetry_m"]) EXPECT_GE(p[1].get<double>(), 20.0);
  // With acoustics it imports too (issue 25: the TL Jacobian is linear_tl's, checked where it is
  // built; 11306 TL points x 3417 SVP points). Under a 160-MB limit (the PE grid needs 138 MB) both of its stores (dense A
  // about 620 MB, the Gram factor about 190 MB) are over: linear_tl_path is refused, exit 2
  // naming the field, before any PE march.
  std::vector<std::string> ac = args({"--min-seabed", "20"});
  ac.erase(std::find(ac.begin(), ac.end(), "--no-acoustics"));
  std::filesystem::remove(out);
  r = cli(ac);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(cli({"validate", out}).code, 0);
  EXPECT_TRUE(json::parse(read_file(out)).contains("acoustics"));
  r = cli({"solve", out, "--problem", "linear_tl_path", "--solver", "yoyo"}, 20, 4096, {"AREABENCH_MAX_MEMORY_MB=160"});
  EXPECT_EQ(refused_cleanly(r, out, "acoustics.tl_grid"), "");
  EXPECT_NE(r.out.find("store=gram"), std::string::npos) << r.out;
}

// ---- class 3: NetCDF axes must be monotonic ----

TEST(NetcdfAxes, NonMonotonicCoordinatesAreRefusedNamingTheAxis) {
  SKIP_WITHOUT_NETCDF();
  const std::string dir = temp_dir("nc-axes");
  const std::string ts = ncgen(dir, "ts", ts_cdl()), good = ncgen(dir, "shoal", shoal_cdl());
  auto relief = [&](const std::string& name, const std::string& xs, const std::string& ys) {
    std::string c = shoal_cdl();
    c.replace(c.find("x = -123, -122.5, -122, -121.5, -121"), std::string("x = -123, -122.5, -122, -121.5, -121").size(), "x = " + xs);
    c.replace(c.find("y = 35, 37, 39"), std::string("y = 35, 37, 39").size(), "y = " + ys);
    return ncgen(dir, name, c);
  };
  struct C {
    std::string file, what;
  };
  for (const C& c : std::vector<C>{{relief("lon", "-123, -122, -122.5, -121.5, -121", "35, 37, 39"), "longitudes"},
                                   {relief("lat", "-123, -122.5, -122, -121.5, -121", "35, 39, 37"), "latitudes"},
                                   {relief("wrap", "-123, -122.5, 170, -121.5, -121", "35, 37, 39"), "longitudes"}}) {
    const std::string out = dir + "/x.json";
    const CliRun r = cli({"import", "netcdf", "--temp", ts + ":TEMP", "--salt", ts + ":SALT", "--bathymetry", c.file + ":ROSE", "--from",
                          "37,-122.9", "--to", "37,-122.1", "--stage-spacing", "2000", "--no-date", "--out", out});
    EXPECT_EQ(refused_cleanly(r, c.file, c.what), "") << c.what;
  }
  // Decreasing latitudes (north to south, as many files store them) and a longitude axis given
  // east to west are monotonic: read as the increasing ones.
  const std::string desc = relief("desc", "-121, -121.5, -122, -122.5, -123", "39, 37, 35");
  const std::string a = dir + "/a.json", d = dir + "/d.json";
  auto run = [&](const std::string& bathy, const std::string& out) {
    return cli({"import", "netcdf", "--temp", ts + ":TEMP", "--salt", ts + ":SALT", "--bathymetry", bathy + ":ROSE", "--from",
                "37,-122.9", "--to", "37,-122.1", "--stage-spacing", "2000", "--dr", "2000", "--no-date", "--out", out});
  };
  // The shoal grid reversed: same values in reverse order along both axes.
  std::string c = shoal_cdl();
  const std::string rose = "ROSE = -300, -300, -300, -5, -300, -300, -300, -300, -5, -300, -300, -300, -300, -5, -300 ;";
  c.replace(c.find(rose), rose.size(), "ROSE = -300, -5, -300, -300, -300, -300, -5, -300, -300, -300, -300, -5, -300, -300, -300 ;");
  c.replace(c.find("x = -123, -122.5, -122, -121.5, -121"), std::string("x = -123, -122.5, -122, -121.5, -121").size(),
            "x = -121, -121.5, -122, -122.5, -123");
  c.replace(c.find("y = 35, 37, 39"), std::string("y = 35, 37, 39").size(), "y = 39, 37, 35");
  const std::string rev = ncgen(dir, "rev", c);
  ASSERT_EQ(run(good, a).code, 0) << run(good, a).out;
  const CliRun rr = run(rev, d);
  ASSERT_EQ(rr.code, 0) << rr.out;
  EXPECT_EQ(json::parse(read_file(a))["section"], json::parse(read_file(d))["section"]);
  (void)desc;
}

// ---- class 3: --params, environment variables ----

TEST(StrictOptions, ParamsItemsAreUniqueAndNonEmpty) {
  const std::string inst = source_path("instances/mb06-b5.json");
  for (const std::string p : {"p=20,p=30", "p=20,gamma=0.5,", ",p=20,gamma=0.5", "p=20,,gamma=0.5", "p=20,gamma=0.5,p=20"}) {
    const CliRun r = cli({"evaluate", inst, "--problem", "yoyo_params", "--params", p});
    EXPECT_EQ(refused_cleanly(r, "", "--params"), "") << p;
  }
}

TEST(StrictOptions, EveryEnvironmentVariableIsParsedStrictly) {
  const std::string inst = source_path("instances/small.json");
  struct C {
    std::string var, value;
  };
  for (const C& c : std::vector<C>{{"AREABENCH_MAX_THREADS", "abc"},
                                   {"AREABENCH_MAX_THREADS", "-1"},
                                   {"AREABENCH_MAX_THREADS", "0"},
                                   {"AREABENCH_MAX_THREADS", "0x10"},
                                   {"AREABENCH_MAX_THREADS", "4.5"},
                                   {"AREABENCH_GA_MAX_POP", "1e3"},
                                   {"AREABENCH_MC_MAX_TRUTHS", " 5"},
                                   {"AREABENCH_MAX_MEMORY_MB", "0x10"},
                                   {"AREABENCH_MAX_MEMORY_MB", "-5"},
                                   {"AREABENCH_MAX_MEMORY_MB", "inf"},
                                   {"AREABENCH_MAX_MEMORY_MB", "4096MB"},
                                   {"AREABENCH_MAX_WORK", "0"},
                                   {"AREABENCH_MEMO_MB", "nan"},
                                   {"AREABENCH_KERNEL", "fast"}}) {
    const CliRun r = cli({"validate", inst}, 20, 4096, {c.var + "=" + c.value});
    EXPECT_EQ(refused_cleanly(r, "", c.var), "") << c.var << "=" << c.value;
  }
  // Well-formed values pass.
  EXPECT_EQ(cli({"validate", inst}, 20, 4096, {"AREABENCH_MAX_THREADS=8", "AREABENCH_MAX_MEMORY_MB=4096", "AREABENCH_MAX_WORK=1e10",
                                               "AREABENCH_KERNEL=portable"})
                .code,
            0);
}

// ---- class 2 and 3: ram.in ranges, never a non-finite tl.line ----

std::string ram_text() { return read_file(source_path("tests/pe/data/ram.in")); }

// ram.in with the value token `tok` (0-based, over the whole file after the title) replaced.
std::string ram_with_token(const std::string& ram, int tok, const std::string& value, int* line_of = nullptr) {
  std::istringstream in(ram);
  std::string out, line;
  int k = 0, ln = 0;
  bool title = true;
  while (std::getline(in, line)) {
    ++ln;
    if (title) {
      out += line + "\n";
      title = false;
      continue;
    }
    // Tokens are the leading numbers of the line (comments follow them).
    std::istringstream ls(line);
    std::string w, rebuilt;
    bool in_numbers = true;
    while (ls >> w) {
      char* end = nullptr;
      std::strtod(w.c_str(), &end);
      const bool number = in_numbers && end == w.c_str() + w.size();
      if (!number) in_numbers = false;
      if (number && k++ == tok) {
        rebuilt += value + " ";
        if (line_of) *line_of = ln;
      } else {
        rebuilt += w + " ";
      }
    }
    out += rebuilt + "\n";
  }
  return out;
}

int ram_token_count(const std::string& ram) {
  int n = 0;
  while (ram_with_token(ram, n, "X") != ram_with_token(ram, -1, "X")) ++n;
  return n;
}

TEST(RamInput, EveryProfileValueOutOfRangeIsRefusedWithItsLine) {
  const std::string dir = temp_dir("ram-prof");
  const std::string ram = ram_text();
  // Profile values: the second number on each "z value" line after the bathymetry.
  std::istringstream in(ram);
  std::string line;
  int ln = 0, cases = 0;
  std::vector<int> lines;
  bool after_bathy = false;
  int terminators = 0;
  while (std::getline(in, line)) {
    ++ln;
    if (line.rfind("-1 -1", 0) == 0) {
      ++terminators;
      after_bathy = terminators >= 1;
      continue;
    }
    double a = 0, b = 0;
    std::istringstream ls(line);
    if (after_bathy && (ls >> a >> b)) lines.push_back(ln);
  }
  for (int target : lines) {
    for (const std::string v : {"1e308", "-1e308", "0"}) {
      std::istringstream src(ram);
      std::string out;
      int k = 0;
      while (std::getline(src, line)) {
        ++k;
        if (k == target) {
          std::istringstream ls(line);
          std::string z;
          ls >> z;
          line = z + " " + v;
        }
        out += line + "\n";
      }
      const std::string f = dir + "/p" + std::to_string(cases) + ".in", tl = dir + "/p" + std::to_string(cases) + ".line";
      ++cases;
      write_file(f, out);
      const CliRun r = cli({"tl", "--ram-in", f, "--line", tl});
      if (v == "0" && r.code == 0) continue;  // attn = 0 is a valid attenuation
      EXPECT_EQ(refused_cleanly(r, f + ":" + std::to_string(target), ""), "") << "line " << target << " = " << v;
      EXPECT_FALSE(std::filesystem::exists(tl));
    }
  }
  EXPECT_EQ(lines.size(), 14u);  // the two profile sets of RAM's test: cw, cb, rhob, attn lines
}

// Every number of ram.in replaced by an extreme value: exit 2 naming the file, or a finite
// tl.line with exit 0; never exit 1 or a signal, never a NaN in tl.line.
TEST(RamInput, ExtremeValuesOfEveryFieldNeverGiveANonFiniteTl) {
  const std::string dir = temp_dir("ram-ext");
  const std::string ram = ram_text();
  const int n = ram_token_count(ram);
  ASSERT_GT(n, 40);
  int refused = 0, ran = 0;
  for (int t = 0; t < n; ++t)
    for (const std::string v : {"1e308", "1e-300", "-1"}) {
      int line = 0;
      const std::string text = ram_with_token(ram, t, v, &line);
      const std::string f = dir + "/t" + std::to_string(t) + "_" + v + ".in", tl = dir + "/t.line";
      write_file(f, text);
      std::filesystem::remove(tl);
      const CliRun r = cli({"tl", "--ram-in", f, "--line", tl}, 30);
      ASSERT_EQ(r.signal, 0) << "token " << t << " = " << v << ": " << r.out;
      ASSERT_TRUE(r.code == 0 || r.code == 2) << "token " << t << " (line " << line << ") = " << v << ": exit " << r.code << ": " << r.out;
      if (r.code == 2) {
        ++refused;
        EXPECT_NE(r.out.find(f), std::string::npos) << r.out;
        EXPECT_LT(r.wall_s, 2.0);
        continue;
      }
      ++ran;
      std::istringstream lines(read_file(tl));
      double rr = 0, tlv = 0;
      int rows = 0;
      std::string l;
      while (std::getline(lines, l)) {
        std::istringstream ls(l);
        std::string a, b;
        ls >> a >> b;
        rr = std::strtod(a.c_str(), nullptr);
        tlv = std::strtod(b.c_str(), nullptr);
        ASSERT_TRUE(std::isfinite(rr) && std::isfinite(tlv)) << "token " << t << " = " << v << ": " << l;
        ++rows;
      }
      EXPECT_GT(rows, 0);
    }
  EXPECT_GT(refused, n);  // most extreme values are out of range
  std::printf("ram.in extremes: %d refused, %d ran with a finite tl.line\n", refused, ran);
}

// ---- class 2 and 3: policy files and CTD logs ----

// The two-stage policy of thesis Fig. 7-14 (tests/routing): red (z2 = 20 m, candidate 0) or
// blue (z2 = 40 m) after segment 1, two features per segment standardised around 1500 m/s.
json fig714_policy() {
  return json::parse(R"({"format": "areabench-routing-policy", "version": 1, "rule": "kernel_q",
    "stage_spacing_m": 1000, "sample_spacing_m": 1.54, "depth_tolerance_m": 0.5,
    "features": {"kind": "segment_group_mean_sound_speed", "unit": "m/s", "groups": 2, "window": 0, "standardised": "..."},
    "h": 0, "candidates": [[5, 10, 20], [5, 10, 40]],
    "nodes": [{"stage": 1, "prefix_m": [5, 10], "children_m": [20, 40], "reference": 0, "child_candidates": [[0], [1]],
               "first_segment": 1, "L": 2, "k": 1, "q_scale": 1.5, "feature_mean": [1500, 1500], "feature_sd": [1, 1],
               "train_x": [[1, -1], [-1, 1]], "train_q": [[1, 2], [2, 1]]}], "meta": {}})");
}

// Segment 1 (5 -> 10 m) reading 1500 + c1 then 1500 + c2; optionally part of segment 2 along the
// leg 10 -> z2 up to range r2.
std::string ctd_csv(double c1, double c2, double z2 = 0, double r2 = 0) {
  std::ostringstream s;
  s << "r_m,z_m,c_m_s\n";
  s.precision(10);
  for (int i = 0; i < 650; ++i) {
    const double r = i * 1000.0 / 650;
    s << r << "," << 5 + 5 * r / 1000 << "," << 1500 + (i < 325 ? c1 : c2) << "\n";
  }
  for (double r = 1000; r <= r2; r += 1.5) s << r << "," << 10 + (z2 - 10) * (r - 1000) / 1000 << "," << 1500 << "\n";
  return s.str();
}

TEST(Routing, PolicyFieldsOutOfRangeAreRefusedNamingTheField) {
  const std::string dir = temp_dir("pol");
  const std::string data = dir + "/ctd.csv";
  write_file(data, ctd_csv(1, -1));
  const std::string good = dir + "/good.json";
  write_file(good, fig714_policy().dump());
  CliRun r = cli({"route", "--policy", good, "--data", data, "--json"});
  ASSERT_EQ(r.code, 0) << r.out;
  struct C {
    std::string ptr;
    json value;
    std::string field;
  };
  for (const C& c : std::vector<C>{{"/nodes/0/feature_sd/0", 1e-300, "nodes[0].feature_sd[0]"},
                                   {"/nodes/0/feature_sd/1", 1e308, "nodes[0].feature_sd[1]"},
                                   {"/nodes/0/feature_mean/0", 1e308, "nodes[0].feature_mean[0]"},
                                   {"/nodes/0/feature_mean/0", 1.5, "nodes[0].feature_mean[0]"},
                                   {"/h", 1e308, "h"},
                                   {"/h", -1, "h"},
                                   {"/nodes/0/train_x/0/0", 1e308, "nodes[0].train_x[0][0]"},
                                   {"/nodes/0/train_q/0/1", 1e308, "nodes[0].train_q[0][1]"},
                                   {"/nodes/0/train_q/0/1", -5, "nodes[0].train_q[0][1]"},
                                   {"/nodes/0/q_scale", -1.5, "nodes[0].q_scale"},
                                   {"/nodes/0/q_scale", 15, "nodes[0].q_scale"},
                                   {"/nodes/0/L", 0, "nodes[0].L"},
                                   {"/nodes/0/L", 1e300, "nodes[0].L"},
                                   {"/nodes/0/k", 0, "nodes[0].k"},
                                   {"/nodes/0/k", 4294967297LL, "nodes[0].k"},
                                   {"/nodes/0/reference", 1, "nodes[0].reference"},
                                   {"/nodes/0/reference", 7, "nodes[0].reference"},
                                   {"/nodes/0/reference", -1, "nodes[0].reference"},
                                   {"/nodes/0/child_candidates", json::parse("[[1], [0]]"), "nodes[0].child_candidates"},
                                   {"/nodes/0/child_candidates", json::parse("[[0]]"), "nodes[0].child_candidates"},
                                   {"/nodes/0/prefix_m", json::parse("[5, 11]"), "nodes[0].prefix_m"},
                                   {"/nodes/0/prefix_m", json::parse("[5]"), "nodes[0].prefix_m"},
                                   {"/nodes/0/first_segment", 7, "nodes[0].first_segment"},
                                   {"/nodes/0/first_segment", 0, "nodes[0].first_segment"},
                                   {"/stage_spacing_m", 0, "stage_spacing_m"},
                                   {"/sample_spacing_m", -1, "sample_spacing_m"},
                                   {"/sample_spacing_m", 5000, "sample_spacing_m"},
                                   {"/depth_tolerance_m", -1, "depth_tolerance_m"},
                                   {"/depth_tolerance_m", 1e308, "depth_tolerance_m"},
                                   {"/features/groups", 1e9, "features.groups"},
                                   {"/features/window", -1, "features.window"},
                                   {"/candidates/1/2", 1e308, "candidates[1][2]"},
                                   {"/candidates/1/2", -40, "candidates[1][2]"},
                                   {"/version", 1.5, "version"}}) {
    json p = fig714_policy();
    p[json::json_pointer(c.ptr)] = c.value;
    const std::string f = dir + "/p.json";
    write_file(f, p.dump());
    r = cli({"route", "--policy", f, "--data", data, "--json"});
    EXPECT_EQ(refused_cleanly(r, f, c.field), "") << c.ptr << " = " << c.value.dump();
    EXPECT_EQ(r.out.find("null"), std::string::npos) << r.out;
  }
}

TEST(Routing, CtdLogsThatAreNotAMissionAreRefusedWithTheLine) {
  const std::string dir = temp_dir("ctd");
  const std::string pol = dir + "/p.json";
  write_file(pol, fig714_policy().dump());
  const std::string base = ctd_csv(1, -1);
  auto with_row = [&](int row, const std::string& text) {  // row 1 = first sample
    std::istringstream in(base);
    std::string out, l;
    for (int k = 0; std::getline(in, l); ++k) out += (k == row ? text : l) + "\n";
    return out;
  };
  struct C {
    std::string text, field;
  };
  const std::vector<C> cases = {
      {with_row(10, "13.8,5.07,1e308"), "line 11"},
      {with_row(10, "13.8,5.07,0"), "line 11"},
      {with_row(10, "13.8,5.07,-1500"), "line 11"},
      {with_row(10, "13.8,5.07,0x10"), "line 11"},
      {with_row(10, "13.8,5.07,1500abc"), "line 11"},
      {with_row(10, "13.8,5.07,nan"), "line 11"},
      {with_row(10, "13.8,5.07,9000"), "line 11"},
      {with_row(10, "13.8,5.07,1.5"), "line 11"},
      {with_row(10, "13.8,-5,1500"), "line 11"},
      {with_row(11, "13.84615385,5.07,1501"), "line 12"},  // the range of the row before: a repeated sample
      {"r_m,z_m,c_m_s\n", "(rows)"},
      {"# only a comment\nr_m,z_m,c_m_s\n\n", "(rows)"},
      {"r_m,z_m,c_m_s\n0,5,9000\n", "line 2"},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    const std::string f = dir + "/c" + std::to_string(i) + ".csv";
    write_file(f, cases[i].text);
    const CliRun r = cli({"route", "--policy", pol, "--data", f, "--json"});
    EXPECT_EQ(refused_cleanly(r, f, cases[i].field), "") << "case " << i;
  }
  // The whole log in km/s: every sample 1.5: refused (it changed a decision before).
  {
    std::string km;
    std::istringstream in(base);
    std::string l;
    std::getline(in, l);
    km = l + "\n";
    while (std::getline(in, l)) {
      const auto c = l.rfind(',');
      km += l.substr(0, c) + "," + std::to_string(std::strtod(l.substr(c + 1).c_str(), nullptr) / 1000) + "\n";
    }
    const std::string f = dir + "/km.csv";
    write_file(f, km);
    EXPECT_EQ(refused_cleanly(cli({"route", "--policy", pol, "--data", f}), f, "c_m_s"), "");
  }
  // Duplicated rows (every row twice).
  {
    std::istringstream in(base);
    std::string l, dup;
    std::getline(in, l);
    dup = l + "\n";
    while (std::getline(in, l)) dup += l + "\n" + l + "\n";
    const std::string f = dir + "/dup.csv";
    write_file(f, dup);
    EXPECT_EQ(refused_cleanly(cli({"route", "--policy", pol, "--data", f}), f, "line 3"), "");
  }
  // A segment with a hole: the samples of 400..600 m missing.
  {
    std::istringstream in(base);
    std::string l, hole;
    std::getline(in, l);
    hole = l + "\n";
    while (std::getline(in, l)) {
      const double r = std::strtod(l.c_str(), nullptr);
      if (r < 400 || r > 600) hole += l + "\n";
    }
    const std::string f = dir + "/hole.csv";
    write_file(f, hole);
    const CliRun r = cli({"route", "--policy", pol, "--data", f});
    EXPECT_EQ(refused_cleanly(r, f, "gap"), "");
  }
}

// A log that ends mid-leg is checked against the depth along the leg just decided, not the
// waypoint's depth.
TEST(Routing, LogEndingMidLegFollowsTheDecidedLeg) {
  const std::string dir = temp_dir("midleg");
  const std::string pol = dir + "/p.json";
  write_file(pol, fig714_policy().dump());
  // Blue (40 m) is chosen when the second half reads higher.
  const std::string f = dir + "/blue.csv";
  write_file(f, ctd_csv(-1, 1, 40, 1400));  // 400 m down the leg 10 -> 40 m: 22 m deep
  CliRun r = cli({"route", "--policy", pol, "--data", f, "--json"});
  ASSERT_EQ(r.code, 0) << r.out;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["stage"], 1);
  EXPECT_EQ(j["next_waypoint"]["depth_m"], 40.0);
  EXPECT_EQ(j["decision"]["chosen"], 1);
  for (const auto& s : j["decision"]["score"]) EXPECT_TRUE(s.is_number()) << r.out;
  // The same samples when the policy chose red (20 m): off the leg 10 -> 20 m, refused.
  const std::string g = dir + "/red.csv";
  write_file(g, ctd_csv(1, -1, 40, 1400));
  r = cli({"route", "--policy", pol, "--data", g});
  EXPECT_EQ(refused_cleanly(r, g, "leg 1 -> 2"), "");
}

}  // namespace
}  // namespace areabench::robust
