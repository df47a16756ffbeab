#include "areabench/tl/setup.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "areabench/errors.hpp"

namespace areabench::tl {

namespace {

constexpr double kLayerMaxAttnDbPerLambda = 10.0;  // RAM's test value at the grid bottom

double curve_at(const Curve& c, double x, double fallback) { return c.empty() ? fallback : c.at(x); }

// A sediment curve (depth below the seabed) as an absolute-depth profile under seabed zb.
pe::DepthProfile sediment_profile(const Curve& c, double zb, double fallback) {
  pe::DepthProfile p;
  if (c.empty()) return {{zb, fallback}};
  for (const auto& [d, v] : c.pts) {
    const double z = zb + std::max(0.0, d);
    if (!p.empty() && z <= p.back().z_m) continue;
    p.push_back({z, v});
  }
  return p;
}

// Sediment attenuation followed by the absorbing ramp from z_start to z_full (see setup.hpp).
pe::DepthProfile attenuation_profile(const Curve& c, double zb, double z_start, double z_full) {
  pe::DepthProfile p;
  for (const auto& pt : sediment_profile(c, zb, 0.5))
    if (pt.z_m < z_start) p.push_back(pt);
  const double a0 = curve_at(c, z_start - zb, 0.5);
  p.push_back({z_start, a0});
  p.push_back({z_full, std::max(a0, kLayerMaxAttnDbPerLambda)});
  return p;
}

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::uint64_t fnv(const void* data, std::size_t n, std::uint64_t h = 1469598103934665603ull) {
  const auto* b = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= b[i];
    h *= 1099511628211ull;
  }
  return h;
}

// The instance field behind a pe::validate message ("Config.dz_m = ...: expected ..."), so that
// the refusal names what to edit in the file.
std::string instance_field(const std::string& msg) {
  static const std::pair<const char*, const char*> map[] = {
      {"Config.frequency_hz", "acoustics.frequency_hz"},  {"Config.dr_m", "acoustics.pe.dr_m"},
      {"Config.dz_m", "acoustics.pe.dz_m"},                {"Config.max_depth_m", "acoustics.pe.max_depth_m"},
      {"Config.c0_mps", "acoustics.pe.c0_m_s"},            {"Config.pade_terms", "acoustics.pe.pade_terms"},
      {"Config.stability_constraints", "acoustics.pe.stability_constraints"},
      {"Config.stability_range_m", "acoustics.pe.stability_range_m"},
      {"Config.source_depth_m", "acoustics.hydrophone_depth_m"},
      {"Config.receiver_depth_m", "acoustics.hydrophone_depth_m"},
      {"Config.max_range_m", "section.max_range_m"},       {"Config.plot_max_depth_m", "acoustics.pe.max_depth_m"},
      {"Environment.bathymetry", "section.bathymetry_m"},  {"Environment.profiles", "section.sediment"},
      {"SoundSpeedGrid", "svp"}};
  for (const auto& [cfg, field] : map)
    if (msg.rfind(cfg, 0) == 0) return field;
  return "acoustics";
}

}  // namespace

bool has_acoustics(const Instance& inst) { return inst.has_acoustics; }

