// Instance files (issue 8, classes 2-5): derived counts bounded before allocating, physical
// ranges, no NaN/inf result, explicit null / duplicate keys / number overflow refused, control
// characters refused, the parsed Instance as the only reader. Every refusal: exit 2 naming the
// file and the field, under 2 s and 1 GB (robust::refused_cleanly).
#include <gtest/gtest.h>

#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <tuple>

#include "robust_helpers.hpp"

namespace areabench::robust {
namespace {

using json = nlohmann::json;

json bundled(const std::string& name) {
  return json::parse(read_file(source_path("instances/" + name)), nullptr, true, /*ignore_comments=*/true);
}

// Writes doc with doc[ptr] = value to a temp file; returns the path.
std::string mutant(const std::string& base, const std::string& ptr, const json& value, const std::string& tag) {
  json d = bundled(base);
  d[json::json_pointer(ptr)] = value;
  const std::string f = temp_dir(tag) + "/" + tag + ".json";
  write_file(f, d.dump(2));
  return f;
}

std::string field_of(const std::string& ptr) {  // "/auv/ctd_rate_hz" -> "auv.ctd_rate_hz"
  std::string f = ptr.substr(1);
  for (auto& c : f)
    if (c == '/') c = '.';
  return f;
}

struct Case {
  std::string base, ptr;
  json value;
  std::string field;  // expected in the message ("" = the pointer's own field)
};

void expect_refused(const std::vector<Case>& cases, const std::string& command = "validate",
                    const std::vector<std::string>& must_mention = {}) {
  int i = 0;
  for (const auto& c : cases) {
    const std::string f = mutant(c.base, c.ptr, c.value, "case" + std::to_string(i++));
    const CliRun r = cli({command, f});
    const std::string field = c.field.empty() ? field_of(c.ptr) : c.field;
    EXPECT_EQ(refused_cleanly(r, f, field), "") << c.base << " " << c.ptr << " = " << c.value.dump();
    for (const auto& m : must_mention) EXPECT_NE(r.out.find(m), std::string::npos) << c.ptr << ": " << r.out;
  }
}

// Class 2: counts derived from user numbers (issue 8, defect 2 and 3): wide type, a documented
// limit, refused before allocating with the limit and the variable that raises it.
TEST(Counts, SamplesGraphGridsBoundedBeforeAllocating) {
  expect_refused({{"mb06-b5.json", "/auv/ctd_rate_hz", 1e7, ""}, {"mb06-b5.json", "/auv/ctd_rate_hz", 1e6, ""}});
  expect_refused({{"mb06-b5.json", "/auv/ctd_rate_hz", 1e4, ""},
                  {"mb06-b5.json", "/auv/ctd_rate_hz", 500, ""},
                  {"mb06-b5.json", "/auv/speed_m_s", 1e-300, ""},
                  {"mb06-b5.json", "/auv/speed_m_s", 1e-6, ""},
                  {"small.json", "/auv/ctd_rate_hz", 5e3, ""}},
                 "validate", {"limit", "AREABENCH_MAX_SAMPLES"});
  expect_refused({{"mb06-b5.json", "/graph/level_spacing_m", 0.006, ""},
                  {"deep-shelf.json", "/graph/level_spacing_m", 0.03, ""},
                  {"mb06-b5.json", "/graph/level_spacing_m", 1e-300, ""}},
                 "validate", {"limit"});
  expect_refused({{"mb06-b5.json", "/section/max_range_m", 1e308, ""},
                  {"mb06-b5.json", "/acoustics/tl_grid/depth_step_m", 1e-6, ""},
                  {"mb06-b5.json", "/acoustics/pe/dr_m", 1e-4, ""},
                  {"mb06-b5.json", "/acoustics/pe/dz_m", 1e-5, ""},
                  {"mb06-b5.json", "/oa_grid/depth_step_m", 1e-6, ""},
                  {"mb06-b5.json", "/svp/grid/depths_m/step", 1e-6, ""}});
}

TEST(Counts, LimitIsRaisedAndLoweredByTheEnvironment) {
  const std::string f = source_path("instances/mb06-b5.json");
  const CliRun ok = cli({"validate", f});
  ASSERT_EQ(ok.code, 0) << ok.out;
  const CliRun low = cli({"validate", f}, 20, 4096, {"AREABENCH_MAX_SAMPLES=100"});
  EXPECT_EQ(refused_cleanly(low, f, "auv."), "");
  EXPECT_NE(low.out.find("limit of 100"), std::string::npos) << low.out;
  const CliRun mem = cli({"validate", f}, 20, 4096, {"AREABENCH_MAX_MEMORY_MB=0.01"});
  EXPECT_EQ(refused_cleanly(mem, f, ""), "");
  EXPECT_NE(mem.out.find("AREABENCH_MAX_MEMORY_MB"), std::string::npos) << mem.out;
  const CliRun bad = cli({"validate", f}, 20, 4096, {"AREABENCH_MAX_SAMPLES=lots"});
  EXPECT_EQ(refused_cleanly(bad, "", "AREABENCH_MAX_SAMPLES"), "");
  // 20 Hz is 260 000 samples per path: inside the default limit, outside a lowered one.
  const std::string fast = mutant("mb06-b5.json", "/auv/ctd_rate_hz", 20, "fast");
  EXPECT_EQ(cli({"validate", fast}).code, 0);
  EXPECT_EQ(cli({"validate", fast}, 20, 4096, {"AREABENCH_MAX_SAMPLES=1e5"}).code, 2);
}

// RAM inputs (tl --ram-in): the PE grid is sized before allocating.
TEST(Counts, RamInputGridsBounded) {
  const std::string dir = temp_dir("ram");
  const std::string ram = read_file(source_path("tests/pe/data/ram.in"));
  auto with_line = [&](int line_no, const std::string& replacement, const std::string& tag) {
    std::istringstream in(ram);
    std::string out, line;
    for (int k = 1; std::getline(in, line); ++k) out += (k == line_no ? replacement : line) + "\n";
    const std::string f = dir + "/" + tag + ".in";
    write_file(f, out);
    return f;
  };
  for (const auto& [line, text, tag] : std::vector<std::tuple<int, std::string, std::string>>{
           {4, "1000.0 1e-4 2 500.0      zmax, dz, ndz, zmplt", "dz"},
           {3, "50000.0 1e-3 1         rmax, dr, ndr", "dr"},
           {5, "1e308 8 1 0.0          c0, np, ns, rs", "c0"}}) {
    const std::string f = with_line(line, text, tag);
    const CliRun r = cli({"tl", "--ram-in", f, "--line", dir + "/" + tag + ".line"});
    EXPECT_EQ(refused_cleanly(r, f, ""), "") << tag;
  }
}

// Class 3: physical ranges; no NaN or infinity with exit 0.
TEST(Ranges, PhysicalInputsAndFiniteObjectives) {
  expect_refused({{"mb06-b5.json", "/section/bathymetry_m/shelf_break/deep_depth_m", 1e308, ""},
                  {"small.json", "/section/bathymetry_m/0/1", 1e308, "section.bathymetry_m[0][1]"},
                  {"mb06-b5.json", "/section/sediment/density_g_cm3", 1e308, ""},
                  {"mb06-b5.json", "/section/sediment/sound_speed_m_s/0/1", 1e308, "section.sediment.sound_speed_m_s[0][1]"},
                  {"mb06-b5.json", "/svp/unresolved_variance_m2_s2", 1e308, ""},
                  {"mb06-b5.json", "/svp/noise_variance_m2_s2", 1e308, ""},
                  {"mb06-b5.json", "/svp/Lr_m", 1e308, ""},
                  {"mb06-b5.json", "/acoustics/pe/c0_m_s", 1e308, ""},
                  {"mb06-b5.json", "/acoustics/frequency_hz", 1e308, ""},
                  {"mb06-b5.json", "/acoustics/alpha", 2, ""},
                  {"mb06-b5.json", "/auv/depth_max_m", 1e308, ""}});
  // Accepted inputs give finite figures (the JSON has no null objective value); no acoustics,
  // so that no TL Jacobian is computed here.
  json d = bundled("small.json");
  d.erase("acoustics");
  const std::string f = temp_dir("finite") + "/finite.json";
  write_file(f, d.dump());
  const CliRun r = cli({"evaluate", f, "--path", "5,25,45,65,45,25,5", "--json"});
  ASSERT_EQ(r.code, 0) << r.out;
  const json j = json::parse(r.out);
  for (const auto& [k, v] : j.at("objectives").items()) EXPECT_TRUE(v.at("value").is_number()) << k;
}

TEST(Json, NumberOverflowIsBadInput) {
  const std::string dir = temp_dir("overflow");
  std::string text = read_file(source_path("instances/mb06-b5.json"));
  const auto at = text.find("\"Lr_m\": 1000");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 12, "\"Lr_m\": 1e400");
  write_file(dir + "/o.json", text);
  EXPECT_EQ(refused_cleanly(cli({"validate", dir + "/o.json"}), dir + "/o.json", "svp.Lr_m"), "");
}

// Class 4: an explicit null is an error naming the field, for every optional field; so is a
// duplicate key, at any depth.
TEST(Json, ExplicitNullIsAnErrorForEveryField) {
  std::vector<Case> cases;
  for (const std::string base : {"mb06-b5.json", "small.json"}) {
    const json d = bundled(base);
    // Every member present in the file, at every depth (required and optional alike).
    std::function<void(const json&, const std::string&)> walk = [&](const json& n, const std::string& ptr) {
      if (!n.is_object()) return;
      for (auto it = n.begin(); it != n.end(); ++it) {
        if (it.key() == "$schema") continue;
        const std::string p = ptr + "/" + it.key();
        cases.push_back({base, p, nullptr, ""});
        walk(it.value(), p);
      }
    };
    walk(d, "");
  }
  // Optional fields absent from the bundled files, and whole optional blocks.
  for (const std::string p : {"/acoustics/tl_grid/min_range_m", "/acoustics/tl_grid/max_depth_m", "/acoustics/tl_weights",
                              "/acoustics/pe/stability_constraints", "/acoustics/pe/stability_range_m",
                              "/acoustics/pe/max_depth_m", "/acoustics/pe/absorbing_layer_m", "/weights", "/best_known"})
    cases.push_back({"mb06-b5.json", p, nullptr, ""});
  ASSERT_GT(cases.size(), 60u);
  expect_refused(cases, "validate", {"null"});
  // "acoustics": null makes up no set-up from built-in defaults.
  expect_refused({{"small.json", "/acoustics", nullptr, ""}}, "validate", {"null"});
}

TEST(Json, DuplicateKeysAreAnError) {
  const std::string dir = temp_dir("dup");
  const std::string text = read_file(source_path("instances/mb06-b5.json"));
  struct D {
    std::string find, insert, field;
  };
  for (const auto& d : std::vector<D>{{"\"name\": \"mb06-b5\",", "\"name\": \"other\",", "name"},
                                      {"\"ctd_rate_hz\": 1,", "\"ctd_rate_hz\": 2,", "auv.ctd_rate_hz"},
                                      {"\"dr_m\": 10,", "\"dr_m\": 20,", "acoustics.pe.dr_m"}}) {
    std::string t = text;
    const auto at = t.find(d.find);
    ASSERT_NE(at, std::string::npos) << d.find;
    t.insert(at + d.find.size(), " " + d.insert);
    const std::string f = dir + "/" + d.field + ".json";
    write_file(f, t);
    const CliRun r = cli({"validate", f});
    EXPECT_EQ(refused_cleanly(r, f, d.field), "");
    EXPECT_NE(r.out.find("duplicate"), std::string::npos) << r.out;
  }
}

// Class 1 (validate side): control characters have no place in a name or a description.
TEST(Text, ControlCharactersRefused) {
  expect_refused({{"small.json", "/name", "x\nsystem 'touch /tmp/areabench-pwned'", ""},
                  {"small.json", "/name", "tab\there", ""},
                  {"small.json", "/name", "esc\x1b[31m", ""},
                  {"small.json", "/name", "", ""},
                  {"small.json", "/description", "line\nbreak", ""},
                  {"mb06-b5.json", "/name", std::string(300, 'n'), ""}});
}

// Class 5: the parsed Instance says whether there is an acoustic set-up; nothing re-reads JSON.
TEST(Instance, AcousticsOnlyWhenTheFileHasThem) {
  json d = bundled("small.json");
  d.erase("acoustics");
  const std::string f = temp_dir("noac") + "/noac.json";
  write_file(f, d.dump());
  const CliRun none = cli({"tl", f, "--json"});
  EXPECT_EQ(refused_cleanly(none, f, ""), "");
  EXPECT_NE(none.out.find("acoustics"), std::string::npos) << none.out;
  const CliRun ev = cli({"evaluate", f, "--path", "5,25,45,65,45,25,5", "--json"});
  ASSERT_EQ(ev.code, 0) << ev.out;
  EXPECT_EQ(ev.out.find("linear_tl"), std::string::npos) << ev.out;
  EXPECT_NE(ev.out.find("svp_variance.reduction"), std::string::npos) << ev.out;
}

}  // namespace
}  // namespace areabench::robust
