// areabench import netcdf: a vertical section cut out of gridded NetCDF fields (temperature and
// salinity, or sound speed; bathymetry or relief) between two geographic points, written as a
// validated instance file (atomically). See io/README.md.
#include <cmath>
#include <iostream>
#include <sstream>

#include "areabench/instance.hpp"
#include "areabench/io/netcdf.hpp"
#include "areabench/io/section_import.hpp"
#include "common.hpp"

namespace areabench::cli {

namespace {

io::LatLon parse_point(const std::string& opt, const std::string& text) {
  double lat = 0, lon = 0;
  char comma = 0;
  std::istringstream is(text);
  if (!(is >> lat >> comma >> lon) || comma != ',' || !(is >> std::ws).eof() || std::abs(lat) > 90 || lon < -180 || lon > 360)
    throw Exit{kExitBadInput, opt + " '" + text + "': expected LAT,LON in degrees (latitude -90..90, longitude -180..360)"};
  return {lat, lon};
}

// "START:STOP:STEP" or "z0,z1,...".
std::vector<double> parse_levels(const std::string& text) {
  std::vector<double> z;
  if (text.find(':') != std::string::npos) {
    double a = 0, b = 0, h = 0;
    char c1 = 0, c2 = 0;
    std::istringstream is(text);
    if (!(is >> a >> c1 >> b >> c2 >> h) || c1 != ':' || c2 != ':' || !(h > 0) || !(b > a) || a < 0 || (b - a) / h > 10000)
      throw Exit{kExitBadInput, "--levels '" + text + "': expected START:STOP:STEP in metres (0 <= START < STOP, STEP > 0)"};
    for (int k = 0; a + k * h <= b + 1e-9 * h; ++k) z.push_back(a + k * h);
    return z;
  }
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size() || !std::isfinite(v) || v < 0 || (!z.empty() && !(v > z.back())))
      throw Exit{kExitBadInput, "--levels: expected increasing depths >= 0 m (z0,z1,... or START:STOP:STEP), got '" + item + "'"};
    z.push_back(v);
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

void write_checked(const std::string& path, const std::string& text) {
  // Validate with the instance parser first: only a valid instance reaches `path`.
  parse_instance(text, path);
  write_file_atomic(path, text);
}

}  // namespace

void add_import(CLI::App& app) {
  auto* imp = app.add_subcommand("import", "Import real ocean data as an instance");
  imp->require_subcommand(1);
  auto* c = imp->add_subcommand("netcdf", "Cut a vertical section out of gridded NetCDF fields into an instance file");
  struct Opts {
    std::string temp, salt, cs, bathy, spread_t, spread_s, spread_c, from, to, levels, out, formula = "unesco",
        pressure = "leroy-parthiot";
    int time = -1;
    bool no_acoustics = false;
    io::ImportOptions o;
    CLI::App* app = nullptr;
  };
  auto s = std::make_shared<Opts>();
  auto& o = s->o;
  s->app = c;
  c->add_option("--temp", s->temp, "temperature FILE[:VAR] (default VAR TEMP), degrees C (ITS-90)");
  c->add_option("--salt", s->salt, "salinity FILE[:VAR] (default VAR SALT), practical salinity");
  c->add_option("--sound-speed", s->cs, "sound speed FILE[:VAR] (default VAR SOUND_SPEED), m/s, instead of --temp/--salt");
  c->add_option("--bathymetry", s->bathy, "bathymetry or relief FILE[:VAR] (default VAR ROSE); heights (negative under water) unless positive=down or a depth standard_name")->required();
  c->add_option("--spread-temp", s->spread_t, "temperature FILE[:VAR] with a time/ensemble dimension: sigma from its spread");
  c->add_option("--spread-salt", s->spread_s, "salinity FILE[:VAR] with a time/ensemble dimension: sigma from its spread");
  c->add_option("--spread-sound-speed", s->spread_c, "sound speed FILE[:VAR] with a time/ensemble dimension: sigma from its spread");
  c->add_option("--time", s->time, "index of the time/ensemble dimension of the mean fields (default: average of all members)");
  c->add_option("--from", s->from, "section start LAT,LON (degrees; r = 0, the AUV start and the hydrophone)")->required();
  c->add_option("--to", s->to, "section direction and end LAT,LON (cut to a whole number of stages)")->required();
  c->add_option("--dr", o.svp_range_step_m, "SVP grid range step, m")->capture_default_str();
  c->add_option("--levels", s->levels, "SVP depths: START:STOP:STEP or z0,z1,... m (default 0:5:deepest seabed, at most 100)");
  c->add_option("--stage-spacing", o.stage_spacing_m, "waypoint spacing, m")->capture_default_str();
  c->add_option("--bathymetry-step", o.bathymetry_step_m, "bathymetry sample spacing along the section, m")->capture_default_str();
  c->add_option("--formula", s->formula, "sound-speed equation: unesco (Chen-Millero, Wong-Zhu 1995) or mackenzie (1981)")->capture_default_str();
  c->add_option("--pressure", s->pressure, "pressure from depth for unesco: leroy-parthiot (1998) or saunders (1981)")->capture_default_str();
  c->add_option("--sigma-floor", o.sigma_floor_m_s, "smallest prior sigma, m/s")->capture_default_str();
  c->add_option("--displacement-rms", o.displacement_rms_m, "xi of the parametric sigma when only a mean is given, m")->capture_default_str();
  c->add_option("--Lr", o.Lr_m, "horizontal correlation length of C1, m (thesis MB06)")->capture_default_str();
  c->add_option("--Lz", o.Lz_m, "vertical correlation length of C1, m (thesis MB06)")->capture_default_str();
  c->add_option("--noise", o.noise_variance, "noise variance R_omega of one CTD sample, (m/s)^2")->capture_default_str();
  c->add_option("--unresolved", o.unresolved_variance, "unresolved variance Lambda_c2, (m/s)^2")->capture_default_str();
  c->add_option("--depth-min", o.depth_min_m, "AUV UB, m")->capture_default_str();
  c->add_option("--depth-max", o.depth_max_m, "AUV LB, m (default: deepest level keeping the clearance over the shallowest seabed)");
  c->add_option("--level-spacing", o.level_spacing_m, "graph level spacing VR, m")->capture_default_str();
  c->add_option("--max-pitch", o.max_pitch_deg, "AUV max pitch, degrees")->capture_default_str();
  c->add_option("--clearance", o.seabed_clearance_m, "seabed clearance, m")->capture_default_str();
  c->add_option("--speed", o.speed_m_s, "AUV speed, m/s")->capture_default_str();
  c->add_option("--oa-dr", o.oa_range_step_m, "OA grid range step, m")->capture_default_str();
  c->add_option("--oa-dz", o.oa_depth_step_m, "OA grid depth step, m")->capture_default_str();
  c->add_option("--frequency", o.frequency_hz, "acoustic frequency, Hz")->capture_default_str();
  c->add_option("--hydrophone-depth", o.hydrophone_depth_m, "hydrophone depth, m (default min(50, half the depth at r = 0))");
  c->add_flag("--no-acoustics", s->no_acoustics, "write no acoustics block");
  c->add_option("--name", o.name, "instance name");
  c->add_option("--description", o.description, "instance description");
  c->add_flag("--no-date", [s](std::int64_t) { s->o.with_date = false; }, "leave provenance.date out (reproducible files)");
  c->add_option("--out,-o", s->out, "instance file to write")->required();
  c->callback([s] {
    auto& o = s->o;
    o.temperature = source(s->temp, "TEMP");
    o.salinity = source(s->salt, "SALT");
    o.sound_speed = source(s->cs, "SOUND_SPEED");
    o.bathymetry = source(s->bathy, "ROSE");
    o.spread_temperature = source(s->spread_t, "TEMP");
    o.spread_salinity = source(s->spread_s, "SALT");
    o.spread_sound_speed = source(s->spread_c, "SOUND_SPEED");
    if (s->time >= 0) o.time_index = s->time;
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
      if (opt->get_type_size() != 0)
        for (const auto& v : opt->results()) o.command += " " + shell_word(v);
    }
    const io::ImportResult r = io::import_section(o);
    write_checked(s->out, io::format_instance(r.instance));
    std::printf("wrote %s: %.1f km of %.1f km at bearing %.2f deg, %lld water SVP points (%lld filled), sigma from %lld member(s)\n",
                s->out.c_str(), r.section_m / 1000, r.distance_m / 1000, r.bearing_deg, r.water_points, r.filled_points,
                r.members);
  });
}

}  // namespace areabench::cli
