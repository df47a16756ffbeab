#include "areabench/io/section_import.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>
#include <sstream>

#include "areabench/errors.hpp"
#include "areabench/format.hpp"
#include "areabench/instance.hpp"
#include "areabench/io/netcdf.hpp"

namespace areabench::io {

namespace {

using ojson = nlohmann::ordered_json;
using Grid = std::vector<std::vector<double>>;  // [range][depth]
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Rounds to a multiple of q = 10^-n, exactly the nearest double of the decimal.
double round_to(double v, double q) {
  const double inv = std::round(1.0 / q);
  return std::round(v * inv) / inv;
}

std::string fmt(double v, int prec = 6) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", prec, v);
  return b;
}

// Linear in depth between data levels, constant above the first level, NaN below the deepest
// valid level (no extrapolation into the seabed of the data set).
double vertical(const std::vector<double>& z, const std::vector<double>& col, double zz) {
  int last = -1;
  for (int k = 0; k < static_cast<int>(z.size()); ++k)
    if (std::isfinite(col[k])) last = k;
  if (last < 0) return kNaN;
  if (zz > z[last]) return kNaN;
  int k = 0;
  while (k + 1 < static_cast<int>(z.size()) && z[k + 1] < zz) ++k;
  if (zz <= z[k]) return std::isfinite(col[k]) ? col[k] : kNaN;
  const double a = col[k], b = col[k + 1];
  if (!std::isfinite(a) || !std::isfinite(b)) return std::isfinite(a) ? a : b;
  return a + (b - a) * (zz - z[k]) / (z[k + 1] - z[k]);
}

struct Loaded {
  GriddedField f;
  std::string role;
  FieldSource src;
};

// Section values of member m: [range][svp depth], NaN where the data set has none.
Grid section_values(const GriddedField& f, int m, const std::vector<LatLon>& pts, const std::vector<double>& depths) {
  Grid g(pts.size(), std::vector<double>(depths.size(), kNaN));
  for (size_t i = 0; i < pts.size(); ++i) {
    const auto col = f.column(m, pts[i]);
    for (size_t j = 0; j < depths.size(); ++j) g[i][j] = vertical(f.depth_m, col, depths[j]);
  }
  return g;
}

// Fills NaNs: downward (and upward) from the nearest valid level of the column, then whole
// columns from the nearest column in range. Throws when nothing is valid.
void fill(Grid& g, const Loaded& L, LatLon a, LatLon b) {
  std::vector<bool> has(g.size(), false);
  for (size_t i = 0; i < g.size(); ++i) {
    auto& c = g[i];
    int first = -1;
    for (size_t j = 0; j < c.size(); ++j)
      if (std::isfinite(c[j])) {
        first = static_cast<int>(j);
        break;
      }
    if (first < 0) continue;
    has[i] = true;
    for (int j = 0; j < first; ++j) c[j] = c[first];
    for (size_t j = first + 1; j < c.size(); ++j)
      if (!std::isfinite(c[j])) c[j] = c[j - 1];
  }
  if (std::none_of(has.begin(), has.end(), [](bool x) { return x; }))
    throw InputError(L.src.file, L.src.variable,
                     "water along the section: every point from (" + fmt(a.lat_deg, 4) + ", " + fmt(a.lon_deg, 4) + ") to (" +
                         fmt(b.lat_deg, 4) + ", " + fmt(b.lon_deg, 4) + ") is masked (land or no data) in " + L.role);
  for (size_t i = 0; i < g.size(); ++i) {
    if (has[i]) continue;
    size_t best = 0;
    long bd = -1;
    for (size_t k = 0; k < g.size(); ++k)
      if (has[k] && (bd < 0 || std::labs(static_cast<long>(k) - static_cast<long>(i)) < bd))
        best = k, bd = std::labs(static_cast<long>(k) - static_cast<long>(i));
    g[i] = g[best];
  }
}

Loaded load(const FieldSource& s, const std::string& role, bool depth, std::optional<int> member, const std::vector<LatLon>& at) {
  // Only the latitude rows the section needs.
  LatBand band{90, -90};
  for (const auto& p : at) band.lo = std::min(band.lo, p.lat_deg), band.hi = std::max(band.hi, p.lat_deg);
  return {read_gridded(s.file, s.variable, depth, member, band), role, s};
}

// Mean-field member mm of a loaded field with M members (broadcast when it has one).
int member_of(const Loaded& L, int m) { return L.f.members == 1 ? 0 : m; }

void check_members(const Loaded& a, const Loaded& b) {
  if (a.f.members > 1 && b.f.members > 1 && a.f.members != b.f.members)
    throw InputError(b.src.file, b.src.variable,
                     std::to_string(a.f.members) + " time/ensemble members like " + a.src.file + ":" + a.src.variable +
                         " (or one), got " + std::to_string(b.f.members));
}

ojson arr(const std::vector<double>& v) {
  ojson a = ojson::array();
  for (double x : v) a.push_back(x);
  return a;
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return b;
}

}  // namespace