PeSetup make_pe_setup(const Instance& inst) {
  const Acoustics& A = inst.acoustics;
  const PeSettings& S = A.pe;
  const Section& sec = inst.section;
  const std::string file = inst.file.empty() ? inst.name : inst.file;
  const double rmax = sec.max_range_m;

  double zb_max = 0;
  for (const auto& [r, z] : sec.bathymetry_m.pts) zb_max = std::max(zb_max, z);
  zb_max = std::max(zb_max, sec.seabed_depth(rmax));

  PeSetup out;
  out.zmax_m = S.max_depth_m > 0 ? S.max_depth_m : 2.0 * zb_max;
  if (!(out.zmax_m > zb_max + 2 * S.dz_m))
    throw InputError(file, "acoustics.pe.max_depth_m",
                     "a computational depth below the deepest seabed (" + num(zb_max) + " m), got " + num(out.zmax_m));
  out.absorbing_layer_m = S.absorbing_layer_m > 0 ? S.absorbing_layer_m : 2.0 / 3.0 * (out.zmax_m - zb_max);
  if (!(out.absorbing_layer_m < out.zmax_m - zb_max))
    throw InputError(file, "acoustics.pe.absorbing_layer_m",
                     "a layer thinner than the sediment below the deepest seabed (" + num(out.zmax_m - zb_max) +
                         " m), got " + num(out.absorbing_layer_m));
  const double z_start = out.zmax_m - out.absorbing_layer_m;
  const double z_full = out.zmax_m - out.absorbing_layer_m / 3.0;

  pe::Config& c = out.problem.config;
  c.frequency_hz = A.frequency_hz;
  c.source_depth_m = A.hydrophone_depth_m;
  c.receiver_depth_m = A.hydrophone_depth_m;
  c.max_range_m = rmax;
  c.dr_m = S.dr_m;
  c.max_depth_m = out.zmax_m;
  c.dz_m = S.dz_m;
  // No RAM tl.grid from an instance (the objectives read the TL-grid receivers; only `tl --ram-in`
  // writes one, from its own Config): 0 keeps the validator from counting a full-field grid
  // (3 GB on a 4300-m, 220-km section) that is never allocated.
  c.plot_max_depth_m = 0.0;
  c.c0_mps = S.c0_m_s;
  c.pade_terms = S.pade_terms;
  c.stability_constraints = S.stability_constraints;
  c.stability_range_m = S.stability_range_m;

  // Bathymetry: the instance curve from r = 0 (the PE keeps the last depth beyond its end).
  auto& bathy = out.problem.environment.bathymetry;
  bathy.push_back({0.0, sec.seabed_depth(0.0)});
  for (const auto& [r, z] : sec.bathymetry_m.pts)
    if (r > 0 && r <= rmax + S.dr_m) bathy.push_back({r, z});

  // Sediment profile sets where the seabed has moved.
  auto& sets = out.problem.environment.profiles;
  const double check = std::max(S.dr_m, 50.0), tol = std::max(S.dz_m, 1.0);
  double zb_last = -1e9;
  for (double r = 0; r <= rmax + 1e-9; r += check) {
    const double zb = sec.seabed_depth(r);
    if (std::abs(zb - zb_last) < tol) continue;
    zb_last = zb;
    pe::RangeProfiles p;
    p.range_m = sets.empty() ? 0.0 : r;
    p.water_c = {{0.0, 1500.0}};  // replaced by the water field
    p.seabed_c = sediment_profile(sec.sediment_sound_speed_m_s, zb, 1700.0);
    p.seabed_rho = sediment_profile(sec.sediment_density_g_cm3, zb, 1.5);
    p.seabed_attn = attenuation_profile(sec.sediment_attenuation_db_per_lambda, zb, z_start, z_full);
    sets.push_back(std::move(p));
  }

  pe::SoundSpeedGrid g;
  const Field2D& m = inst.svp.mean_m_s;
  g.ranges_m = m.r.x;
  g.depths_m = m.z.x;
  g.c_mps.resize(g.ranges_m.size() * g.depths_m.size());
  for (int i = 0; i < m.r.size(); ++i)
    for (int j = 0; j < m.z.size(); ++j) g.c_mps[i * m.z.size() + j] = m.v(i, j);
  out.problem.environment.water_field = std::move(g);

  // TL grid.
  TlGrid& G = out.grid;
  const double dR = A.tl_range_step_m, dZ = A.tl_depth_step_m;
  const double r0 = A.tl_min_range_m > 0 ? A.tl_min_range_m : dR;
  for (double r = r0; r <= rmax + 1e-9; r += dR) G.ranges_m.push_back(r);
  const double zmax_tl = A.tl_max_depth_m > 0 ? A.tl_max_depth_m : zb_max;
  for (double z = dZ; z <= zmax_tl + 1e-9; z += dZ) G.depths_m.push_back(z);
  if (G.ranges_m.empty())
    throw InputError(file, A.tl_min_range_m > 0 ? "acoustics.tl_grid.min_range_m" : "acoustics.tl_grid.range_step_m",
                     "at least one TL range in (0, max_range_m = " + num(rmax) + " m], the first at " + num(r0) + " m");
  if (G.depths_m.empty())
    throw InputError(file, A.tl_max_depth_m > 0 ? "acoustics.tl_grid.max_depth_m" : "acoustics.tl_grid.depth_step_m",
                     "at least one TL depth: depths run from depth_step_m = " + num(dZ) + " m down to " + num(zmax_tl) +
                         " m (tl_grid.max_depth_m, 0: the deepest seabed)");
  if (r0 < S.dr_m)
    throw InputError(file, "acoustics.tl_grid.min_range_m", "a first TL range >= pe.dr_m (" + num(S.dr_m) + " m)");
  std::vector<double> w;
  const bool uniform = A.tl_weights == "uniform";
  G.weight_unit = uniform ? "" : "m^2";
  for (int ir = 0; ir < static_cast<int>(G.ranges_m.size()); ++ir) {
    const double r = G.ranges_m[ir], zb = sec.seabed_depth(r);
    const double width = std::min(rmax, r + 0.5 * dR) - (r - 0.5 * dR);
    for (int iz = 0; iz < static_cast<int>(G.depths_m.size()); ++iz) {
      const double z = G.depths_m[iz];
      if (z > zb + 1e-9) continue;
      const double lo = iz == 0 ? 0.0 : z - 0.5 * dZ, hi = std::min(zb, z + 0.5 * dZ);
      G.range_index.push_back(ir);
      G.depth_index.push_back(iz);
      w.push_back(uniform ? 1.0 : width * std::max(0.0, hi - lo));
    }
  }
  if (G.size() == 0) throw InputError(file, "acoustics.tl_grid", "at least one TL point in the water");
  G.weights = Eigen::Map<Eigen::VectorXd>(w.data(), static_cast<Eigen::Index>(w.size()));

  pe::OutputRequest& q = out.request;
  q.ram_line = false;
  q.receiver_ranges_m = G.ranges_m;
  q.receiver_depths_m = G.depths_m;
  q.range_average_alpha = A.alpha;

  try {
    pe::validate(out.problem);
  } catch (const std::invalid_argument& e) {
    throw InputError(file, instance_field(e.what()), std::string("a PE set-up the solver accepts: ") + e.what());
  }
  return out;
}

