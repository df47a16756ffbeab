// areabench import netcdf: a vertical section cut out of gridded NetCDF fields (temperature and
// salinity, or sound speed; bathymetry or relief) between two geographic points, written as a
// validated instance file (atomically). See io/README.md.
#include <cmath>
#include <iostream>
#include <optional>
#include <sstream>

#include "areabench/errors.hpp"
#include "areabench/fileio.hpp"
#include "areabench/instance.hpp"
#include "areabench/params.hpp"
#include "areabench/protocol.hpp"
#include "areabench/io/netcdf.hpp"
#include "areabench/io/section_import.hpp"
#include "areabench/status_line.hpp"
#include "common.hpp"

namespace areabench::cli {

namespace {

// A decimal number (params.hpp's strict parser: no hex, "nan", "inf", sign '+' or blanks).
std::optional<double> decimal(const std::string& t) { return parse_number(t); }

io::LatLon parse_point(const std::string& opt, const std::string& text) {
  const auto comma = text.find(',');
  const auto lat = comma == std::string::npos ? std::nullopt : decimal(text.substr(0, comma));
  const auto lon = comma == std::string::npos ? std::nullopt : decimal(text.substr(comma + 1));
  if (!lat || !lon || std::abs(*lat) > 90 || *lon < -180 || *lon > 360)
    throw Exit{kExitBadInput, opt + " '" + text + "': expected LAT,LON in decimal degrees (latitude -90..90, longitude -180..360)"};
  return {*lat, *lon};
}

// "START:STOP:STEP" or "z0,z1,...".
std::vector<double> parse_levels(const std::string& text) {
  std::vector<double> z;
  const std::string what = "--levels '" + text + "': ";
  if (text.find(':') != std::string::npos) {
    const auto c1 = text.find(':'), c2 = text.find(':', c1 + 1);
    const auto a = decimal(text.substr(0, c1));
    const auto b = c2 == std::string::npos ? std::nullopt : decimal(text.substr(c1 + 1, c2 - c1 - 1));
    const auto h = c2 == std::string::npos ? std::nullopt : decimal(text.substr(c2 + 1));
    if (!a || !b || !h || !(*h > 0) || !(*b > *a) || *a < 0 || *b > 11000)
      throw Exit{kExitBadInput, what + "expected START:STOP:STEP in decimal metres (0 <= START < STOP <= 11000, STEP > 0)"};
    if ((*b - *a) / *h > 100000)
      throw Exit{kExitBadInput, what + "expected at most 100000 depths (STEP >= " + format_value((*b - *a) / 100000) + " m)"};
    for (int k = 0; *a + k * *h <= *b + 1e-9 * *h; ++k) z.push_back(*a + k * *h);
    return z;
  }
  size_t pos = 0;
  for (;;) {
    const size_t comma = text.find(',', pos);
    const std::string item = text.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    const auto v = decimal(item);
    if (!v || *v < 0 || *v > 11000 || (!z.empty() && !(*v > z.back())))
      throw Exit{kExitBadInput, what + "expected increasing decimal depths in [0, 11000] m (z0,z1,... or START:STOP:STEP), got '" + item + "'"};
    z.push_back(*v);
    if (z.size() > 100000) throw Exit{kExitBadInput, what + "expected at most 100000 depths"};
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  return z;
}

// A shell word: quoted when it holds anything but [A-Za-z0-9_./:,=+-].
std::string shell_word(const std::string& v) {
  const bool plain = !v.empty() && v.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_./:,=+-") == std::string::npos;
  if (plain) return v;
  std::string q = "'";
  for (char ch : v) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

io::FieldSource source(const std::string& spec, const std::string& def) {
  if (spec.empty()) return {};
  auto [f, v] = io::split_file_var(spec, def);
  return {f, v};
}

// The import options that change an instance field the validation refused.
std::string import_fix(const std::string& field) {
  auto starts = [&](const char* p) { return field.rfind(p, 0) == 0; };
  if (starts("graph") || starts("auv"))
    return "--depth-max / --depth-min, --level-spacing, --clearance, --max-pitch or --stage-spacing, or a shorter "
           "section (--to) that ends before the seabed rises";
  if (starts("acoustics")) return "--frequency or --hydrophone-depth, or --no-acoustics";
  if (starts("svp")) return "--levels, --dr, --sigma-floor or the correlation options";
  if (starts("oa_grid")) return "--oa-dr / --oa-dz";
  return "the import options";
}

void write_checked(const std::string& path, const std::string& text) {
  // The one validation of every command (protocol.hpp) first: only a valid instance reaches `path`.
  try {
    validate_instance(parse_instance(text, path));
  } catch (const InputError& e) {
    throw Exit{kExitBadInput, "import netcdf: the section cut from the inputs is not a usable instance, so " + path +
                                  " was not written: field '" + e.field() + "': expected " + e.expected() +
                                  ". Change " + import_fix(e.field())};
  }
  write_file_atomic(path, text);
}

}  // namespace

void add_import(CLI::App& app) {
  auto* imp = app.add_subcommand("import", "Import real ocean data as an instance");
  imp->require_subcommand(1);
  auto* c = imp->add_subcommand("netcdf", "Cut a vertical section out of gridded NetCDF fields into an instance file");
  struct Num {  // a numeric option read as text, parsed strictly in the callback
    std::string name, text;
    double* target = nullptr;
    std::optional<double>* optional = nullptr;
  };
  struct Opts {
    std::string temp, salt, cs, bathy, spread_t, spread_s, spread_c, from, to, levels, out, formula = "unesco",
        pressure = "leroy-parthiot", time;
    bool no_acoustics = false;
    io::ImportOptions o;
    std::vector<Num> nums;
    CLI::App* app = nullptr;
  };
  auto s = std::make_shared<Opts>();
  auto& o = s->o;
  s->app = c;
  s->nums.reserve(32);  // stable addresses for CLI11
  auto number = [&](const std::string& name, double* target, const std::string& help) {
    s->nums.push_back({name, "", target, nullptr});
    c->add_option(name, s->nums.back().text, help)->default_str(format_value(*target));
  };
  auto optional_number = [&](const std::string& name, std::optional<double>* target, const std::string& help) {
    s->nums.push_back({name, "", nullptr, target});
    c->add_option(name, s->nums.back().text, help);
  };
  c->add_option("--temp", s->temp, "temperature FILE[:VAR] (default VAR TEMP), degrees C (ITS-90)");
  c->add_option("--salt", s->salt, "salinity FILE[:VAR] (default VAR SALT), practical salinity");
  c->add_option("--sound-speed", s->cs, "sound speed FILE[:VAR] (default VAR SOUND_SPEED), m/s, instead of --temp/--salt");
  c->add_option("--bathymetry", s->bathy, "bathymetry or relief FILE[:VAR] (default VAR ROSE); heights (negative under water) unless positive=down or a depth standard_name")->required();
  c->add_option("--spread-temp", s->spread_t, "temperature FILE[:VAR] with a time/ensemble dimension: sigma from its spread");
  c->add_option("--spread-salt", s->spread_s, "salinity FILE[:VAR] with a time/ensemble dimension: sigma from its spread");
  c->add_option("--spread-sound-speed", s->spread_c, "sound speed FILE[:VAR] with a time/ensemble dimension: sigma from its spread");
  c->add_option("--time", s->time, "index >= 0 of the time/ensemble dimension of the mean fields (default: average of all members)");
  c->add_option("--from", s->from, "section start LAT,LON (degrees; r = 0, the AUV start and the hydrophone)")->required();
  c->add_option("--to", s->to, "section direction and end LAT,LON (cut to a whole number of stages)")->required();
  number("--dr", &o.svp_range_step_m, "SVP grid range step, m");
  c->add_option("--levels", s->levels, "SVP depths: START:STOP:STEP or z0,z1,... m (default 0:5:deepest seabed, at most 100)");
  number("--stage-spacing", &o.stage_spacing_m, "waypoint spacing, m");
  number("--bathymetry-step", &o.bathymetry_step_m, "bathymetry sample spacing along the section, m");
  optional_number("--min-seabed", &o.min_seabed_m,
                  "lower bathymetry samples shallower than this to it, m (a deliberate change of the data, in the provenance)");
  c->add_option("--formula", s->formula, "sound-speed equation: unesco (Chen-Millero, Wong-Zhu 1995) or mackenzie (1981)")->capture_default_str();
  c->add_option("--pressure", s->pressure, "pressure from depth for unesco: leroy-parthiot (1998) or saunders (1981)")->capture_default_str();
  number("--sigma-floor", &o.sigma_floor_m_s, "smallest prior sigma, m/s, in [0, 100]");
  number("--displacement-rms", &o.displacement_rms_m, "xi of the parametric sigma when only a mean is given, m");
  number("--Lr", &o.Lr_m, "horizontal correlation length of C1, m (thesis MB06)");
  number("--Lz", &o.Lz_m, "vertical correlation length of C1, m (thesis MB06)");
  number("--noise", &o.noise_variance, "noise variance R_omega of one CTD sample, (m/s)^2");
  number("--unresolved", &o.unresolved_variance, "unresolved variance Lambda_c2, (m/s)^2");
  number("--depth-min", &o.depth_min_m, "AUV UB, m");
  optional_number("--depth-max", &o.depth_max_m, "AUV LB, m (default: deepest level keeping the clearance over the shallowest seabed)");
  number("--level-spacing", &o.level_spacing_m, "graph level spacing VR, m");
  number("--max-pitch", &o.max_pitch_deg, "AUV max pitch, degrees");
  number("--clearance", &o.seabed_clearance_m, "seabed clearance, m");
  number("--speed", &o.speed_m_s, "AUV speed, m/s");
  number("--oa-dr", &o.oa_range_step_m, "OA grid range step, m");
  number("--oa-dz", &o.oa_depth_step_m, "OA grid depth step, m");
  number("--frequency", &o.frequency_hz, "acoustic frequency, Hz");
  optional_number("--hydrophone-depth", &o.hydrophone_depth_m, "hydrophone depth, m (default min(50, half the depth at r = 0))");
  c->add_flag("--no-acoustics", s->no_acoustics, "write no acoustics block");
  c->add_option("--name", o.name, "instance name");
  c->add_option("--description", o.description, "instance description");
  c->add_flag("--no-date", [s](std::int64_t) { s->o.with_date = false; }, "leave provenance.date out (reproducible files)");
  c->add_option("--out,-o", s->out, "instance file to write")->required();
  c->callback([s] {
    auto& o = s->o;
    // Numbers: decimal only (no hex, nan, inf); ranges are checked by the importer, naming the option.
    for (const Num& n : s->nums) {
      if (s->app->get_option(n.name)->count() == 0) continue;
      const auto v = decimal(n.text);
      if (!v) throw Exit{kExitBadInput, n.name + " = '" + n.text + "': expected a finite decimal number"};
      if (n.target) *n.target = *v;
      else *n.optional = *v;
    }
    o.temperature = source(s->temp, "TEMP");
    o.salinity = source(s->salt, "SALT");
    o.sound_speed = source(s->cs, "SOUND_SPEED");
    o.bathymetry = source(s->bathy, "ROSE");
    o.spread_temperature = source(s->spread_t, "TEMP");
    o.spread_salinity = source(s->spread_s, "SALT");
    o.spread_sound_speed = source(s->spread_c, "SOUND_SPEED");
    if (s->app->get_option("--time")->count() > 0)
      o.time_index = static_cast<int>(parse_int_option("--time", s->time, 0, 2147483647, "a time/ensemble index"));
    o.from = parse_point("--from", s->from);
    o.to = parse_point("--to", s->to);
    if (!s->levels.empty()) o.levels_m = parse_levels(s->levels);
    o.formula = io::parse_sound_speed_formula(s->formula);
    o.pressure = io::parse_pressure_formula(s->pressure);
    o.acoustics = !s->no_acoustics;
    // The exact command, every option given (--out aside), for the provenance.
    o.command = "areabench import netcdf";
    for (const CLI::Option* opt : s->app->get_options()) {
      if (opt->count() == 0 || opt->get_lnames().empty() || opt->get_lnames().front() == "out" || opt->get_lnames().front() == "help") continue;
      o.command += " --" + opt->get_lnames().front();
      if (opt->get_expected_max() != 0)  // a flag (--no-date, --no-acoustics) takes no value
        for (const auto& v : opt->results()) o.command += " " + shell_word(v);
    }
    check_output_path(s->out, "--out");  // before the import's work (areabench/fileio.hpp)
    StatusLine status("import netcdf");  // stderr, on a terminal only
    status.update("reading the fields and building the section" + std::string(o.acoustics ? " (and its acoustics)" : ""));
    const io::ImportResult r = io::import_section(o);
    status.update("writing " + s->out);
    write_checked(s->out, io::format_instance(r.instance));
    status.close();
    std::printf("wrote %s: %.1f km of %.1f km at bearing %.2f deg, %lld water SVP points (%lld filled), sigma from %lld member(s)\n",
                s->out.c_str(), r.section_m / 1000, r.distance_m / 1000, r.bearing_deg, r.water_points, r.filled_points,
                r.members);
  });
}

}  // namespace areabench::cli
