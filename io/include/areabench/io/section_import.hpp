#pragma once
// A vertical section cut out of gridded NetCDF fields, written as an areabench instance
// (`areabench import netcdf`, documented in io/README.md and instances/README.md).
//
// Along the great circle from `from` towards `to`: section length = the largest whole number of
// stages (stage_spacing_m) that fits in the great-circle distance. Fields are interpolated
// bilinearly in (lon, lat) at every SVP range (masked cells left out, weights renormalised),
// then linearly in depth to the SVP depths. SVP nodes without data (coarse land mask, below the
// deepest valid level) take the deepest valid value above them, or, for a column without any
// data, the nearest column with data; their count is kept in provenance.points.
// Prior σ: the sample standard deviation (N - 1) of c over the members of the spread fields
// (or of the mean fields when they have several members and no time index is selected), else
// the displacement model σ = sqrt(σ0² + (ξ ∂c̄/∂z)²) (instances/README.md); then σ >= floor.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "areabench/io/geo.hpp"
#include "areabench/io/sound_speed.hpp"

namespace areabench::io {

struct FieldSource {
  std::string file, variable;
  bool given() const { return !file.empty(); }
};

struct ImportOptions {
  FieldSource temperature, salinity, sound_speed, bathymetry;          // mean fields
  FieldSource spread_temperature, spread_salinity, spread_sound_speed;  // members for σ
  std::optional<int> time_index;  // member of the mean fields (all members averaged when empty)
  LatLon from, to;
  double stage_spacing_m = 1000;   // Δr between waypoints
  double svp_range_step_m = 1000;  // --dr: SVP grid range spacing
  double bathymetry_step_m = 250;  // bathymetry samples along the section
  std::vector<double> levels_m;    // SVP depths; empty: 0, 5, ... to the deepest seabed (<= 100 levels)
  SoundSpeedFormula formula = SoundSpeedFormula::Unesco;
  PressureFormula pressure = PressureFormula::LeroyParthiot;
  double sigma_floor_m_s = 0.1;    // σ >= floor everywhere
  double displacement_rms_m = 0.8; // ξ of the parametric σ (mean only)
  double background_sigma_m_s = 0.1;  // σ0 of the parametric σ
  double Lr_m = 1000, Lz_m = 5;    // thesis MB06 values (Ch. 9.3)
  double noise_variance = 0.04, unresolved_variance = 0.0;
  double depth_min_m = 5;
  std::optional<double> depth_max_m;  // empty: deepest level keeping the clearance over the shallowest seabed
  double level_spacing_m = 10, max_pitch_deg = 10, seabed_clearance_m = 5, speed_m_s = 1.54;
  double oa_range_step_m = 125, oa_depth_step_m = 2.5;
  bool acoustics = true;
  double frequency_hz = 100;
  std::optional<double> hydrophone_depth_m;  // empty: min(50 m, half the depth at r = 0)
  // Bathymetry samples shallower than this are lowered to it (empty: none; recorded in
  // provenance.min_seabed). A deliberate change of the data, for a section that must cross a
  // shoal the AUV cannot fly over.
  std::optional<double> min_seabed_m;
  std::string name, description, command;
  bool with_date = true;  // provenance.date (UTC now)
};

struct ImportResult {
  nlohmann::ordered_json instance;
  double distance_m = 0, section_m = 0, bearing_deg = 0;
  long long water_points = 0, filled_points = 0, members = 1;
};

// Throws InputError naming the file, the variable and the expectation (data), and
// std::invalid_argument naming the option (options; every numeric option is range-checked and
// every size of the section is estimated from the options before a file is read; then the
// instance parser checks the section without its fields before they are read).
ImportResult import_section(const ImportOptions& o);

// Instance JSON text: objects indented, numeric arrays (and rows of 2-D arrays) on one line.
std::string format_instance(const nlohmann::ordered_json& j);

}  // namespace areabench::io