namespace {

// Instance limits the importer checks from its options before it reads a field
// (core/src/instance.cpp states the same ones for any instance).
constexpr double kMaxStages = 10000, kMaxCurvePoints = 100000, kMaxAxisPoints = 100000, kMaxSvpPoints = 200000;

struct OptRange {
  const char* option;
  double value, lo, hi;
  bool lo_open;
  const char* unit;
};

void check_range(const OptRange& r) {
  const bool ok = std::isfinite(r.value) && (r.lo_open ? r.value > r.lo : r.value >= r.lo) && r.value <= r.hi;
  if (!ok)
    throw std::invalid_argument(std::string(r.option) + " = " + num(r.value, 6) + ": expected a number in " + (r.lo_open ? "(" : "[") +
                                num(r.lo, 6) + ", " + num(r.hi, 6) + "] " + r.unit);
}

// Every numeric option in its physical range (the instance ranges of instances/README.md), so
// that an option error names the option, never the output file.
void check_options(const ImportOptions& o) {
  const OptRange ranges[] = {
      {"--stage-spacing", o.stage_spacing_m, 0, 1e6, true, "m"},
      {"--dr", o.svp_range_step_m, 0, 1e6, true, "m"},
      {"--bathymetry-step", o.bathymetry_step_m, 0, 1e6, true, "m"},
      {"--sigma-floor", o.sigma_floor_m_s, 0, 100, false, "m/s"},
      {"--displacement-rms", o.displacement_rms_m, 0, 11000, false, "m"},
      {"--Lr", o.Lr_m, 0, 1e7, true, "m"},
      {"--Lz", o.Lz_m, 0, 11000, true, "m"},
      {"--noise", o.noise_variance, 1e-8, 1e4, false, "(m/s)^2"},
      {"--unresolved", o.unresolved_variance, 0, 1e4, false, "(m/s)^2"},
      {"--depth-min", o.depth_min_m, 0, 11000, false, "m"},
      {"--level-spacing", o.level_spacing_m, 0, 11000, true, "m"},
      {"--max-pitch", o.max_pitch_deg, 0, 89.999, true, "degrees"},
      {"--clearance", o.seabed_clearance_m, 0, 11000, false, "m"},
      {"--speed", o.speed_m_s, 0, 100, true, "m/s"},
      {"--oa-dr", o.oa_range_step_m, 0, 1e6, true, "m"},
      {"--oa-dz", o.oa_depth_step_m, 0, 11000, true, "m"},
      {"--frequency", o.frequency_hz, 0, 1e5, true, "Hz"},
      {"background sigma", o.background_sigma_m_s, 0, 100, false, "m/s"},
  };
  for (const auto& r : ranges) check_range(r);
  if (o.depth_max_m) {
    check_range({"--depth-max", *o.depth_max_m, 0, 11000, true, "m"});
    if (!(*o.depth_max_m > o.depth_min_m))
      throw std::invalid_argument("--depth-max = " + num(*o.depth_max_m, 6) + ": expected a depth below --depth-min (" +
                                  num(o.depth_min_m, 6) + " m)");
  }
  if (o.hydrophone_depth_m) check_range({"--hydrophone-depth", *o.hydrophone_depth_m, 0, 11000, true, "m"});
  if (o.min_seabed_m) check_range({"--min-seabed", *o.min_seabed_m, 0, 11000, true, "m"});
  if (o.time_index && *o.time_index < 0)
    throw std::invalid_argument("--time = " + std::to_string(*o.time_index) + ": expected an index >= 0");
  if (o.levels_m.size() > kMaxAxisPoints)
    throw std::invalid_argument("--levels: expected at most " + num(kMaxAxisPoints, 6) + " depths, got " + std::to_string(o.levels_m.size()));
  for (size_t k = 0; k < o.levels_m.size(); ++k) {
    if (!(o.levels_m[k] >= 0 && o.levels_m[k] <= 11000))
      throw std::invalid_argument("--levels: expected depths in [0, 11000] m, got " + num(o.levels_m[k], 6));
    if (k > 0 && !(o.levels_m[k] > o.levels_m[k - 1]))
      throw std::invalid_argument("--levels: expected strictly increasing depths, got " + num(o.levels_m[k], 6) + " after " +
                                  num(o.levels_m[k - 1], 6));
  }
}

// Grid size from the options alone: refused before any file is opened.
void check_count(double count, double limit, const std::string& what, const std::string& fix) {
  if (std::isfinite(count) && count <= limit) return;
  throw std::invalid_argument(what + " would be about " + num(count, 4) + ", above the limit of " + num(limit, 6) + " (fixed); " + fix);
}

// The importer option(s) that set an instance field, for errors found by the instance parser.
std::string options_for(const std::string& field) {
  auto starts = [&](const char* p) { return field.rfind(p, 0) == 0; };
  if (starts("section.bathymetry")) return "--bathymetry-step (or a shorter section: --to)";
  if (starts("section")) return "--from/--to, --stage-spacing";
  if (starts("svp.grid")) return "--dr, --levels";
  if (starts("svp.Lr_m")) return "--Lr";
  if (starts("svp.Lz_m")) return "--Lz";
  if (starts("svp.noise")) return "--noise";
  if (starts("svp.unresolved")) return "--unresolved";
  if (starts("auv.speed") || starts("auv.ctd_rate")) return "--speed, --stage-spacing (or a shorter section: --to)";
  if (starts("auv.max_pitch")) return "--max-pitch";
  if (starts("auv.depth_min") || starts("auv.start_depth")) return "--depth-min, --clearance";
  if (starts("auv.depth_max")) return "--depth-max, --level-spacing";
  if (starts("auv.seabed_clearance")) return "--clearance";
  if (starts("graph.stage")) return "--stage-spacing";
  if (starts("graph")) return "--level-spacing, --stage-spacing, --depth-max, --max-pitch";
  if (starts("oa_grid")) return "--oa-dr/--oa-dz (a coarser OA grid), --dr (fewer SVP points), or a shorter section (--to)";
  if (starts("acoustics.frequency")) return "--frequency";
  if (starts("acoustics.hydrophone")) return "--hydrophone-depth";
  if (starts("acoustics")) return "--no-acoustics (no TL/PE set-up, no TL Jacobians), --dr (fewer SVP points), --frequency, or a shorter section (--to)";
  if (starts("name")) return "--name";
  if (starts("description")) return "--description";
  return "";
}

// The instance parser on the imported instance (the skeleton without fields first, then the
// whole): a refusal names the importer options that set the field, never the output file.
void check_instance(const ojson& J, const ImportOptions& o, const ImportResult& R, size_t nr, size_t nz, bool with_data) {
  try {
    (void)parse_instance(format_instance(J), "(imported section)");
  } catch (const InputError& e) {
    std::string opts = options_for(e.field());
    if (with_data && e.field().rfind("svp.", 0) == 0 && opts.empty()) {
      opts = "the field files (";
      for (const FieldSource* f : {&o.temperature, &o.salinity, &o.sound_speed, &o.spread_temperature, &o.spread_salinity, &o.spread_sound_speed})
        if (f->given()) opts += (opts.back() == '(' ? "" : ", ") + f->file + ":" + f->variable;
      opts += ")";
    }
    throw std::invalid_argument("import netcdf: the " + fmt(R.section_m / 1000, 1) + " km section (" + std::to_string(nr) + " SVP ranges x " +
                                std::to_string(nz) + " depths" + (o.acoustics ? ", with acoustics" : "") +
                                ") does not make a valid instance: field '" + e.field() + "': " + e.expected() +
                                (opts.empty() ? std::string() : "; options that change it: " + opts));
  }
}

// "; cut the section before it with --to LAT,LON (X km)" when at least one stage fits before r.
template <class At>
std::string cut_hint(const ImportOptions& o, const ImportResult& R, double r_ok, const At& at) {
  const double r_cut = std::floor(r_ok / o.stage_spacing_m + 1e-9) * o.stage_spacing_m;
  if (!(r_cut >= o.stage_spacing_m) || r_cut >= R.section_m) return "; no whole stage fits before it: start the section elsewhere (--from)";
  const LatLon e = at(r_cut);
  return "; cut the section before it: --to " + fmt(e.lat_deg, 5) + "," + fmt(e.lon_deg, 5) + " (" + fmt(r_cut / 1000, 3) + " km, " +
         std::to_string(static_cast<long long>(std::llround(r_cut / o.stage_spacing_m))) + " stages)";
}

// The default AUV depth range needs two levels over the shallowest seabed: where it is too
// shallow and what would work.
template <class At>
std::string shallow_message(const ImportOptions& o, const ImportResult& R, const std::vector<std::pair<double, double>>& zb,
                            const std::vector<LatLon>& zb_at, double zb_min, size_t k_min, const At& at) {
  const double need = o.depth_min_m + o.seabed_clearance_m + o.level_spacing_m;
  size_t first = 0;
  while (first < zb.size() && zb[first].second >= need) ++first;
  std::string m = "the seabed at r = " + fmt(zb[k_min].first, 0) + " m (" + fmt(zb_at[k_min].lat_deg, 4) + ", " + fmt(zb_at[k_min].lon_deg, 4) +
                  ") is " + fmt(zb_min, 2) + " m deep, too shallow for two AUV depth levels: they need a seabed of at least --depth-min + "
                  "--clearance + --level-spacing = " + num(o.depth_min_m, 6) + " + " + num(o.seabed_clearance_m, 6) + " + " +
                  num(o.level_spacing_m, 6) + " = " + num(need, 6) + " m everywhere";
  if (first < zb.size() && first != k_min)
    m += " (the first sample shallower than that is at r = " + fmt(zb[first].first, 0) + " m (" + fmt(zb_at[first].lat_deg, 4) + ", " +
         fmt(zb_at[first].lon_deg, 4) + "), " + fmt(zb[first].second, 2) + " m)";
  m += ". Fixes";
  m += first > 0 ? cut_hint(o, R, zb[first - 1].first, at) : std::string("; the section starts too shallow: start it elsewhere (--from)");
  m += "; or lower the shallow samples to " + num(need, 6) + " m with --min-seabed " + num(need, 6) +
       " (recorded in the provenance; the instance's seabed then differs from the data there)";
  if (zb_min - o.seabed_clearance_m - o.depth_min_m > 0)
    m += "; or smaller --depth-min, --clearance, --level-spacing summing to at most " + fmt(zb_min, 2) + " m";
  return m;
}

// One import (import_section), step by step in run()'s order; each step reads what the earlier
// ones set. Options are checked before any file is read, the instance skeleton before the fields.
class SectionImporter {
 public:
  explicit SectionImporter(const ImportOptions& o) : o_(o) {}
  ImportResult run();

