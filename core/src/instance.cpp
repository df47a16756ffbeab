#include "areabench/instance.hpp"

#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "areabench/limits.hpp"
#include "areabench/json_reader.hpp"
#include "areabench/format.hpp"
#include "fleet_parser.hpp"

namespace areabench {

using detail::JNode;
using detail::json;

int Instance::stages() const { return static_cast<int>(std::lround(section.max_range_m / graph.stage_spacing_m)); }

const BestKnown* Instance::best_for(const std::string& objective) const {
  for (const auto& b : best_known)
    if (b.objective == objective) return &b;
  return nullptr;
}

namespace {

// Physical ranges (instances/README.md, "Ranges and limits"). Anything outside is a typo or a
// unit error, and would overflow later arithmetic.
constexpr double kMaxDepth = 11000;  // m: the deepest ocean
constexpr double kMaxRange = 1e6;    // m: section length and every range coordinate
constexpr double kMaxCoord = 1e7;    // m: |x| of any curve or axis coordinate

// Axis: [x0, x1, ...] strictly increasing, or {"start", "stop", "step"} / {"start", "stop", "count"}.
Axis read_axis(const JNode& n) {
  Axis a;
  if (n.is_array()) {
    if (n.size() > 100000) n.fail("expected at most 100000 coordinates");
    a.x = n.numbers();
  } else {
    n.only({"start", "stop", "step", "count"});
    const double s = n.at("start").in_range(-kMaxCoord, kMaxCoord, "m"), e = n.at("stop").in_range(-kMaxCoord, kMaxCoord, "m");
    if (!(e > s)) n.at("stop").fail("expected stop > start");
    if (n.has("step") == n.has("count")) n.fail("expected exactly one of 'step' or 'count'");
    int count;
    if (n.has("step")) {
      const double h = n.at("step").positive();
      const double c = std::floor((e - s) / h + 1e-9) + 1;  // double: no overflow before the check
      if (!(c <= 100000)) n.at("step").fail("expected at most 100000 points, got about " + std::to_string(c));
      count = static_cast<int>(c);
      for (int i = 0; i < count; ++i) a.x.push_back(s + i * h);
    } else {
      const long long c = n.at("count").integer();
      if (c < 2 || c > 100000) n.at("count").fail("expected an integer in [2, 100000]");
      count = static_cast<int>(c);
      for (int i = 0; i < count; ++i) a.x.push_back(s + (e - s) * i / (count - 1));
    }
  }
  if (a.x.empty()) n.fail("expected at least one coordinate");
  for (size_t i = 0; i < a.x.size(); ++i)
    if (std::abs(a.x[i]) > kMaxCoord) n[i].fail("expected a coordinate within ±1e7 m");
  for (size_t i = 1; i < a.x.size(); ++i)
    if (!(a.x[i] > a.x[i - 1])) n.fail("expected strictly increasing coordinates (index " + std::to_string(i) + ")");
  return a;
}

// Physical range of a curve's y values: [lo, hi] (lo_open: (lo, hi]) in `unit`.
struct YRange {
  double lo, hi;
  bool lo_open;
  const char* unit;
};

// Curve: [[x, y], ...] with strictly increasing x, |x| <= 1e7 m.
Curve read_curve(const JNode& n, const char* what_y, const YRange& yr) {
  Curve c;
  const size_t k = n.size();
  if (k == 0) n.fail(std::string("expected at least one [x, ") + what_y + "] pair");
  if (k > 100000) n.fail("expected at most 100000 pairs");
  for (size_t i = 0; i < k; ++i) {
    JNode p = n[i];
    if (!p.is_array() || p.size() != 2) p.fail(std::string("expected a pair [x, ") + what_y + "]");
    const double x = p[0].in_range(-kMaxCoord, kMaxCoord, "m");
    const double y = p[1].in_range(yr.lo, yr.hi, yr.unit, yr.lo_open);
    if (!c.pts.empty() && !(x > c.pts.back().first)) p[0].fail("expected x strictly increasing");
    c.pts.emplace_back(x, y);
  }
  return c;
}

// Curve from a number (constant) or pairs.
Curve read_curve_or_const(const JNode& n, const char* what_y, const YRange& yr) {
  if (n.is_number()) {
    Curve c;
    c.pts.emplace_back(0.0, n.in_range(yr.lo, yr.hi, yr.unit, yr.lo_open));
    return c;
  }
  return read_curve(n, what_y, yr);
}

Curve read_bathymetry(const JNode& n, double rmax) {
  const YRange depth{0, kMaxDepth, true, "m"};
  if (n.is_array()) return read_curve(n, "depth_m", depth);
  n.only({"shelf_break"});
  JNode s = n.at("shelf_break");
  s.only({"shelf_depth_m", "deep_depth_m", "break_range_m", "width_m"});
  const double z1 = s.at("shelf_depth_m").in_range(0, kMaxDepth, "m", true);
  const double z2 = s.at("deep_depth_m").in_range(0, kMaxDepth, "m", true);
  const double rb = s.at("break_range_m").in_range(-kMaxCoord, kMaxCoord, "m");
  const double w = s.at("width_m").in_range(0, kMaxCoord, "m", true);
  // zb(r) = z1 + (z2 - z1) (1 + tanh((r - rb) / (w/2))) / 2, tabulated every min(w/20, rmax/200).
  Curve c;
  const double h = std::max(1.0, std::min(w / 20, rmax / 200));
  for (double r = 0; r <= rmax + h; r += h) c.pts.emplace_back(r, z1 + (z2 - z1) * 0.5 * (1 + std::tanh((r - rb) / (0.5 * w))));
  return c;
}

struct ThermoclineModel {
  double c_surface = 1515, g_mixed = 0.0, drop = 25, thickness = 10, g_deep = 0.017;
  Curve z_t;  // thermocline centre depth vs range
  double iw_amp = 0, iw_len = 5000, iw_phase_deg = 0;
  double xi_rms = 0.8, sigma0 = 0.1;

