#include "areabench/runner/generate.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <random>
#include <stdexcept>

#include "areabench/fileio.hpp"
#include "areabench/graph.hpp"
#include "areabench/instance.hpp"
#include "areabench/protocol.hpp"

namespace areabench::runner {

using ojson = nlohmann::ordered_json;

namespace {

struct Rng {
  std::mt19937_64 g;
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(g); }
  int integer(int a, int b) { return std::uniform_int_distribution<int>(a, b)(g); }
  double round_to(double v, double q) { return std::round(v / q) * q; }
};

// Family knobs: a family point fixes some of them, the rest are drawn. NaN / 0 means "draw".
struct Knobs {
  std::string bathymetry = "";  // "shelf", "flat", "seamount"; "" -> from the family name
  double log10_paths = NAN;     // target graph size, ±0.5 decade
  double lr_over_dr = NAN;      // Lr relative to the stage spacing Δr
  double thickness_over_vr = NAN;  // thermocline thickness relative to the level spacing VR
  double noise = NAN;           // Rω, (m/s)²
};

// Exact start-to-end path count of a graph whose levels are all in the water everywhere (LB +
// clearance above the shallowest seabed, as every draw ensures): start at level 0, N stages,
// at most `reach` levels up or down per stage. Returns log10 of the count.
double log10_paths(int levels, int reach, int N) {
  std::vector<double> c(levels, 0.0), n(levels);
  c[0] = 1;
  for (int k = 0; k < N; ++k) {
    std::fill(n.begin(), n.end(), 0.0);
    for (int j = 0; j < levels; ++j)
      for (int d = -reach; d <= reach; ++d)
        if (j + d >= 0 && j + d < levels) n[j + d] += c[j];
    c.swap(n);
  }
  double total = 0;
  for (double v : c) total += v;
  return std::log10(total);
}

// One draw of a family member. Ranges are those of shelf and coastal sections like the thesis's
// MB06 (Ch. 9): thermoclines 10-35 m/s strong at 15-60 m, shelves 70-200 m.
ojson draw(const std::string& family, const Knobs& K, Rng& R, std::uint64_t seed, int index, double dz_svp_cap) {
  const std::string bathy = K.bathymetry.empty() ? (family == "flat" ? "flat" : "shelf") : K.bathymetry;
  const bool shelf = bathy == "shelf";
  int N = R.integer(4, 10);                            // stages
  const double dr = bathy != "flat" ? R.round_to(R.uniform(500, 1500), 250) : R.round_to(R.uniform(250, 1000), 250);
  const double z_shelf = R.round_to(R.uniform(70, 200), 1);  // seabed at r = 0, m
  const double clearance = 5, ub = 5;
  int levels = R.integer(4, 10);
  double vr = R.round_to(R.uniform(5, 12), 0.5);
  int per_stage = R.integer(1, std::max(1, levels - 1));  // levels the AUV may change per stage
  if (std::isfinite(K.log10_paths)) {
    // Graph size graded: redraw (N, levels, reach) until the exact count is within ±0.5 decade.
    for (int attempt = 0; attempt < 2000; ++attempt) {
      N = R.integer(3, 16);
      levels = R.integer(3, 14);
      per_stage = R.integer(1, levels - 1);
      if (std::abs(log10_paths(levels, per_stage, N) - K.log10_paths) <= 0.5) break;
    }
    vr = R.round_to(R.uniform(3, 6), 0.5);  // many levels must fit above a 70 m shelf
  }
  const double rmax = N * dr;
  const double z_deep = shelf ? z_shelf + R.round_to(R.uniform(30, 400), 1) : z_shelf;
  // LB + clearance must stay above the shallowest seabed (the shelf, or the seamount's top).
  const double z_top = bathy == "seamount" ? R.round_to(R.uniform(0.6, 0.85) * z_shelf, 1) : z_shelf;
  while (ub + (levels - 1) * vr + clearance > z_top - 2 && vr > 2) vr = std::max(2.0, vr - 0.5);
  while (ub + (levels - 1) * vr + clearance > z_top - 2 && levels > 2) --levels;
  per_stage = std::min(per_stage, levels - 1);
  const double lb = ub + (levels - 1) * vr;
  const double pitch_deg = std::atan((per_stage + 0.4) * vr / dr) * 180 / M_PI;

  const double zt0 = R.round_to(R.uniform(15, std::max(16.0, std::min(60.0, 0.45 * z_top))), 0.5);
  const double zt1 = zt0 + (shelf ? R.round_to(R.uniform(0, 20), 0.5) : 0.0);
  const double thick = std::isfinite(K.thickness_over_vr) ? std::max(1.0, R.round_to(K.thickness_over_vr * vr, 0.5))
                                                          : R.round_to(R.uniform(6, 25), 0.5);
  const double drop = R.round_to(R.uniform(10, 35), 0.5);
  const double zmax_svp = std::ceil((z_deep + 5) / 5) * 5;
  // SVP depth axis: coarse (5 m, 10 m below 300 m) except a fine band around the thermocline
  // (step at most a third of its thickness, capped by the caller's refinement), so the grid
  // resolves the σ peak (checked afterwards against a 0.25 m twin, see generate_instance).
  const double coarse = zmax_svp > 300 ? 10.0 : 5.0;
  const double fine = std::min({coarse, std::max(0.5, std::floor(thick / 3 * 2) / 2), dz_svp_cap});
  const double iw_amp = R.round_to(R.uniform(0, 5), 0.1), xi = R.round_to(R.uniform(0.5, 2.5), 0.05);
  const double band_lo = std::max(0.0, std::min(zt0, zt1) - thick - iw_amp - 3 * xi);
  const double band_hi = std::min(zmax_svp, std::max(zt0, zt1) + thick + iw_amp + 3 * xi);
  std::vector<double> depths;
  for (double z = 0; z <= zmax_svp + 1e-9; z += coarse) depths.push_back(z);
  for (double z = std::floor(band_lo / fine) * fine; z <= band_hi + 1e-9; z += fine) depths.push_back(std::round(z * 1000) / 1000);
  std::sort(depths.begin(), depths.end());
  depths.erase(std::unique(depths.begin(), depths.end(), [](double a, double b) { return std::abs(a - b) < 1e-6; }), depths.end());
  const double lr = std::isfinite(K.lr_over_dr) ? R.round_to(K.lr_over_dr * dr, 10) : R.round_to(R.uniform(300, 2000), 50);
  const double noise = std::isfinite(K.noise) ? K.noise : 0.04;

  ojson j;
  j["$schema"] = "instance.schema.json";
  j["name"] = family + "-" + std::to_string(seed) + "-" + std::to_string(index);
  j["description"] =
      fmt::format("generated {} section: {:.0f} km, seabed {:.0f}-{:.0f} m ({}), thermocline {:.0f} m / {:.0f} m/s, {} stages x {} levels",
                  family, rmax / 1000, bathy == "seamount" ? z_top : z_shelf, z_deep, bathy, zt0, drop, N, levels);
  ojson section;
  section["max_range_m"] = rmax;
  if (shelf) {
    section["bathymetry_m"] = {{"shelf_break", {{"shelf_depth_m", z_shelf}, {"deep_depth_m", z_deep},
                                                {"break_range_m", R.round_to(R.uniform(0.4, 0.9) * rmax, 100)},
                                                {"width_m", R.round_to(R.uniform(0.1, 0.4) * rmax, 100)}}}};
  } else if (bathy == "seamount") {
    // A Gaussian-shaped rise to z_top centred mid-section, tabulated every rmax/40.
    const double rc = R.round_to(R.uniform(0.35, 0.65) * rmax, 50), w = R.round_to(R.uniform(0.08, 0.2) * rmax, 50);
    ojson pts = ojson::array();
    for (int k = 0; k <= 40; ++k) {
      const double r = rmax * k / 40.0, u = (r - rc) / w;
      pts.push_back(ojson::array({r, std::round((z_shelf - (z_shelf - z_top) * std::exp(-0.5 * u * u)) * 10) / 10}));
    }
    section["bathymetry_m"] = pts;
  } else {
    section["bathymetry_m"] = ojson::array({ojson::array({0.0, z_shelf}), ojson::array({rmax, z_shelf})});
  }
  const double cs = R.round_to(R.uniform(1580, 1750), 5);
  section["sediment"] = {{"sound_speed_m_s", ojson::array({ojson::array({0, cs}), ojson::array({50, cs + 100})})},
                         {"density_g_cm3", R.round_to(R.uniform(1.4, 2.0), 0.05)},
                         {"attenuation_db_per_lambda", R.round_to(R.uniform(0.1, 0.6), 0.05)}};
  j["section"] = section;
  ojson model = {{"type", "thermocline"},
                 {"surface_speed_m_s", R.round_to(R.uniform(1505, 1525), 0.5)},
                 {"mixed_layer_gradient_per_s", R.round_to(R.uniform(0, 0.03), 0.001)},
                 {"thermocline_depth_m", ojson::array({ojson::array({0.0, zt0}), ojson::array({rmax, zt1})})},
                 {"thermocline_thickness_m", thick},
                 {"speed_drop_m_s", drop},
                 {"deep_gradient_per_s", 0.017},
                 {"internal_wave", {{"amplitude_m", iw_amp},
                                    {"wavelength_m", R.round_to(R.uniform(2000, 8000), 100)},
                                    {"phase_deg", R.round_to(R.uniform(0, 360), 1)}}},
                 {"displacement_rms_m", xi},
                 {"background_sigma_m_s", R.round_to(R.uniform(0.05, 0.3), 0.01)}};
  j["svp"] = {{"grid", {{"ranges_m", {{"start", 0}, {"stop", rmax}, {"step", dr / 2}}},
                        {"depths_m", depths}}},
              {"model", model},
              {"Lr_m", lr},
              {"Lz_m", R.round_to(R.uniform(3, 12), 0.5)},
              {"noise_variance_m2_s2", noise},
              {"unresolved_variance_m2_s2", R.round_to(R.uniform(0, 0.02), 0.005)}};
  j["auv"] = {{"speed_m_s", 1.54}, {"ctd_rate_hz", 1}, {"max_pitch_deg", std::round(pitch_deg * 1000) / 1000},
              {"depth_min_m", ub}, {"depth_max_m", lb}, {"seabed_clearance_m", clearance}, {"start_depth_m", ub}};
  j["graph"] = {{"stage_spacing_m", dr}, {"level_spacing_m", vr}};
  j["oa_grid"] = {{"range_step_m", dr / 8}, {"depth_step_m", std::max(1.0, std::min(vr / 4, thick / 4))}};
  j["acoustics"] = {{"frequency_hz", 100},
                    {"hydrophone_depth_m", std::round(std::min(50.0, 0.5 * z_top))},
                    {"tl_grid", {{"range_step_m", dr / 4}, {"depth_step_m", 10}}},
                    {"alpha", 0.1},
                    {"pe", {{"dr_m", 10}, {"dz_m", 0.5}, {"pade_terms", 6}, {"c0_m_s", 1500}}}};
  return j;
}

// Family points: "shelf" and "flat" (everything drawn), and graded families whose point fixes
// one difficulty knob (README of instances/suites lists them).
struct FamilyPoint {
  std::string name, what;
  Knobs knobs;
};
const std::vector<FamilyPoint>& family_points() {
  static const std::vector<FamilyPoint> pts = [] {
    std::vector<FamilyPoint> v;
    v.push_back({"shelf", "shelf break, thermocline deepening offshore, internal wave", {}});
    v.push_back({"flat", "flat bottom, level thermocline", {}});
    const double sizes[] = {3, 5, 7, 9.5, 12};
    for (int g = 0; g < 5; ++g) {
      Knobs k;
      k.log10_paths = sizes[g];
      v.push_back({"size-" + std::to_string(g + 1), fmt::format("graph of about 10^{:g} start-end paths (+-0.5 decade)", sizes[g]), k});
    }
    const double corr[] = {0.25, 0.5, 1, 2, 4};
    for (int g = 0; g < 5; ++g) {
      Knobs k;
      k.lr_over_dr = corr[g];
      v.push_back({"corr-" + std::to_string(g + 1), fmt::format("Lr = {:g} x stage spacing", corr[g]), k});
    }
    const double thick[] = {0.5, 1, 2, 4};
    for (int g = 0; g < 4; ++g) {
      Knobs k;
      k.thickness_over_vr = thick[g];
      v.push_back({"thermo-" + std::to_string(g + 1), fmt::format("thermocline thickness = {:g} x level spacing", thick[g]), k});
    }
    for (const char* b : {"flat", "shelf", "seamount"}) {
      Knobs k;
      k.bathymetry = b;
      v.push_back({std::string("bathy-") + b, std::string(b) + " bathymetry", k});
    }
    const double noise[] = {0.01, 0.04, 0.16, 0.64};
    for (int g = 0; g < 4; ++g) {
      Knobs k;
      k.noise = noise[g];
      v.push_back({"noise-" + std::to_string(g + 1), fmt::format("CTD noise variance {:g} (m/s)^2", noise[g]), k});
    }
    return v;
  }();
  return pts;
}

// Largest σ over the SVP grid of a parsed instance, m/s.
double sigma_peak(const Instance& inst) {
  return inst.svp.sigma_m_s.v.maxCoeff();
}

}  // namespace

