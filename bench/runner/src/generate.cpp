#include "areabench/runner/generate.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <stdexcept>

#include "areabench/graph.hpp"
#include "areabench/instance.hpp"

namespace areabench::runner {

using ojson = nlohmann::ordered_json;

namespace {

struct Rng {
  std::mt19937_64 g;
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(g); }
  int integer(int a, int b) { return std::uniform_int_distribution<int>(a, b)(g); }
  double round_to(double v, double q) { return std::round(v / q) * q; }
};

// One draw of the family's parameters. Ranges are those of shelf and coastal sections like the
// thesis's MB06 (Ch. 9): thermoclines 10-35 m/s strong at 15-60 m, shelves 70-200 m.
ojson draw(const std::string& family, Rng& R, std::uint64_t seed, int index) {
  const bool shelf = family == "shelf";
  const int N = R.integer(4, 10);                            // stages
  const double dr = shelf ? R.round_to(R.uniform(500, 1500), 250) : R.round_to(R.uniform(250, 1000), 250);
  const double rmax = N * dr;
  const double z_shelf = R.round_to(R.uniform(70, 200), 1);  // seabed at r = 0, m
  const double z_deep = shelf ? z_shelf + R.round_to(R.uniform(30, 400), 1) : z_shelf;
  const double clearance = 5, ub = 5;
  int levels = R.integer(4, 10);
  double vr = R.round_to(R.uniform(5, 12), 0.5);
  // LB + clearance must stay above the shallowest seabed (the shelf).
  while (ub + (levels - 1) * vr + clearance > z_shelf - 2 && vr > 2) vr = std::max(2.0, vr - 0.5);
  while (ub + (levels - 1) * vr + clearance > z_shelf - 2 && levels > 2) --levels;
  const double lb = ub + (levels - 1) * vr;
  const int per_stage = R.integer(1, std::max(1, levels - 1));  // levels the AUV may change per stage
  const double pitch_deg = std::atan((per_stage + 0.4) * vr / dr) * 180 / M_PI;

  const double zt0 = R.round_to(R.uniform(15, std::max(16.0, std::min(60.0, 0.45 * z_shelf))), 0.5);
  const double zt1 = zt0 + (shelf ? R.round_to(R.uniform(0, 20), 0.5) : 0.0);
  const double thick = R.round_to(R.uniform(6, 25), 0.5);
  const double drop = R.round_to(R.uniform(10, 35), 0.5);
  const double zmax_svp = std::ceil((z_deep + 5) / 5) * 5;
  const double dz_svp = zmax_svp > 300 ? 10 : 5;

  ojson j;
  j["$schema"] = "instance.schema.json";
  j["name"] = family + "-" + std::to_string(seed) + "-" + std::to_string(index);
  char desc[256];
  std::snprintf(desc, sizeof desc, "generated %s section: %.0f km, seabed %.0f-%.0f m, thermocline %.0f m / %.0f m/s, %d stages x %d levels",
                family.c_str(), rmax / 1000, z_shelf, z_deep, zt0, drop, N, levels);
  j["description"] = desc;
  ojson section;
  section["max_range_m"] = rmax;
  if (shelf) {
    section["bathymetry_m"] = {{"shelf_break", {{"shelf_depth_m", z_shelf}, {"deep_depth_m", z_deep},
                                                {"break_range_m", R.round_to(R.uniform(0.4, 0.9) * rmax, 100)},
                                                {"width_m", R.round_to(R.uniform(0.1, 0.4) * rmax, 100)}}}};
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
                 {"internal_wave", {{"amplitude_m", R.round_to(R.uniform(0, 5), 0.1)},
                                    {"wavelength_m", R.round_to(R.uniform(2000, 8000), 100)},
                                    {"phase_deg", R.round_to(R.uniform(0, 360), 1)}}},
                 {"displacement_rms_m", R.round_to(R.uniform(0.5, 2.5), 0.05)},
                 {"background_sigma_m_s", R.round_to(R.uniform(0.05, 0.3), 0.01)}};
  j["svp"] = {{"grid", {{"ranges_m", {{"start", 0}, {"stop", rmax}, {"step", dr / 2}}},
                        {"depths_m", {{"start", 0}, {"stop", zmax_svp}, {"step", dz_svp}}}}},
              {"model", model},
              {"Lr_m", R.round_to(R.uniform(300, 2000), 50)},
              {"Lz_m", R.round_to(R.uniform(3, 12), 0.5)},
              {"noise_variance_m2_s2", 0.04},
              {"unresolved_variance_m2_s2", R.round_to(R.uniform(0, 0.02), 0.005)}};
  j["auv"] = {{"speed_m_s", 1.54}, {"ctd_rate_hz", 1}, {"max_pitch_deg", std::round(pitch_deg * 1000) / 1000},
              {"depth_min_m", ub}, {"depth_max_m", lb}, {"seabed_clearance_m", clearance}, {"start_depth_m", ub}};
  j["graph"] = {{"stage_spacing_m", dr}, {"level_spacing_m", vr}};
  j["oa_grid"] = {{"range_step_m", dr / 8}, {"depth_step_m", std::max(1.0, vr / 4)}};
  j["acoustics"] = {{"frequency_hz", 100},
                    {"hydrophone_depth_m", std::round(std::min(50.0, 0.5 * z_shelf))},
                    {"tl_grid", {{"range_step_m", dr / 4}, {"depth_step_m", 10}}},
                    {"alpha", 0.1},
                    {"pe", {{"dr_m", 10}, {"dz_m", 0.5}, {"pade_terms", 6}, {"c0_m_s", 1500}}}};
  return j;
}

}  // namespace

std::vector<std::string> generator_families() { return {"shelf", "flat"}; }

std::string generate_instance(const std::string& family, std::uint64_t seed, int index) {
  bool known = false;
  for (const auto& f : generator_families()) known |= f == family;
  if (!known) throw std::invalid_argument("unknown instance family '" + family + "'; known: shelf, flat");
  Rng R;
  std::seed_seq sq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                   static_cast<std::uint32_t>(index), 0x5eedu};
  R.g.seed(sq);
  for (int attempt = 0; attempt < 100; ++attempt) {
    const ojson j = draw(family, R, seed, index);
    const std::string text = "// Generated by `areabench generate " + family + " --seed " + std::to_string(seed) +
                             "` (member " + std::to_string(index) + "); format: instances/README.md\n" + j.dump(2) + "\n";
    try {
      const Instance inst = parse_instance(text, "generated");
      const PathGraph g(inst);
      if (g.path_count() == BigCount(0) || g.stages() < 1) continue;
      return text;
    } catch (const std::exception&) {
      continue;  // an implausible draw: draw again (deterministically)
    }
  }
  throw std::runtime_error("generator '" + family + "' found no valid instance in 100 draws");
}

std::vector<std::string> generate_instances(const std::string& family, int count, std::uint64_t seed,
                                            const std::string& out_dir) {
  if (count < 1) throw std::invalid_argument("--count: expected a positive integer");
  std::filesystem::create_directories(out_dir);
  std::vector<std::string> out;
  for (int i = 0; i < count; ++i) {
    char name[128];
    std::snprintf(name, sizeof name, "%s-%llu-%03d.json", family.c_str(), static_cast<unsigned long long>(seed), i);
    const std::string path = (std::filesystem::path(out_dir) / name).string();
    const std::string text = generate_instance(family, seed, i);
    std::ofstream f(path);
    if (!(f << text)) throw std::runtime_error("cannot write '" + path + "'");
    out.push_back(path);
  }
  return out;
}

}  // namespace areabench::runner