 private:
  void check_sources();
  void geometry();
  void bathymetry();
  void svp_axes();
  void auv_depths();
  ojson instance_json(const Grid& cbar, const Grid& sigma, const std::string& sigma_text) const;
  void load_fields();
  Grid speeds(const std::vector<Loaded>& set, int m, Grid* unfilled) const;
  void mean_sound_speed();
  void sigma_field();
  LatLon at(double r) const { return destination(o_.from, R_.bearing_deg, r); }
  double seabed(double r) const;  // m, linear between the bathymetry samples

  const ImportOptions& o_;
  ImportResult R_;
  bool ts_ = false;  // (T, S) fields, else sound speed
  int stages_ = 0;
  double nr_d_ = 0;  // SVP ranges
  // Bathymetry: (r, depth) samples, their positions, the loaded field, the ranges --min-seabed raised.
  std::vector<std::pair<double, double>> zb_;
  std::vector<LatLon> zb_at_;
  std::optional<Loaded> B_;
  std::vector<double> raised_at_;
  ojson bathy_ = ojson::array();
  double zb_min_ = 1e300, zb_max_ = 0;
  size_t k_min_ = 0;
  std::vector<double> ranges_, depths_;  // SVP grid, m
  std::vector<LatLon> pts_;               // positions of ranges_
  double UB_ = 0, LB_ = 0;                // AUV depth range, m
  std::vector<Loaded> mean_, spread_;
  bool has_spread_ = false;
  Grid cbar_, unfilled_, sigma_;
  std::vector<Grid> mean_members_;
  std::string sigma_text_;
};

void SectionImporter::check_sources() {
  if (!o_.bathymetry.given()) throw std::invalid_argument("--bathymetry: expected FILE[:VAR]");
  ts_ = o_.temperature.given() || o_.salinity.given();
  if (ts_ == o_.sound_speed.given())
    throw std::invalid_argument("expected either --temp and --salt, or --sound-speed (not both)");
  if (ts_ && !(o_.temperature.given() && o_.salinity.given()))
    throw std::invalid_argument(o_.temperature.given() ? "--salt: expected FILE[:VAR] with --temp" : "--temp: expected FILE[:VAR] with --salt");
  check_options(o_);
}

// Distance, bearing and stages; the sizes that follow from the options alone, checked before any
// file is read (a fine --dr or --bathymetry-step would otherwise allocate gigabytes).
void SectionImporter::geometry() {
  const ImportOptions& o = o_;
  R_.distance_m = great_circle_distance_m(o.from, o.to);
  R_.bearing_deg = initial_bearing_deg(o.from, o.to);
  const double stages_d = std::floor(R_.distance_m / o.stage_spacing_m + 1e-9);
  if (stages_d < 1)
    throw std::invalid_argument("--from/--to: the points are " + fmt(R_.distance_m, 1) + " m apart: expected at least one stage (" +
                                fmt(o.stage_spacing_m, 1) + " m)");
  check_count(stages_d, kMaxStages, "--stage-spacing = " + num(o.stage_spacing_m, 6) + " m: the stages of the " + fmt(R_.distance_m / 1000, 1) + " km section",
              "expected --stage-spacing >= " + num(R_.distance_m / kMaxStages, 4) + " m or a shorter section (--to)");
  stages_ = static_cast<int>(stages_d);
  R_.section_m = stages_ * o.stage_spacing_m;
  const std::string km = fmt(R_.section_m / 1000, 1) + " km";
  check_count(std::ceil(R_.section_m / o.bathymetry_step_m - 1e-9) + 1, kMaxCurvePoints,
              "--bathymetry-step = " + num(o.bathymetry_step_m, 6) + " m: the bathymetry samples of the " + km + " section",
              "expected --bathymetry-step >= " + num(R_.section_m / (kMaxCurvePoints - 1), 4) + " m or a shorter section (--to)");
  nr_d_ = std::ceil(R_.section_m / o.svp_range_step_m - 1e-9) + 1;
  check_count(nr_d_, kMaxAxisPoints, "--dr = " + num(o.svp_range_step_m, 6) + " m: the SVP ranges of the " + km + " section",
              "expected --dr >= " + num(R_.section_m / (kMaxAxisPoints - 1), 4) + " m or a shorter section (--to)");
  if (!o.levels_m.empty())
    check_count(nr_d_ * o.levels_m.size(), kMaxSvpPoints,
                "--dr = " + num(o.svp_range_step_m, 6) + " m and --levels (" + std::to_string(o.levels_m.size()) + " depths): the SVP grid points",
                "expected a coarser --dr (>= " + num(R_.section_m / std::max(1.0, kMaxSvpPoints / o.levels_m.size() - 1), 4) +
                    " m), fewer --levels, or a shorter section (--to)");
}

// Bathymetry (depth > 0 everywhere along the section); --min-seabed lowers shallower samples to
// it (a deliberate change of the data, recorded in the provenance).
void SectionImporter::bathymetry() {
  const ImportOptions& o = o_;
  auto at = [this](double r) { return this->at(r); };
  const int nb = static_cast<int>(std::ceil(R_.section_m / o.bathymetry_step_m - 1e-9));
  for (int k = 0; k <= nb; ++k) zb_at_.push_back(at(std::min(R_.section_m, k * o.bathymetry_step_m)));
  B_ = load(o.bathymetry, "bathymetry", false, std::nullopt, zb_at_);
  for (int k = 0; k <= nb; ++k) {
    const double r = std::min(R_.section_m, k * o.bathymetry_step_m);
    const LatLon p = zb_at_[k];
    const double v = B_->f.column(0, p)[0];
    if (!std::isfinite(v))
      throw InputError(o.bathymetry.file, o.bathymetry.variable,
                       "a sea-floor value at every section point; masked at r = " + fmt(r, 0) + " m (" + fmt(p.lat_deg, 4) + ", " +
                           fmt(p.lon_deg, 4) + ")" + cut_hint(o, R_, r - o.bathymetry_step_m, at));
    const double depth = B_->f.height_positive_up ? -v : v;
    if (!(depth > 0))
      throw InputError(o.bathymetry.file, o.bathymetry.variable,
                       "a sea-floor depth > 0 along the whole section (water); it reaches land at r = " + fmt(r, 0) + " m (" +
                           fmt(p.lat_deg, 4) + ", " + fmt(p.lon_deg, 4) + "), height " + fmt(-depth, 1) + " m" + cut_hint(o, R_, r - o.bathymetry_step_m, at));
    zb_.emplace_back(r, round_to(depth, 0.01));
  }
  if (o.min_seabed_m)
    for (auto& [r, z] : zb_)
      if (z < *o.min_seabed_m) z = *o.min_seabed_m, raised_at_.push_back(r);
  for (const auto& [r, z] : zb_) bathy_.push_back(ojson::array({round_to(r, 0.01), z}));
  for (size_t k = 0; k < zb_.size(); ++k) {
    if (zb_[k].second < zb_min_) zb_min_ = zb_[k].second, k_min_ = k;
    zb_max_ = std::max(zb_max_, zb_[k].second);
  }
}

double SectionImporter::seabed(double r) const {
  for (size_t k = 1; k < zb_.size(); ++k)
    if (r <= zb_[k].first) return zb_[k - 1].second + (zb_[k].second - zb_[k - 1].second) * (r - zb_[k - 1].first) / (zb_[k].first - zb_[k - 1].first);
  return zb_.back().second;
}

// SVP grid: ranges every --dr, depths --levels or every 5 m multiple to below the deepest seabed.
void SectionImporter::svp_axes() {
  const ImportOptions& o = o_;
  const int nr = static_cast<int>(nr_d_) - 1;
  for (int k = 0; k <= nr; ++k) ranges_.push_back(std::min(R_.section_m, k * o.svp_range_step_m));
  depths_ = o.levels_m;
  if (depths_.empty()) {
    const double step = std::max(5.0, std::ceil(zb_max_ / 99 / 5) * 5);
    for (double z = 0; z < zb_max_ + step - 1e-9; z += step) depths_.push_back(z);
  }
  check_count(static_cast<double>(ranges_.size()) * depths_.size(), kMaxSvpPoints,
              "--dr = " + num(o.svp_range_step_m, 6) + " m: the SVP grid points (" + std::to_string(ranges_.size()) + " ranges x " +
                  std::to_string(depths_.size()) + " depths)",
              "expected a coarser --dr (>= " + num(R_.section_m / std::max(1.0, std::floor(kMaxSvpPoints / depths_.size()) - 1), 4) +
                  " m), fewer --levels, or a shorter section (--to)");
  for (double r : ranges_) pts_.push_back(at(r));
}

// AUV depth range: --depth-min to --depth-max, or to the deepest level that clears the shallowest
// seabed by --clearance.
void SectionImporter::auv_depths() {
  const ImportOptions& o = o_;
  UB_ = o.depth_min_m;
  LB_ = o.depth_max_m.value_or(0);
  if (!o.depth_max_m) {
    const int j = static_cast<int>(std::floor((zb_min_ - o.seabed_clearance_m - UB_) / o.level_spacing_m + 1e-9));
    if (j < 1)
      throw std::invalid_argument("--depth-max: " + shallow_message(o, R_, zb_, zb_at_, zb_min_, k_min_, [this](double r) { return at(r); }));
    LB_ = UB_ + j * o.level_spacing_m;
  }
  if (depths_.front() > UB_ || depths_.back() < LB_)
    throw std::invalid_argument("--levels: expected SVP depths covering the AUV depths [" + fmt(UB_, 1) + ", " + fmt(LB_, 1) + "] m");
}

// The instance JSON for the given fields (the skeleton: placeholders, no loaded fields yet).
ojson SectionImporter::instance_json(const Grid& cbar, const Grid& sigma, const std::string& sigma_text) const {
  const ImportOptions& o = o_;
  ojson J;
  J["$schema"] = "instance.schema.json";
  const LatLon end = at(R_.section_m);
  J["name"] = o.name.empty() ? "imported-section" : o.name;
  J["description"] = o.description.empty()
                         ? "Section imported from NetCDF: (" + fmt(o.from.lat_deg, 4) + ", " + fmt(o.from.lon_deg, 4) + ") to (" +
                               fmt(end.lat_deg, 4) + ", " + fmt(end.lon_deg, 4) + "), " + fmt(R_.section_m / 1000, 1) + " km"
                         : o.description;
  J["geo"] = {{"origin_lat_deg", round_to(o.from.lat_deg, 1e-7)},
              {"origin_lon_deg", round_to(o.from.lon_deg, 1e-7)},
              {"bearing_deg", round_to(R_.bearing_deg, 1e-6) >= 360 ? 0.0 : round_to(R_.bearing_deg, 1e-6)}};
  J["section"] = {{"max_range_m", R_.section_m}, {"bathymetry_m", bathy_}};
  ojson mean_j = ojson::array(), sig_j = ojson::array();
  for (size_t i = 0; i < cbar.size(); ++i) {
    ojson a = ojson::array(), b = ojson::array();
    for (size_t j = 0; j < cbar[i].size(); ++j) a.push_back(round_to(cbar[i][j], 1e-4)), b.push_back(round_to(sigma[i][j], 1e-4));
    mean_j.push_back(a);
    sig_j.push_back(b);
  }
  J["svp"] = {{"grid", {{"ranges_m", arr(ranges_)}, {"depths_m", arr(depths_)}}},
              {"mean_m_s", mean_j},
              {"sigma_m_s", sig_j},
              {"Lr_m", o.Lr_m},
              {"Lz_m", o.Lz_m},
              {"noise_variance_m2_s2", o.noise_variance},
              {"unresolved_variance_m2_s2", o.unresolved_variance}};
  J["auv"] = {{"speed_m_s", o.speed_m_s}, {"ctd_rate_hz", 1},       {"max_pitch_deg", o.max_pitch_deg},
              {"depth_min_m", UB_},        {"depth_max_m", LB_},     {"seabed_clearance_m", o.seabed_clearance_m}};
  J["graph"] = {{"stage_spacing_m", o.stage_spacing_m}, {"level_spacing_m", o.level_spacing_m}};
  J["oa_grid"] = {{"range_step_m", o.oa_range_step_m}, {"depth_step_m", o.oa_depth_step_m}};
  if (o.acoustics) {
    const double zs = o.hydrophone_depth_m.value_or(std::min(50.0, std::floor(zb_.front().second / 2)));
    J["acoustics"] = {{"frequency_hz", o.frequency_hz}, {"hydrophone_depth_m", zs}};
  }
  ojson prov;
  prov["tool"] = "areabench import netcdf";
  if (!o.command.empty()) prov["command"] = o.command;
  if (o.with_date) prov["date"] = utc_now();
  prov["formula"] = ts_ ? describe(o.formula, o.pressure) : "sound speed read from the file";
  if (ts_ && o.formula == SoundSpeedFormula::Unesco)
    prov["pressure"] = o.pressure == PressureFormula::LeroyParthiot ? "leroy-parthiot" : "saunders";
  prov["sigma"] = sigma_text;
  ojson srcs = ojson::array();
  auto add_src = [&](const Loaded& L, bool selected) {
    ojson src = {{"role", L.role}, {"file", L.src.file}, {"variable", L.src.variable}};
    if (selected && o.time_index && !L.f.member_dim.empty()) src["member_index"] = *o.time_index;
    srcs.push_back(src);
  };
  for (const auto& L : mean_) add_src(L, true);
  for (const auto& L : spread_)
    if (L.role.rfind("spread", 0) == 0) add_src(L, false);
  add_src(*B_, false);
  prov["sources"] = srcs;
  prov["points"] = {{"svp_points", static_cast<long long>(ranges_.size() * depths_.size())},
                    {"water_points", R_.water_points},
                    {"filled_water_points", R_.filled_points},
                    {"bathymetry_samples", static_cast<long long>(zb_.size())},
                    {"members", R_.members}};
  if (o.min_seabed_m) {
    ojson ms = {{"min_seabed_m", *o.min_seabed_m}, {"raised_samples", static_cast<long long>(raised_at_.size())}};
    if (!raised_at_.empty()) ms["raised_ranges_m"] = {round_to(raised_at_.front(), 0.01), round_to(raised_at_.back(), 0.01)};
    prov["min_seabed"] = ms;
  }
  prov["notes"] = "great circle from (" + fmt(o.from.lat_deg, 5) + ", " + fmt(o.from.lon_deg, 5) + ") towards (" + fmt(o.to.lat_deg, 5) +
                  ", " + fmt(o.to.lon_deg, 5) + "), " + fmt(R_.distance_m, 1) + " m, cut to " + std::to_string(stages_) +
                  " stages = " + fmt(R_.section_m, 1) + " m, ending at (" + fmt(end.lat_deg, 5) + ", " + fmt(end.lon_deg, 5) +
                  "); bilinear in (lon, lat), masked cells left out; linear in depth";
  J["provenance"] = prov;
  return J;
}

// Mean fields (T and S, or C) and the optional spread fields and members.
void SectionImporter::load_fields() {
  const ImportOptions& o = o_;
  if (ts_) {
    mean_.push_back(load(o.temperature, "temperature", true, o.time_index, pts_));
    mean_.push_back(load(o.salinity, "salinity", true, o.time_index, pts_));
    check_members(mean_[0], mean_[1]);
  } else {
    mean_.push_back(load(o.sound_speed, "sound_speed", true, o.time_index, pts_));
  }
  has_spread_ = o.spread_temperature.given() || o.spread_salinity.given() || o.spread_sound_speed.given();
  if (!has_spread_) return;
  if (o.spread_sound_speed.given()) {
    if (o.spread_temperature.given() || o.spread_salinity.given())
      throw std::invalid_argument("expected either --spread-sound-speed or --spread-temp/--spread-salt");
    spread_.push_back(load(o.spread_sound_speed, "spread_sound_speed", true, std::nullopt, pts_));
  } else {
    if (!ts_) throw std::invalid_argument("--spread-temp/--spread-salt: expected --temp and --salt for the mean");
    spread_.push_back(o.spread_temperature.given() ? load(o.spread_temperature, "spread_temperature", true, std::nullopt, pts_) : mean_[0]);
    spread_.push_back(o.spread_salinity.given() ? load(o.spread_salinity, "spread_salinity", true, std::nullopt, pts_) : mean_[1]);
    check_members(spread_[0], spread_[1]);
  }
}

int members_of(const std::vector<Loaded>& set) {
  int m = 1;
  for (const auto& L : set) m = std::max(m, L.f.members);
  return m;
}

// Sound speed of member m from a set (T,S) or (C), filled (m/s); *unfilled: the first field before
// filling.
Grid SectionImporter::speeds(const std::vector<Loaded>& set, int m, Grid* unfilled) const {
  std::vector<Grid> v;
  for (const auto& L : set) {
    v.push_back(section_values(L.f, member_of(L, m), pts_, depths_));
    if (unfilled && v.size() == 1) *unfilled = v.back();
    fill(v.back(), L, o_.from, at(R_.section_m));
  }
  const size_t NR = ranges_.size(), NZ = depths_.size();
  Grid c(NR, std::vector<double>(NZ));
  for (size_t i = 0; i < NR; ++i)
    for (size_t j = 0; j < NZ; ++j)
      c[i][j] = set.size() == 1 ? v[0][i][j] : sound_speed(o_.formula, o_.pressure, v[1][i][j], v[0][i][j], depths_[j], pts_[i].lat_deg);
  return c;
}

// c̄: the mean over the mean fields' members; counts the water points and those filled.
void SectionImporter::mean_sound_speed() {
  const size_t NR = ranges_.size(), NZ = depths_.size();
  const int MM = members_of(mean_);
  cbar_.assign(NR, std::vector<double>(NZ, 0.0));
  for (int m = 0; m < MM; ++m) {
    Grid c = speeds(mean_, m, m == 0 ? &unfilled_ : nullptr);
    for (size_t i = 0; i < NR; ++i)
      for (size_t j = 0; j < NZ; ++j) cbar_[i][j] += c[i][j] / MM;
    mean_members_.push_back(std::move(c));
  }
  for (size_t i = 0; i < NR; ++i)
    for (size_t j = 0; j < NZ; ++j)
      if (depths_[j] <= seabed(ranges_[i])) {
        ++R_.water_points;
        if (!std::isfinite(unfilled_[i][j])) ++R_.filled_points;
      }
}

// σ: the sample standard deviation over the spread fields' members (or the mean fields' when
// they have several), else the displacement model; at least --sigma-floor.
void SectionImporter::sigma_field() {
  const ImportOptions& o = o_;
  const size_t NR = ranges_.size(), NZ = depths_.size();
  const int MM = members_of(mean_);
  sigma_.assign(NR, std::vector<double>(NZ, 0.0));
  std::vector<Grid> ens;
  if (has_spread_) {
    for (int m = 0, M = members_of(spread_); m < M; ++m) ens.push_back(speeds(spread_, m, nullptr));
    sigma_text_ = "sample standard deviation of c over the " + std::to_string(ens.size()) + " members of the spread fields";
  } else if (MM > 1) {
    ens = mean_members_;
    sigma_text_ = "sample standard deviation of c over the " + std::to_string(MM) + " members of the mean fields";
  }
  if (!ens.empty() && ens.size() < 2)
    throw InputError(spread_.front().src.file, spread_.front().src.variable, "at least 2 time/ensemble members for the spread");
  R_.members = ens.empty() ? 1 : static_cast<long long>(ens.size());
  for (size_t i = 0; i < NR; ++i)
    for (size_t j = 0; j < NZ; ++j) {
      double s;
      if (!ens.empty()) {
        double mu = 0, ss = 0;
        for (const auto& e : ens) mu += e[i][j] / ens.size();
        for (const auto& e : ens) ss += (e[i][j] - mu) * (e[i][j] - mu);
        s = std::sqrt(ss / (ens.size() - 1));
      } else {
        // σ = sqrt(σ0² + (ξ ∂c̄/∂z)²), central differences on the SVP depths.
        const size_t a = j == 0 ? 0 : j - 1, b = j + 1 < NZ ? j + 1 : NZ - 1;
        const double g = b > a ? (cbar_[i][b] - cbar_[i][a]) / (depths_[b] - depths_[a]) : 0.0;
        s = std::hypot(o.background_sigma_m_s, o.displacement_rms_m * g);
      }
      sigma_[i][j] = std::max(s, o.sigma_floor_m_s);
    }
  if (sigma_text_.empty())
    sigma_text_ = "displacement model sqrt(sigma0^2 + (xi dc/dz)^2), sigma0 = " + fmt(o.background_sigma_m_s, 3) + " m/s, xi = " +
                  fmt(o.displacement_rms_m, 3) + " m";
  sigma_text_ += "; floor " + fmt(o.sigma_floor_m_s, 3) + " m/s";
}

ImportResult SectionImporter::run() {
  check_sources();
  geometry();
  bathymetry();
  svp_axes();
  auv_depths();
  // The instance without its fields, checked by the instance parser before any field is read:
  // every size limit (OA grid and memory, TL grid, PE, Jacobians, graph) and every rule that
  // involves several options, in milliseconds; errors name the options that set the field.
  {
    const Grid c0(ranges_.size(), std::vector<double>(depths_.size(), 1500.0)), s0(ranges_.size(), std::vector<double>(depths_.size(), 1.0));
    check_instance(instance_json(c0, s0, ""), o_, R_, ranges_.size(), depths_.size(), false);
  }
  load_fields();
  mean_sound_speed();
  sigma_field();
  // Instance, checked as the skeleton was, then with the data-derived fields.
  R_.instance = instance_json(cbar_, sigma_, sigma_text_);
  check_instance(R_.instance, o_, R_, ranges_.size(), depths_.size(), true);
  return R_;
}

}  // namespace

