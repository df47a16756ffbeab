// Fleet files (issue 24): several parallel sections at cross-ranges y_m and K vehicles. Every
// section is an ordinary instance parsed by parse_instance; each vehicle's view of its section is
// that instance with the vehicle's auv fields and mission-time range, parsed the same way, so every
// single-section check applies to it.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "areabench/format.hpp"
#include "areabench/graph.hpp"
#include "fleet_parser.hpp"

namespace areabench::detail {

namespace {

constexpr double kMinSpacingM = 1.0;  // sections closer than this in cross-range overlap

// Parses a section document, naming the fleet field on failure.
std::shared_ptr<const Instance> parse_part(const json& doc, const std::string& label, const std::string& fleet_file,
                                           const std::string& field, const std::string& what) {
  try {
    return std::make_shared<const Instance>(parse_instance(doc.dump(), label));
  } catch (const InputError& e) {
    throw InputError(fleet_file, field, what + " (" + e.what() + ")");
  }
}

struct RawSection {
  RawSection(json d, std::string l, std::string s, double y)
      : doc(std::move(d)), label(std::move(l)), source(std::move(s)), y_m(y) {}
  json doc;           // the section's instance document
  std::string label;  // the file its relative paths (CSV grids) resolve against
  std::string source;
  double y_m;
};

RawSection read_section_entry(const JNode& s, const std::string& file, size_t i) {
  s.only({"y_m", "instance"});
  const double y = s.at("y_m").in_range(-1e7, 1e7, "m");
  const JNode in = s.at("instance");
  json doc;
  std::string label = file, source;
  if (in.is_string()) {
    std::filesystem::path p(in.string());
    if (p.is_relative()) p = std::filesystem::path(file).parent_path() / p;
    source = label = p.lexically_normal().string();
    doc = parse_json_text(read_text_file(label, file + ": field '" + in.path() + "'"), label);
  } else if (in.is_object()) {
    doc = in.raw();
  } else {
    in.fail("expected an instance file name (relative to the fleet file) or an inline instance object");
  }
  if (!doc.is_object() || doc.contains("fleet"))
    in.fail("expected a single-section instance (a JSON object without \"fleet\"), section " + std::to_string(i));
  return {std::move(doc), std::move(label), std::move(source), y};
}

void check_spacing(const std::vector<RawSection>& raw, const JNode& secs) {
  for (size_t i = 0; i < raw.size(); ++i)
    for (size_t j = i + 1; j < raw.size(); ++j)
      if (std::abs(raw[i].y_m - raw[j].y_m) < kMinSpacingM)
        secs[j].at("y_m").fail("sections at least " + num(kMinSpacingM) + " m apart in cross-range; section " +
                               std::to_string(i) + " is at y_m = " + num(raw[i].y_m) + " (overlapping sections)");
}

// The separable 3-D prior has one Lr and one Lz for the area.
void check_lengths(const std::vector<std::shared_ptr<const Instance>>& secs, const JNode& jsecs) {
  const SvpPrior& p0 = secs[0]->svp;
  for (size_t j = 1; j < secs.size(); ++j) {
    const SvpPrior& p = secs[j]->svp;
    auto same = [](double a, double b) { return std::abs(a - b) <= 1e-12 * std::max(std::abs(a), std::abs(b)); };
    if (!same(p.Lr_m, p0.Lr_m) || !same(p.Lz_m, p0.Lz_m))
      jsecs[j]
          .at("instance")
          .fail("svp.Lr_m = " + num(p0.Lr_m) + " and svp.Lz_m = " + num(p0.Lz_m) +
                " as section 0 (the 3-D prior is separable: one Lr and Lz for the area), got " + num(p.Lr_m) + " and " +
                num(p.Lz_m));
  }
}

const std::vector<const char*> kAuvKeys = {"speed_m_s",   "ctd_rate_hz",        "max_pitch_deg", "depth_min_m",
                                           "depth_max_m", "seabed_clearance_m", "start_depth_m"};

// The vehicle's view of its section: the section document with the vehicle's auv fields and its
// range cut to the stages every path of which it flies within the mission time.
json vehicle_doc(const JNode& v, const json& sec, double mission_s, const std::string& label, const std::string& file, size_t i) {
  json doc = sec;
  json& auv = doc["auv"];
  if (!auv.is_object()) auv = json::object();
  for (const char* k : kAuvKeys)
    if (v.has(k)) auv[k] = v.raw().at(k);
  if (std::isfinite(mission_s)) {
    // Every segment of a path is at most Δr / cos(θmax) long: N·Δr / cos θ / v <= T for all paths.
    const auto pp = parse_part(doc, label, file, v.path(), "a vehicle that fits its section");
    const Instance& probe = *pp;
    const double dr = probe.graph.stage_spacing_m, v_ms = probe.auv.speed_m_s;
    const double cos_t = std::cos(probe.auv.max_pitch_deg * M_PI / 180);
    const int n = static_cast<int>(std::floor(v_ms * mission_s * cos_t / dr + 1e-9));
    if (n < 1)
      throw InputError(file, "fleet.vehicles[" + std::to_string(i) + "].mission_time_s",
                       "a mission time of at least one stage: " + num(dr) + " m at up to " + num(probe.auv.max_pitch_deg) +
                           " deg pitch and " + num(v_ms) + " m/s takes " + num(dr / cos_t / v_ms) + " s, got " + num(mission_s) +
                           " s (no reachable path)");
    if (n < probe.stages()) doc["section"]["max_range_m"] = n * dr;
  }
  return doc;
}

std::string no_path_text(const PathGraph& g) {
  int k = 1;
  while (k <= g.stages() && !g.stage_nodes(k).empty()) ++k;
  return "no node of stage " + std::to_string(k) + " (range " + num(g.stage_range(k)) +
         " m) is reachable under the vehicle's pitch limit, depth limits and seabed clearance (no reachable path)";
}

}  // namespace

Instance parse_fleet(const json& doc, const std::string& file) {
  JNode root(doc, "", file);
  root.only({"$schema", "name", "description", "fleet"});
  if (auto sc = root.opt("$schema")) (void)sc->string();
  const JNode f = root.at("fleet");
  if (!f.is_object()) f.fail("expected an object");
  f.only({"Ly_m", "mission_time_s", "sections", "vehicles"});
  auto spec = std::make_shared<FleetSpec>();
  spec->Ly_m = f.at("Ly_m").positive();
  if (auto t = f.opt("mission_time_s")) spec->mission_time_s = t->positive();

  const JNode secs = f.at("sections");
  if (!secs.is_array() || secs.size() == 0) secs.fail("expected a non-empty array of sections");
  std::vector<RawSection> raw;
  for (size_t i = 0; i < secs.size(); ++i) raw.push_back(read_section_entry(secs[i], file, i));
  check_spacing(raw, secs);
  std::vector<std::shared_ptr<const Instance>> parsed;
  for (size_t i = 0; i < raw.size(); ++i)
    parsed.push_back(parse_part(raw[i].doc, raw[i].label, file, secs[i].at("instance").path(), "a valid section instance"));
  check_lengths(parsed, secs);

  const JNode vs = f.at("vehicles");
  if (!vs.is_array()) vs.fail("expected an array of vehicles");
  if (vs.size() == 0) vs.fail("at least one vehicle (K >= 1), got an empty array");
  std::vector<double> deepest(raw.size());
  for (size_t j = 0; j < raw.size(); ++j) deepest[j] = parsed[j]->auv.depth_max_m;
  for (size_t i = 0; i < vs.size(); ++i) {
    const JNode v = vs[i];
    if (!v.is_object()) v.fail("expected a vehicle object");
    std::vector<std::string> keys = {"name", "section", "mission_time_s"};
    for (const char* k : kAuvKeys) keys.emplace_back(k);
    v.only({keys.begin(), keys.end()});
    FleetVehicle fv;
    fv.name = v.string_or("name", "v" + std::to_string(i));
    for (const unsigned char c : fv.name)
      if (c < 0x20 || c == 0x7f || fv.name.size() > 200) v.at("name").fail("expected printable text of at most 200 bytes");
    const long long s = v.at("section").integer();
    if (s < 0 || s >= static_cast<long long>(raw.size()))
      v.at("section").fail("a section index in [0, " + std::to_string(raw.size() - 1) + "], got " + std::to_string(s));
    fv.section = static_cast<int>(s);
    fv.mission_time_s = spec->mission_time_s;
    if (auto t = v.opt("mission_time_s")) fv.mission_time_s = t->positive();
    const std::string& field = v.path();
    const json vdoc = vehicle_doc(v, raw[s].doc, fv.mission_time_s, raw[s].label, file, i);
    fv.plan = parse_part(vdoc, raw[s].label, file, field, "a vehicle that fits section " + std::to_string(s));
    const PathGraph g(*fv.plan);
    if (g.stage_nodes(g.stages()).empty())
      throw InputError(file, field, "a vehicle with a feasible path on section " + std::to_string(s) + ": " + no_path_text(g));
    deepest[s] = std::max(deepest[s], fv.plan->auv.depth_max_m);
    spec->vehicles.push_back(std::move(fv));
  }
  for (size_t j = 0; j < raw.size(); ++j) {
    FleetSection fs;
    fs.y_m = raw[j].y_m;
    fs.source = raw[j].source;
    if (deepest[j] > parsed[j]->auv.depth_max_m) {
      json d = raw[j].doc;
      d["auv"]["depth_max_m"] = deepest[j];
      fs.instance = parse_part(d, raw[j].label, file, secs[j].at("instance").path(),
                               "a section whose OA grid reaches the deepest vehicle's depth_max_m = " + num(deepest[j]) + " m");
    } else {
      fs.instance = parsed[j];
    }
    spec->sections.push_back(std::move(fs));
  }

  Instance I = *spec->sections[0].instance;
  I.file = file;
  I.name = root.string_or("name", std::filesystem::path(file).stem().string());
  I.description = root.string_or("description", "");
  if (I.name.empty() || I.name.size() > 200 || I.name.find_first_not_of(' ') == std::string::npos)
    throw InputError(file, "name", "expected a non-empty name of at most 200 bytes");
  I.best_known.clear();
  I.routing.reset();
  I.has_acoustics = false;
  I.raw_json = doc.dump();
  std::string hashes;
  for (const auto& s : spec->sections) hashes += s.instance->content_hash;
  for (const auto& v : spec->vehicles) hashes += v.plan->content_hash;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(fnv1a64(hashes, fnv1a64(I.raw_json))));
  I.content_hash = buf;
  I.fleet = std::move(spec);
  return I;
}

}  // namespace areabench::detail