  double centre(double r) const { return z_t.at(r) + iw_amp * std::sin(2 * M_PI * r / iw_len + iw_phase_deg * M_PI / 180); }
  // c̄ = c_s + g_m z − (Δc/2)(1 + tanh ζ) + g_d (h/2) softplus(ζ), ζ = (z − z_t(r)) / (h/2).
  double mean(double r, double z) const {
    const double zeta = (z - centre(r)) / (0.5 * thickness);
    const double softplus = zeta > 30 ? zeta : std::log1p(std::exp(zeta));
    return c_surface + g_mixed * z - 0.5 * drop * (1 + std::tanh(zeta)) + g_deep * 0.5 * thickness * softplus;
  }
  // σ = sqrt(σ0² + (ξ ∂c̄/∂z|thermocline)²): an uncertain displacement ξ of the thermocline.
  double sigma(double r, double z) const {
    const double zeta = (z - centre(r)) / (0.5 * thickness);
    const double sech = 1.0 / std::cosh(zeta);
    const double grad = drop / thickness * sech * sech;
    return std::sqrt(sigma0 * sigma0 + xi_rms * xi_rms * grad * grad);
  }
};

ThermoclineModel read_model(const JNode& n) {
  n.only({"type", "surface_speed_m_s", "mixed_layer_gradient_per_s", "thermocline_depth_m", "thermocline_thickness_m",
          "speed_drop_m_s", "deep_gradient_per_s", "internal_wave", "displacement_rms_m", "background_sigma_m_s"});
  const std::string type = n.at("type").string();
  if (type != "thermocline") n.at("type").fail("expected \"thermocline\" (the only parametric model)");
  ThermoclineModel m;
  m.c_surface = n.number_or("surface_speed_m_s", m.c_surface);
  m.g_mixed = n.number_or("mixed_layer_gradient_per_s", m.g_mixed);
  m.drop = n.number_or("speed_drop_m_s", m.drop);
  m.thickness = n.positive_or("thermocline_thickness_m", m.thickness);
  m.g_deep = n.number_or("deep_gradient_per_s", m.g_deep);
  if (auto t = n.opt("thermocline_depth_m"))
    m.z_t = read_curve_or_const(*t, "depth_m", YRange{0, kMaxDepth, false, "m"});
  else
    m.z_t.pts.emplace_back(0.0, 25.0);
  if (auto w = n.opt("internal_wave")) {
    w->only({"amplitude_m", "wavelength_m", "phase_deg"});
    m.iw_amp = w->nonnegative_or("amplitude_m", 0);
    m.iw_len = w->positive_or("wavelength_m", m.iw_len);
    m.iw_phase_deg = w->number_or("phase_deg", 0);
  }
  m.xi_rms = n.nonnegative_or("displacement_rms_m", m.xi_rms);
  m.sigma0 = n.nonnegative_or("background_sigma_m_s", m.sigma0);
  return m;
}

// Values on the grid: [[v(r0,z0), v(r0,z1), ...], ...] (one row per range) or {"csv": "file"}
// (one line per range, comma-separated values per depth, '#' comment lines), relative to the instance.
Eigen::MatrixXd read_values(const JNode& n, int nr, int nz, const std::string& dir, std::string* csv_text) {
  Eigen::MatrixXd v(nr, nz);
  if (n.is_object()) {
    n.only({"csv"});
    const std::string rel = n.at("csv").string();
    const std::string path = (std::filesystem::path(dir) / rel).string();
    const std::string text = detail::read_text_file(path, n.file() + ": field '" + n.path() + ".csv'");
    if (csv_text) *csv_text += text;
    std::istringstream in(text);
    std::string line;
    int row = 0, lineno = 0;
    while (std::getline(in, line)) {
      ++lineno;
      if (line.empty() || line[0] == '#' || line.find_first_not_of(" \t\r") == std::string::npos) continue;
      if (row >= nr)
        throw InputError(path, "line " + std::to_string(lineno), "expected " + std::to_string(nr) + " rows (one per SVP range)");
      std::istringstream ls(line);
      std::string cell;
      int col = 0;
      while (std::getline(ls, cell, ',')) {
        char* end = nullptr;
        const double x = std::strtod(cell.c_str(), &end);
        if (end == cell.c_str() || !std::isfinite(x))
          throw InputError(path, "line " + std::to_string(lineno) + " column " + std::to_string(col + 1),
                           "expected a finite number, got '" + cell + "'");
        if (col >= nz)
          throw InputError(path, "line " + std::to_string(lineno),
                           "expected " + std::to_string(nz) + " values (one per SVP depth)");
        v(row, col++) = x;
      }
      if (col != nz)
        throw InputError(path, "line " + std::to_string(lineno),
                         "expected " + std::to_string(nz) + " values (one per SVP depth), got " + std::to_string(col));
      ++row;
    }
    if (row != nr) throw InputError(path, "(rows)", "expected " + std::to_string(nr) + " rows, got " + std::to_string(row));
    return v;
  }
  if (n.size() != static_cast<size_t>(nr))
    n.fail("expected " + std::to_string(nr) + " rows (one per SVP range), got " + std::to_string(n.size()));
  for (int i = 0; i < nr; ++i) {
    JNode row = n[i];
    if (row.size() != static_cast<size_t>(nz)) row.fail("expected " + std::to_string(nz) + " values (one per SVP depth)");
    for (int j = 0; j < nz; ++j) v(i, j) = row[j].number();
  }
  return v;
}

// The optional "yoyo" block (instances/README.md). Every member is optional but never null.
YoyoSpec read_yoyo(const JNode& n) {
  n.only({"p_bounds", "gamma_bounds_per_s", "grid", "empirical", "truths", "realizations", "seed"});
  auto member = [](const JNode& parent, const char* key) -> std::optional<JNode> {
    if (!parent.has(key)) return std::nullopt;
    JNode m = parent.at(key);
    if (m.raw().is_null()) m.fail("expected a value, got null (leave the field out to take its default)");
    return m;
  };
  auto int_in = [](const JNode& m, long long lo, long long hi) {
    const long long v = m.integer();
    if (v < lo || v > hi)
      m.fail("expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + m.raw().dump());
    return v;
  };
  auto pair = [](const JNode& m) {
    if (!m.is_array() || m.size() != 2) m.fail("expected a pair [min, max]");
    return std::pair<JNode, JNode>(m[0], m[1]);
  };
  YoyoSpec Y;
  Y.given = true;
  if (auto b = member(n, "p_bounds")) {
    auto [lo, hi] = pair(*b);
    Y.p_min = static_cast<int>(int_in(lo, 2, 100000));
    Y.p_max = static_cast<int>(int_in(hi, Y.p_min, 100000));
  }
  if (auto b = member(n, "gamma_bounds_per_s")) {
    auto [lo, hi] = pair(*b);
    Y.gamma_min_per_s = lo.nonnegative();
    Y.gamma_max_per_s = hi.number();
    if (!(Y.gamma_max_per_s > Y.gamma_min_per_s)) hi.fail("expected gamma max > gamma min = " + lo.raw().dump());
  }
  auto p_ok = [&](const JNode& m) { return static_cast<int>(int_in(m, Y.p_min, Y.p_max)); };
  auto gamma_ok = [&](const JNode& m) {
    const double g = m.number();
    if (g < Y.gamma_min_per_s || g > Y.gamma_max_per_s)
      m.fail("expected a threshold in gamma_bounds_per_s [" + std::to_string(Y.gamma_min_per_s) + ", " +
             std::to_string(Y.gamma_max_per_s) + "] s^-1, got " + m.raw().dump());
    return g;
  };
  // Default grid values outside the bounds are dropped (the bounds themselves if none is left).
  auto clip = [](auto& v, auto lo, auto hi) {
    std::decay_t<decltype(v)> out;
    for (auto x : v)
      if (x >= lo && x <= hi) out.push_back(x);
    if (out.empty()) out = {lo, hi};
    v = out;
  };
  std::optional<JNode> grid = member(n, "grid");
  if (grid) grid->only({"p", "gamma_per_s"});
  if (auto a = grid ? member(*grid, "p") : std::nullopt) {
    const Axis ax = read_axis(*a);  // list or {start, stop, step|count}, strictly increasing
    if (ax.x.size() > 1000) a->fail("expected at most 1000 values of p");
    Y.grid_p.clear();
    for (size_t i = 0; i < ax.x.size(); ++i) {
      const double v = ax.x[i];
      if (std::floor(v) != v || v < Y.p_min || v > Y.p_max)
        a->fail("expected integers in p_bounds [" + std::to_string(Y.p_min) + ", " + std::to_string(Y.p_max) + "], got " +
                std::to_string(v) + " at index " + std::to_string(i));
      Y.grid_p.push_back(static_cast<int>(v));
    }
  } else {
    clip(Y.grid_p, Y.p_min, Y.p_max);
  }
  if (auto a = grid ? member(*grid, "gamma_per_s") : std::nullopt) {
    const Axis ax = read_axis(*a);
    if (ax.x.size() > 1000) a->fail("expected at most 1000 values of gamma");
    for (size_t i = 0; i < ax.x.size(); ++i)
      if (ax.x[i] < Y.gamma_min_per_s || ax.x[i] > Y.gamma_max_per_s)
        a->fail("expected thresholds in gamma_bounds_per_s [" + std::to_string(Y.gamma_min_per_s) + ", " +
                std::to_string(Y.gamma_max_per_s) + "] s^-1, got " + std::to_string(ax.x[i]) + " at index " + std::to_string(i));
    Y.grid_gamma_per_s = ax.x;
  } else {
    clip(Y.grid_gamma_per_s, Y.gamma_min_per_s, Y.gamma_max_per_s);
  }
  if (auto e = member(n, "empirical")) {
    e->only({"p", "gamma_per_s"});
    if (auto m = member(*e, "p")) Y.empirical_p = p_ok(*m);
    if (auto m = member(*e, "gamma_per_s")) Y.empirical_gamma_per_s = gamma_ok(*m);
  }
  if (Y.empirical_p < Y.p_min || Y.empirical_p > Y.p_max)
    n.fail("expected 'empirical.p' inside p_bounds (the default p = 20 is outside)");
  if (Y.empirical_gamma_per_s < Y.gamma_min_per_s || Y.empirical_gamma_per_s > Y.gamma_max_per_s)
    n.fail("expected 'empirical.gamma_per_s' inside gamma_bounds_per_s (the default 0.5 s^-1 is outside)");
  if (auto m = member(n, "truths")) Y.truths = static_cast<int>(int_in(*m, 1, 100000));
  if (auto m = member(n, "realizations")) Y.realizations = static_cast<int>(int_in(*m, 2, 100000));
  if (auto m = member(n, "seed")) Y.seed = static_cast<unsigned long long>(int_in(*m, 0, 9007199254740991LL));
  return Y;
}

GeoReference read_geo(const JNode& g) {
  g.only({"origin_lat_deg", "origin_lon_deg", "bearing_deg"});
  GeoReference r;
  r.present = true;
  r.origin_lat_deg = g.at("origin_lat_deg").number();
  if (std::abs(r.origin_lat_deg) > 90) g.at("origin_lat_deg").fail("expected a latitude in [-90, 90] degrees");
  r.origin_lon_deg = g.at("origin_lon_deg").number();
  if (r.origin_lon_deg < -180 || r.origin_lon_deg > 360)
    g.at("origin_lon_deg").fail("expected a longitude in [-180, 360] degrees");
  r.bearing_deg = g.at("bearing_deg").number();
  if (r.bearing_deg < 0 || r.bearing_deg >= 360)
    g.at("bearing_deg").fail("expected a bearing in [0, 360) degrees clockwise from north");
  return r;
}

Provenance read_provenance(const JNode& p) {
  p.only({"tool", "command", "date", "formula", "pressure", "sigma", "notes", "sources", "points", "min_seabed"});
  // import netcdf --min-seabed: the depth shallow samples were lowered to, how many, where.
  if (auto m = p.opt("min_seabed")) {
    m->only({"min_seabed_m", "raised_samples", "raised_ranges_m"});
    m->at("min_seabed_m").in_range(0, 11000, "m", true);
    if (m->at("raised_samples").integer() < 0) m->at("raised_samples").fail("expected a count >= 0");
    if (auto r = m->opt("raised_ranges_m")) {
      if (!r->is_array() || r->size() != 2) r->fail("expected [first, last] ranges in m");
      (*r)[0].in_range(0, 1e7, "m");
      (*r)[1].in_range(0, 1e7, "m");
    }
  }
  Provenance v;
  v.present = true;
  v.tool = p.string_or("tool", "");
  v.command = p.string_or("command", "");
  v.date = p.string_or("date", "");
  v.formula = p.string_or("formula", "");
  v.pressure = p.string_or("pressure", "");
  v.sigma = p.string_or("sigma", "");
  v.notes = p.string_or("notes", "");
  if (auto s = p.opt("sources")) {
    if (!s->is_array()) s->fail("expected an array of {\"role\", \"file\", \"variable\", \"member_index\"}");
    for (size_t i = 0; i < s->size(); ++i) {
      JNode e = (*s)[i];
      e.only({"role", "file", "variable", "member_index"});
      ProvenanceSource src;
      src.role = e.at("role").string();
      src.file = e.at("file").string();
      src.variable = e.at("variable").string();
      if (auto m = e.opt("member_index")) {
        src.member_index = static_cast<int>(m->integer());
        if (src.member_index < 0) m->fail("expected an index >= 0");
      }
      v.sources.push_back(std::move(src));
    }
  }
  if (auto c = p.opt("points")) {
    if (!c->is_object()) c->fail("expected an object of named counts");
    for (const auto& [k, val] : c->raw().items()) {
      const long long n = c->at(k).integer();
      if (n < 0) c->at(k).fail("expected a count >= 0");
      v.points.emplace_back(k, n);
    }
  }
  return v;
}

// Integer member (optionally inside [lo, hi]); a null is an error, not a default.
int read_int(const JNode& n, long long lo, long long hi) {
  const long long v = n.integer();
  if (v < lo || v > hi) n.fail("expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return static_cast<int>(v);
}

void no_nulls(const JNode& n) {
  for (auto it = n.raw().begin(); it != n.raw().end(); ++it)
    if (it->is_null())
      throw InputError(n.file(), n.path() + "." + it.key(), "expected a value, got null (omit the field for its default)");
}

RoutingSpec read_routing(const JNode& n, const Instance& I) {
  if (!n.is_object()) n.fail("expected an object");
  n.only({"base_path_m", "branches", "decision_stages", "offset_levels", "length_stages", "truth_regimes"});
  no_nulls(n);
  RoutingSpec R;
  const int N = I.stages();
  if (auto b = n.opt("base_path_m")) {
    R.base_path_m = b->numbers();
    if (static_cast<int>(R.base_path_m.size()) != N + 1) b->fail("expected " + std::to_string(N + 1) + " depths z0..zN (metres)");
  }
  if (auto b = n.opt("branches")) {
    if (!b->is_array()) b->fail("expected an array of {\"stage\", \"depths_m\"}");
    for (size_t i = 0; i < b->size(); ++i) {
      JNode e = (*b)[i];
      if (!e.is_object()) e.fail("expected {\"stage\", \"depths_m\"}");
      e.only({"stage", "depths_m"});
      no_nulls(e);
      RoutingBranch br;
      br.stage = read_int(e.at("stage"), 0, N - 1);
      br.depths_m = e.at("depths_m").numbers();
      if (br.depths_m.empty() || static_cast<int>(br.depths_m.size()) > N - br.stage)
        e.at("depths_m").fail("expected 1.." + std::to_string(N - br.stage) + " depths (waypoints stage+1 onwards, metres)");
      R.branches.push_back(std::move(br));
    }
  }
  if (auto d = n.opt("decision_stages")) {
    if (!d->is_array() || d->size() == 0) d->fail("expected a non-empty array of waypoint indices");
    for (size_t i = 0; i < d->size(); ++i) R.decision_stages.push_back(read_int((*d)[i], 1, N - 1));
  }
  if (auto o = n.opt("offset_levels")) {
    if (!o->is_array() || o->size() == 0) o->fail("expected a non-empty array of non-zero level offsets");
    for (size_t i = 0; i < o->size(); ++i) {
      const int v = read_int((*o)[i], -10000, 10000);
      if (v == 0) (*o)[i].fail("expected a non-zero level offset");
      R.offset_levels.push_back(v);
    }
  }
  if (auto l = n.opt("length_stages")) R.length_stages = read_int(*l, 1, N);
  if (auto t = n.opt("truth_regimes")) {
    if (!t->is_object()) t->fail("expected {\"thermocline_shift_m\": [...]}");
    t->only({"thermocline_shift_m"});
    no_nulls(*t);
    R.regime_shift_m = t->at("thermocline_shift_m").numbers();
    if (R.regime_shift_m.size() < 2) t->at("thermocline_shift_m").fail("expected at least two shifts (metres)");
  }
  return R;
}

std::string hex64(std::uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

double deepest_seabed_m(const Instance& I) {
  double zb_max = 0;
  for (const auto& pt : I.section.bathymetry_m.pts) zb_max = std::max(zb_max, pt.second);
  return zb_max;
}

double pe_depth_points(const Instance& I) {
  const auto& P = I.acoustics.pe;
  const double zmax = P.max_depth_m > 0 ? P.max_depth_m : 2 * deepest_seabed_m(I);
  return zmax / P.dz_m + 2;
}

}  // namespace

double pe_march_ops(const Instance& I) {
  return (I.section.max_range_m / I.acoustics.pe.dr_m + 1) * pe_depth_points(I) * I.acoustics.pe.pade_terms;
}

double tl_point_bound(const Instance& I) {
  const auto& X = I.acoustics;
  const double tl_nr = I.section.max_range_m / X.tl_range_step_m + 1;
  return tl_nr * ((X.tl_max_depth_m > 0 ? X.tl_max_depth_m : deepest_seabed_m(I)) / X.tl_depth_step_m + 1);
}

namespace {

// Names and descriptions reach reports, plots and terminals: one printable line each.
void check_printable(const std::string& file, const std::string& v, const std::string& key, size_t max_len) {
  for (unsigned char c : v)
    if (c < 0x20 || c == 0x7f)
      throw InputError(file, key, "expected printable text without control characters (newline, tab, escape, ...)");
  if (v.size() > max_len) throw InputError(file, key, "expected at most " + std::to_string(max_len) + " bytes");
}

void read_section(const JNode& s, Instance& I) {
  s.only({"max_range_m", "bathymetry_m", "sediment"});
  I.section.max_range_m = s.at("max_range_m").in_range(0, kMaxRange, "m", true);
  I.section.bathymetry_m = read_bathymetry(s.at("bathymetry_m"), I.section.max_range_m);
  auto sed = s.opt("sediment");
  if (sed) sed->only({"sound_speed_m_s", "density_g_cm3", "attenuation_db_per_lambda"});
  auto prof = [&](const char* key, double def, const YRange& yr) {
    if (sed)
      if (auto p = sed->opt(key)) return read_curve_or_const(*p, key, yr);
    Curve c;
    c.pts.emplace_back(0.0, def);
    return c;
  };
  // Fluid seabeds: soft mud to rock.
  I.section.sediment_sound_speed_m_s = prof("sound_speed_m_s", 1700.0, YRange{1000, 6000, false, "m/s"});
  I.section.sediment_density_g_cm3 = prof("density_g_cm3", 1.5, YRange{1, 5, false, "g/cm^3"});
  I.section.sediment_attenuation_db_per_lambda = prof("attenuation_db_per_lambda", 0.5, YRange{0, 50, false, "dB/lambda"});
}

void read_auv(const JNode& a, Instance& I) {
  a.only({"speed_m_s", "ctd_rate_hz", "max_pitch_deg", "depth_min_m", "depth_max_m", "seabed_clearance_m", "start_depth_m"});
  auto& A = I.auv;
  A.speed_m_s = a.range_or("speed_m_s", A.speed_m_s, 0, 100, "m/s", true);
  A.ctd_rate_hz = a.range_or("ctd_rate_hz", A.ctd_rate_hz, 0, 1e4, "Hz", true);
  A.max_pitch_deg = a.at("max_pitch_deg").positive();
  if (A.max_pitch_deg >= 90) a.at("max_pitch_deg").fail("expected a pitch in (0, 90) degrees");
  A.depth_min_m = a.at("depth_min_m").in_range(0, kMaxDepth, "m");
  A.depth_max_m = a.at("depth_max_m").in_range(0, kMaxDepth, "m", true);
  if (!(A.depth_max_m > A.depth_min_m))
    a.at("depth_max_m").fail("expected depth_max_m (LB) > depth_min_m (UB) = " + num(A.depth_min_m));
  A.seabed_clearance_m = a.range_or("seabed_clearance_m", A.seabed_clearance_m, 0, kMaxDepth, "m");
  A.start_depth_m = a.range_or("start_depth_m", A.depth_min_m, 0, kMaxDepth, "m");
  if (A.start_depth_m > A.depth_max_m) a.at("start_depth_m").fail("expected start depth <= depth_max_m");
  if (A.start_depth_m + A.seabed_clearance_m > I.section.seabed_depth(0))
    a.at("start_depth_m").fail("expected the start to keep the seabed clearance at r = 0");
}

// The graph's spacing, and its size checked before it is built.
void read_graph(const JNode& g, Instance& I, const std::string& file) {
  g.only({"stage_spacing_m", "level_spacing_m"});
  I.graph.stage_spacing_m = g.at("stage_spacing_m").positive();
  I.graph.level_spacing_m = g.at("level_spacing_m").positive();
  const double N = I.section.max_range_m / I.graph.stage_spacing_m;
  if (std::abs(N - std::round(N)) > 1e-6 * std::max(1.0, N) || std::round(N) < 1)
    g.at("stage_spacing_m").fail("expected a divisor of section.max_range_m (an integer number >= 1 of stages)");
  if (std::round(N) > 10000) g.at("stage_spacing_m").fail("expected at most 10000 stages (a fixed limit)");
  const double levels = (I.auv.depth_max_m - I.auv.depth_min_m) / I.graph.level_spacing_m;
  if (!(levels <= 10000)) g.at("level_spacing_m").fail("expected at most 10000 depth levels (a fixed limit)");
  // Graph size before it is built (doubles: no overflow). Every stage tests every pair of
  // levels; a node has at most 2·floor(Δr·tan θ / VR) + 1 successors.
  const Limits lim = limits();
  const double N_st = std::round(N), L = std::floor(levels + 1e-9) + 1;
  const double fan = std::min(
      L,
      2 * std::floor(I.graph.stage_spacing_m * std::tan(I.auv.max_pitch_deg * M_PI / 180) / I.graph.level_spacing_m + 1e-9) + 1);
  const double arcs = N_st * L * fan + L;
  check_limit(file, "graph.level_spacing_m", "the number of graph arcs (stages x levels x reachable levels)", arcs, lim.max_arcs,
              "AREABENCH_MAX_ARCS");
  check_limit(file, "graph.level_spacing_m", "the level pairs tested while building the graph (stages x levels^2)", N_st * L * L,
              10 * lim.max_arcs, "AREABENCH_MAX_ARCS (x10)");
  // Exact path counts: one big-number addition per arc, of about N·log2(fan) bits.
  check_work(file, "graph", "exact path counting (arcs x 64-bit words of the path count)",
             arcs * (N_st * std::log2(fan + 1) / 64 + 1));
}

void read_oa_grid(const JNode& o, Instance& I) {
  o.only({"range_step_m", "depth_step_m"});
  I.oa.range_step_m = o.at("range_step_m").positive();
  I.oa.depth_step_m = o.at("depth_step_m").positive();
  const double nodes = (I.section.max_range_m / I.oa.range_step_m + 1) * (I.auv.depth_max_m / I.oa.depth_step_m + 2);
  if (!(nodes <= 2e6)) {
    const bool depth = I.auv.depth_max_m / I.oa.depth_step_m > I.section.max_range_m / I.oa.range_step_m;
    o.at(depth ? "depth_step_m" : "range_step_m")
        .fail("expected an OA grid of at most 2e6 nodes (a fixed limit), got about " + num(nodes));
  }
}

// CTD samples and OA data of one path, before any is taken (doubles: no overflow). A segment
// is at most Δr / cos θ long and crosses at most Δr/dr_oa + Δz/dz_oa + 1 OA cells.
double max_path_data(const Instance& I, const std::string& file) {
  const Limits lim = limits();
  const double N = I.stages(), dr = I.graph.stage_spacing_m;
  const double dz = std::min(dr * std::tan(I.auv.max_pitch_deg * M_PI / 180), I.auv.depth_max_m - I.auv.depth_min_m);
  const double seg = std::hypot(dr, dz);
  const double samples = N * (std::ceil(seg / I.auv.sample_spacing_m()) + 1) + 1;
  // Blame the one further from its default (1 Hz, 1.54 m/s).
  const std::string field = I.auv.ctd_rate_hz / 1.0 > 1.54 / I.auv.speed_m_s ? "auv.ctd_rate_hz" : "auv.speed_m_s";
  check_limit(file, field, "the CTD samples along one path (length / (speed_m_s / ctd_rate_hz))", samples, lim.max_samples,
              "AREABENCH_MAX_SAMPLES");
  const double cells = N * (dr / I.oa.range_step_m + dz / I.oa.depth_step_m + 2) + 1;
  return std::min(samples, cells);
}

// The SVP prior (grid, mean and σ from arrays, CSV files or the thermocline model, Lr, Lz, Rω,
// Λc2); CSV text read goes to csv_text (it enters the content hash).
void read_svp(JNode p, Instance& I, const std::string& file, std::string& csv_text) {
  const std::string dir = std::filesystem::path(file).parent_path().string();
  p.only({"grid", "model", "mean_m_s", "sigma_m_s", "Lr_m", "Lz_m", "noise_variance_m2_s2", "unresolved_variance_m2_s2"});
  JNode g = p.at("grid");
  g.only({"ranges_m", "depths_m"});
  Axis ar = read_axis(g.at("ranges_m")), az = read_axis(g.at("depths_m"));
  if (ar.x.front() > 0 || ar.x.back() < I.section.max_range_m)
    g.at("ranges_m").fail("expected the SVP ranges to cover [0, section.max_range_m]");
  if (az.x.front() > I.auv.depth_min_m || az.x.back() < I.auv.depth_max_m)
    g.at("depths_m").fail("expected the SVP depths to cover the AUV depth range [depth_min_m, depth_max_m]");
  if (static_cast<double>(ar.size()) * az.size() > 200000) g.fail("expected at most 200000 SVP grid points");
  const int nr = ar.size(), nz = az.size();
  std::optional<ThermoclineModel> model;
  if (auto m = p.opt("model")) model = read_model(*m);
  auto field = [&](const char* key, bool is_mean) {
    Field2D f;
    f.r = ar;
    f.z = az;
    if (auto v = p.opt(key)) {
      f.v = read_values(*v, nr, nz, dir, &csv_text);
    } else if (model) {
      f.v.resize(nr, nz);
      for (int i = 0; i < nr; ++i)
        for (int j = 0; j < nz; ++j) f.v(i, j) = is_mean ? model->mean(ar.x[i], az.x[j]) : model->sigma(ar.x[i], az.x[j]);
    } else {
      p.fail(std::string("expected either 'model' or '") + key + "'");
    }
    return f;
  };
  I.svp.mean_m_s = field("mean_m_s", true);
  I.svp.sigma_m_s = field("sigma_m_s", false);
  I.svp.model = model ? "thermocline" : (p.opt("mean_m_s") && p.at("mean_m_s").is_object() ? "csv" : "arrays");
  for (int i = 0; i < nr; ++i)
    for (int j = 0; j < nz; ++j) {
      const double c = I.svp.mean_m_s.v(i, j), s = I.svp.sigma_m_s.v(i, j);
      const std::string at = "[" + std::to_string(i) + "][" + std::to_string(j) + "]";
      if (!(c >= 1300 && c <= 1800))
        throw InputError(file, "svp.mean_m_s" + at, "expected a sea-water sound speed in [1300, 1800] m/s, got " + num(c));
      if (!(s >= 0 && s <= 100))
        throw InputError(file, "svp.sigma_m_s" + at, "expected a standard deviation in [0, 100] m/s, got " + num(s));
    }
  I.svp.Lr_m = p.at("Lr_m").in_range(0, kMaxCoord, "m", true);
  I.svp.Lz_m = p.at("Lz_m").in_range(0, kMaxDepth, "m", true);
  // (m/s)²: a standard deviation of at most 100 m/s, as sigma_m_s.
  // At least 1e-8 (m/s)² (a 1e-4 m/s CTD): a smaller Rω makes Cov(d',d') numerically singular.
  I.svp.noise_variance = p.at("noise_variance_m2_s2").in_range(1e-8, 1e4, "(m/s)^2");
  I.svp.unresolved_variance = p.range_or("unresolved_variance_m2_s2", 0.0, 0, 1e4, "(m/s)^2");
}

void check_oa_memory(const Instance& I, const std::string& file, double max_data) {
  // OA memory of one evaluation, M = OA data of the longest path, plus the range/depth
  // correlation tables. Dense (AREABENCH_OA=dense): Cov(d',d') (M x M, and its Cholesky factor)
  // and Cov(c1,d') (SVP points x M). Banded (the default, objectives/oa/src/banded_oa.cpp): the
  // factor's panels M x W, its window (W + 256)², one column block's solve (64 x 4R of data)
  // and the per-point sums, W = the data within the range cut R of one datum plus a 64-row
  // block; R = 10.5 Lr (rho_cut = 1e-24, below what the default tolerance picks on sections
  // of up to 10^6 data with σ/√Rω up to 10^4).
  const int nr = I.svp.sigma_m_s.r.size(), nz = I.svp.sigma_m_s.z.size();
  const double n_svp = static_cast<double>(nr) * nz;
  const double oa_nr = I.section.max_range_m / I.oa.range_step_m + 2, oa_nz = I.auv.depth_max_m / I.oa.depth_step_m + 3;
  const char* oa_env = std::getenv("AREABENCH_OA");
  const bool dense_oa = oa_env && std::string(oa_env) == "dense";
  double oa_bytes = 8.0 * (nr * oa_nr + nz * oa_nz + 4 * oa_nr * oa_nz);
  if (dense_oa) {
    oa_bytes += 8.0 * (2 * max_data * max_data + 2 * n_svp * max_data);
  } else {
    const double per_m = max_data / std::max(I.section.max_range_m, 1.0);  // data per metre of range
    const double r_cut = 10.5 * I.svp.Lr_m;
    const double W = std::min(max_data, per_m * (r_cut + I.graph.stage_spacing_m) + 64);
    const double chunk_rows = std::min(max_data, per_m * 4 * r_cut + 128);
    oa_bytes += 8.0 * (max_data * W + (W + 256) * (W + 256) + 64 * chunk_rows + 2 * n_svp) + 4.0 * 8 * max_data;
  }
  check_memory(file, "oa_grid",
               std::string("objective analysis of one path (") + (dense_oa ? "dense, " : "banded, ") +
                   std::to_string(static_cast<long long>(max_data)) + " OA data, " +
                   std::to_string(static_cast<long long>(n_svp)) + " SVP points)",
               oa_bytes);
}

void read_acoustics(const JNode& a, Instance& I) {
  a.only({"frequency_hz", "hydrophone_depth_m", "tl_grid", "alpha", "tl_weights", "pe"});
  auto& X = I.acoustics;
  X.frequency_hz = a.at("frequency_hz").in_range(0, 1e5, "Hz", true);
  X.hydrophone_depth_m = a.at("hydrophone_depth_m").in_range(0, kMaxDepth, "m", true);
  if (X.hydrophone_depth_m >= I.section.seabed_depth(0))
    a.at("hydrophone_depth_m").fail("expected a hydrophone above the seabed at r = 0");
  if (auto t = a.opt("tl_grid")) {
    t->only({"range_step_m", "depth_step_m", "min_range_m", "max_depth_m"});
    X.tl_range_step_m = t->range_or("range_step_m", X.tl_range_step_m, 0, kMaxRange, "m", true);
    X.tl_depth_step_m = t->range_or("depth_step_m", X.tl_depth_step_m, 0, kMaxDepth, "m", true);
    X.tl_min_range_m = t->range_or("min_range_m", 0, 0, I.section.max_range_m, "m (0 to section.max_range_m)");
    X.tl_max_depth_m = t->range_or("max_depth_m", 0, 0, kMaxDepth, "m");
  }
  X.alpha = a.range_or("alpha", X.alpha, 0, 1, "");
  X.tl_weights = a.string_or("tl_weights", X.tl_weights);
  if (X.tl_weights != "cell_area" && X.tl_weights != "uniform") a.at("tl_weights").fail("expected \"cell_area\" or \"uniform\"");
  if (auto pe = a.opt("pe")) {
    pe->only({"dr_m", "dz_m", "pade_terms", "stability_constraints", "stability_range_m", "c0_m_s", "max_depth_m",
              "absorbing_layer_m"});
    auto& P = X.pe;
    P.dr_m = pe->range_or("dr_m", P.dr_m, 0, I.section.max_range_m, "m (at most section.max_range_m)", true);
    P.dz_m = pe->range_or("dz_m", P.dz_m, 0, kMaxDepth, "m", true);
    if (auto v = pe->opt("pade_terms")) {
      P.pade_terms = static_cast<int>(v->integer());
      if (P.pade_terms < 1 || P.pade_terms > 10) v->fail("expected an integer in [1, 10]");
    }
    if (auto v = pe->opt("stability_constraints")) {
      P.stability_constraints = static_cast<int>(v->integer());
      if (P.stability_constraints < 0 || P.stability_constraints > 2) v->fail("expected 0, 1 or 2 (RAM's ns)");
    }
    P.stability_range_m = pe->range_or("stability_range_m", 0, 0, kMaxRange, "m");
    // The Padé coefficients are computed for k0 = 2πf/c0: a reference far from sea-water
    // speeds makes their system singular.
    P.c0_m_s = pe->range_or("c0_m_s", P.c0_m_s, 1000, 6000, "m/s");
    P.max_depth_m = pe->range_or("max_depth_m", 0, 0, 2 * kMaxDepth, "m");
    P.absorbing_layer_m = pe->range_or("absorbing_layer_m", 0, 0, 2 * kMaxDepth, "m");
  }
}

// PE size before any is allocated (doubles: no overflow).
void check_acoustic_sizes(const Instance& I, const std::string& file) {
  const auto& X = I.acoustics;
  const auto& P = X.pe;
  const double nz = pe_depth_points(I), nr = I.section.max_range_m / P.dr_m + 1;
  const double tl_nr = I.section.max_range_m / X.tl_range_step_m + 1;
  const double tl_nz = tl_point_bound(I) / tl_nr;
  check_limit(file, "acoustics.tl_grid.depth_step_m", "TL grid points (ranges x depths)", tl_nr * tl_nz, 1e6, "");
  check_memory(file, "acoustics.pe.dz_m",
               "the PE depth grid (" + std::to_string(static_cast<long long>(nz)) + " points, " + std::to_string(P.pade_terms) +
                   " Pade terms)",
               16.0 * nz * (4.0 * P.pade_terms + 16));
  check_work(file, "acoustics.pe.dr_m", "one PE march (range steps x depth points x Pade terms)", nr * nz * P.pade_terms);
  // The TL Jacobian is linear_tl's, not the instance's: its memory (dense A, or AᵀWA streamed
  // from the tangent march) is checked where it is built (objectives/tl/src/linear_tl.cpp), so
  // an instance too long for it still serves the PE, mc_tl and the SVP problems.
}

void read_best_known(const JNode& b, Instance& I, const std::string& file) {
  for (size_t i = 0; i < b.size(); ++i) {
    JNode e = b[i];
    e.only({"objective", "value", "path_m", "solver"});
    BestKnown k;
    k.objective = e.at("objective").string();
    k.value = e.at("value").number();
    if (auto p = e.opt("path_m")) {
      if (p->size() > 100001) p->fail("expected at most 100001 depths");
      k.path_m = p->numbers();
      for (size_t j = 0; j < k.path_m.size(); ++j)
        if (std::abs(k.path_m[j]) > kMaxDepth) (*p)[j].fail("expected a depth within [-11000, 11000] m");
    }
    k.solver = e.string_or("solver", "");
    check_printable(file, k.objective, "best_known.objective", 200);
    check_printable(file, k.solver, "best_known.solver", 200);
    I.best_known.push_back(std::move(k));
  }
}

}  // namespace

Instance parse_instance(const std::string& text, const std::string& file) {
  const json doc = detail::parse_json_text(text, file);
  JNode root(doc, "", file);
  if (!root.is_object()) root.fail("expected a JSON object at the top level");
  if (root.has("fleet")) return detail::parse_fleet(doc, file);
  root.only({"$schema", "name", "description", "section", "svp", "auv", "graph", "oa_grid", "weights", "acoustics", "best_known",
             "yoyo", "routing", "geo", "provenance"});
  if (auto sc = root.opt("$schema")) (void)sc->string();  // for editors; must be a string (as the schema says)
  Instance I;
  I.file = file;
  I.name = root.string_or("name", std::filesystem::path(file).stem().string());
  I.description = root.string_or("description", "");
  check_printable(file, I.name, "name", 200);
  check_printable(file, I.description, "description", 10000);
  if (I.name.empty() || I.name.find_first_not_of(' ') == std::string::npos)
    throw InputError(file, "name", "expected a non-empty name");

  // In this order: each block's checks read the blocks before it.
  read_section(root.at("section"), I);
  read_auv(root.at("auv"), I);
  read_graph(root.at("graph"), I, file);
  read_oa_grid(root.at("oa_grid"), I);
  const double max_data = max_path_data(I, file);
  std::string csv_text;
  read_svp(root.at("svp"), I, file, csv_text);
  check_oa_memory(I, file, max_data);

  if (auto w = root.opt("weights")) {
    w->only({"svp"});
    I.svp_weights = w->string_or("svp", "cell_area");
    if (I.svp_weights != "cell_area" && I.svp_weights != "uniform") w->at("svp").fail("expected \"cell_area\" or \"uniform\"");
  }

  I.has_acoustics = false;
  if (auto a = root.opt("acoustics")) {
    I.has_acoustics = true;
    read_acoustics(*a, I);
    check_acoustic_sizes(I, file);
  }

  if (auto b = root.opt("best_known")) read_best_known(*b, I, file);

  if (root.has("yoyo")) {
    JNode y = root.at("yoyo");
    if (y.raw().is_null()) y.fail("expected an object, got null (leave the block out to take the defaults)");
    I.yoyo = read_yoyo(y);
  }
  if (auto g = root.opt("geo")) I.geo = read_geo(*g);
  if (auto p = root.opt("provenance")) I.provenance = read_provenance(*p);
  if (root.has("routing")) {
    if (root.raw().at("routing").is_null())
      root.at("routing").fail("expected an object (omit the block for the defaults), got null");
    I.routing = read_routing(root.at("routing"), I);
  }

  I.raw_json = doc.dump();
  I.content_hash = hex64(detail::fnv1a64(csv_text, detail::fnv1a64(I.raw_json)));
  return I;
}

bool looks_like_instance(const std::string& path) {
  const std::string suffix = ".schema.json";
  if (path.size() >= suffix.size() && path.compare(path.size() - suffix.size(), suffix.size(), suffix) == 0) return false;
  std::string text;
  try {
    text = detail::read_text_file(path, path);
  } catch (const InputError&) {
    return true;  // load_instance reports it
  }
  const json j = json::parse(text, nullptr, /*allow_exceptions=*/false, /*ignore_comments=*/true);
  if (j.is_discarded() || !j.is_object()) return true;
  return j.contains("section") || j.contains("svp") || j.contains("auv") || j.contains("fleet");
}

Instance load_instance(const std::string& path) { return parse_instance(detail::read_text_file(path, path), path); }

}  // namespace areabench