std::vector<std::string> generator_families() {
  std::vector<std::string> v;
  for (const auto& p : family_points()) v.push_back(p.name);
  return v;
}

std::string generator_family_help(const std::string& family) {
  for (const auto& p : family_points())
    if (p.name == family) return p.what;
  return {};
}

std::string generate_instance(const std::string& family, std::uint64_t seed, int index) {
  const FamilyPoint* fp = nullptr;
  for (const auto& p : family_points())
    if (p.name == family) fp = &p;
  if (!fp) {
    std::string names;
    for (const auto& f : generator_families()) names += (names.empty() ? "" : ", ") + f;
    throw std::invalid_argument("unknown instance family '" + family + "'; known: " + names);
  }
  Rng R;
  std::seed_seq sq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                   static_cast<std::uint32_t>(index), 0x5eedu};
  R.g.seed(sq);
  for (int attempt = 0; attempt < 100; ++attempt) {
    const Rng before = R;
    double cap = 10;
    for (int refine = 0; refine < 6; ++refine) {
      R = before;  // the same draw with a finer SVP depth step
      ojson j = draw(family, fp->knobs, R, seed, index, cap);
      try {
        const Instance inst = parse_instance(j.dump(), "generated");
        const PathGraph g(inst);
        if (g.path_count() == BigCount(0) || g.stages() < 1) break;
        validate_instance(inst);  // the verdict of `validate` (protocol.hpp): else draw again
        // Resolution check: the σ peak the SVP grid catches vs a 0.25 m-step twin of the same draw.
        ojson fine = j;
        const double zmax = j["svp"]["grid"]["depths_m"].back().get<double>();
        fine["svp"]["grid"]["depths_m"] = {{"start", 0}, {"stop", zmax}, {"step", 0.25}};
        const double peak = sigma_peak(parse_instance(fine.dump(), "generated (0.25 m twin)"));
        const double caught = sigma_peak(inst) / peak;
        const auto& ax = j["svp"]["grid"]["depths_m"];
        double dz = 1e9;  // finest step of the axis (the thermocline band)
        for (size_t i = 1; i < ax.size(); ++i) dz = std::min(dz, ax[i].get<double>() - ax[i - 1].get<double>());
        if (caught < 0.9 && dz > 0.5) {
          cap = std::max(0.5, dz / 2);
          continue;
        }
        if (caught < 0.9) break;  // cannot resolve this draw: draw again
        j["description"] = j["description"].get<std::string>() +
                           fmt::format("; SVP depth step {:g} m in the thermocline band resolves it ({:g} m thick): the grid "
                                       "catches {:.0f} % of the sigma peak",
                                       dz, j["svp"]["model"]["thermocline_thickness_m"].get<double>(), 100 * caught);
        return "// Generated by `areabench generate " + family + " --seed " + std::to_string(seed) + "` (member " +
               std::to_string(index) + "; " + fp->what + "); format: instances/README.md\n" + j.dump(2) + "\n";
      } catch (const std::exception&) {
        break;  // an implausible draw: draw again (deterministically)
      }
    }
  }
  throw std::runtime_error("generator '" + family + "' found no valid instance in 100 draws");
}

std::vector<std::string> generate_instances(const std::string& family, int count, std::uint64_t seed,
                                            const std::string& out_dir,
                                            const std::function<void(int, const std::string&)>& written) {
  if (count < 1) throw std::invalid_argument("--count: expected a positive integer");
  ensure_folder(out_dir, "--out");  // created when missing; its parent must exist
  std::vector<std::string> out;
  auto path_of = [&](int i) {
    return (std::filesystem::path(out_dir) / fmt::format("{}-{}-{:03}.json", family, seed, i)).string();
  };
  for (int i = 0; i < count; ++i) check_output_path(path_of(i), "--out");  // refuse before writing any
  for (int i = 0; i < count; ++i) {
    const std::string path = path_of(i);
    const std::string text = generate_instance(family, seed, i);
    write_file_atomic(path, text, "--out");
    out.push_back(path);
    if (written) written(i, path);
  }
  return out;
}

}  // namespace areabench::runner