void check_pe_setup(const Instance& inst) {
  if (has_acoustics(inst)) (void)make_pe_setup(inst);
}

std::string PeSetup::describe() const {
  const pe::Config& c = problem.config;
  std::ostringstream os;
  os << "pe{f=" << num(c.frequency_hz) << ",zs=" << num(c.source_depth_m) << ",rmax=" << num(c.max_range_m)
     << ",dr=" << num(c.dr_m) << ",zmax=" << num(c.max_depth_m) << ",dz=" << num(c.dz_m) << ",c0=" << num(c.c0_mps)
     << ",np=" << c.pade_terms << ",ns=" << c.stability_constraints << ",rs=" << num(c.stability_range_m) << "}";
  os << "bathy{";
  for (const auto& b : problem.environment.bathymetry) os << num(b.range_m) << ":" << num(b.depth_m) << ";";
  os << "}sets{";
  for (const auto& s : problem.environment.profiles) {
    os << num(s.range_m) << "[";
    for (const auto* p : {&s.seabed_c, &s.seabed_rho, &s.seabed_attn}) {
      for (const auto& pt : *p) os << num(pt.z_m) << ":" << num(pt.value) << ",";
      os << "|";
    }
    os << "]";
  }
  const auto& g = std::get<pe::SoundSpeedGrid>(problem.environment.water_field);
  os << "}water{" << g.ranges_m.size() << "x" << g.depths_m.size() << ":"
     << fnv(g.c_mps.data(), g.c_mps.size() * sizeof(double)) << ","
     << fnv(g.ranges_m.data(), g.ranges_m.size() * sizeof(double)) << ","
     << fnv(g.depths_m.data(), g.depths_m.size() * sizeof(double)) << "}";
  os << "tl{alpha=" << num(request.range_average_alpha) << ",nsig=" << num(request.range_average_nsigma) << ",r=";
  for (double r : grid.ranges_m) os << num(r) << ",";
  os << "z=";
  for (double z : grid.depths_m) os << num(z) << ",";
  os << "n=" << grid.size() << "}";
  return os.str();
}

TlField tl_points(const TlGrid& g, const pe::Result& r) {
  TlField f;
  tl_points(g, r, f);
  return f;
}

void tl_points(const TlGrid& g, const pe::Result& r, TlField& f) {
  const int q = g.size();
  f.tl_db.resize(q);
  f.tlr_db.resize(q);
  const bool has_tlr = r.tlr_db.size() > 0;
  for (int k = 0; k < q; ++k) {
    const int d = g.depth_index[k], i = g.range_index[k];
    f.tl_db[k] = r.tl_db(d, i);
    f.tlr_db[k] = has_tlr ? r.tlr_db(d, i) : r.tl_db(d, i);
  }
}

TlField solve_tl(pe::Solver& solver, const PeSetup& setup, const std::vector<double>& c_grid, pe::Result& scratch) {
  solver.set_water_grid_values(c_grid);
  solver.run(setup.request, scratch);
  return tl_points(setup.grid, scratch);
}

void solve_tl(pe::Solver& solver, const PeSetup& setup, const std::vector<double>& c_grid, pe::Result& scratch,
              TlField& out) {
  solver.set_water_grid_values(c_grid);
  solver.run(setup.request, scratch);
  tl_points(setup.grid, scratch, out);
}

}  // namespace areabench::tl