ImportResult import_section(const ImportOptions& o) { return SectionImporter(o).run(); }

namespace {

bool flat_numbers(const ojson& j) {
  if (!j.is_array()) return false;
  for (const auto& e : j)
    if (!e.is_number()) return false;
  return true;
}
bool rows_of_numbers(const ojson& j) {
  if (!j.is_array() || j.empty()) return false;
  for (const auto& e : j)
    if (!flat_numbers(e)) return false;
  return true;
}

void emit(std::ostringstream& os, const ojson& j, int ind) {
  const std::string pad(ind, ' '), pad2(ind + 2, ' ');
  if (j.is_object()) {
    os << "{\n";
    size_t k = 0;
    for (auto it = j.begin(); it != j.end(); ++it, ++k) {
      os << pad2 << ojson(it.key()).dump() << ": ";
      emit(os, it.value(), ind + 2);
      os << (k + 1 < j.size() ? ",\n" : "\n");
    }
    os << pad << "}";
  } else if (flat_numbers(j)) {
    os << j.dump();
  } else if (rows_of_numbers(j)) {
    os << "[\n";
    for (size_t k = 0; k < j.size(); ++k) os << pad2 << j[k].dump() << (k + 1 < j.size() ? ",\n" : "\n");
    os << pad << "]";
  } else if (j.is_array() && !j.empty()) {
    os << "[\n";
    for (size_t k = 0; k < j.size(); ++k) {
      os << pad2;
      emit(os, j[k], ind + 2);
      os << (k + 1 < j.size() ? ",\n" : "\n");
    }
    os << pad << "]";
  } else {
    os << j.dump();
  }
}

}  // namespace

std::string format_instance(const ojson& j) {
  std::ostringstream os;
  emit(os, j, 0);
  os << "\n";
  return os.str();
}

}  // namespace areabench::io
