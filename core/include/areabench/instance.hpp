#pragma once
// An areabench instance: one vertical section, its SVP prior, the AUV, the path graph, the OA
// grid and the acoustic set-up. The file format is documented in instances/README.md and
// instances/instance.schema.json; load_instance() is the only parser.
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "areabench/grid.hpp"

namespace areabench {

struct Section {
  double max_range_m = 0;  // AUV path and acoustic section run from r = 0 to here
  Curve bathymetry_m;      // seabed depth zb(r), metres
  // Fluid seabed, each a profile against depth BELOW THE SEABED (m), as RAM takes them.
  Curve sediment_sound_speed_m_s;
  Curve sediment_density_g_cm3;
  Curve sediment_attenuation_db_per_lambda;
  double seabed_depth(double r) const { return bathymetry_m.at(r); }
};

// SVP prior (thesis Ch. 5.3.1): c = c̄ + C1 (+ C2 in the noise), C1 ~ N(0, (σσᵀ)∘ρ), Eq. 5.16.
struct SvpPrior {
  Field2D mean_m_s;                  // principal estimate c̄ on the SVP grid
  Field2D sigma_m_s;                 // error standard deviation of C1 on the same grid
  double Lr_m = 1000;                // horizontal correlation length of C1
  double Lz_m = 5;                   // vertical correlation length of C1
  double noise_variance = 0.04;      // Rω, (m/s)²: CTD noise + C2 per raw sample (Eq. 5.5, 5.15)
  double unresolved_variance = 0.0;  // Λc2, (m/s)², added back to the posterior (Eq. 5.9)
  std::string model;                 // "thermocline" (parametric), "arrays" or "csv": provenance only
};

struct Auv {
  double speed_m_s = 1.54;
  double ctd_rate_hz = 1.0;
  double max_pitch_deg = 15.0;
  double depth_min_m = 5;                                              // UB
  double depth_max_m = 80;                                             // LB
  double seabed_clearance_m = 5;                                       // the path keeps at least this far above the seabed
  double start_depth_m = 5;                                            // z0
  double sample_spacing_m() const { return speed_m_s / ctd_rate_hz; }  // v·dt along the path
};

struct GraphSpec {
  double stage_spacing_m = 1000;  // Δr between waypoints
  double level_spacing_m = 10;    // VR between depth levels UB + j·VR <= LB
};

struct OaGridSpec {
  double range_step_m = 125;
  double depth_step_m = 2.34;
};

struct PeSettings {  // RAM's knobs; see objectives/pe
  double dr_m = 10, dz_m = 0.5;
  int pade_terms = 6, stability_constraints = 1;
  double stability_range_m = 0;
  double c0_m_s = 1500;
  double max_depth_m = 0;        // computational depth incl. sediment; 0: 2 x deepest seabed
  double absorbing_layer_m = 0;  // 0: RAM's default (about a third of the grid below the seabed)
};

struct Acoustics {
  double frequency_hz = 100;
  double hydrophone_depth_m = 50;  // source by reciprocity (Ch. 5.3.2), at r = 0
  double tl_range_step_m = 192, tl_depth_step_m = 15;
  double tl_min_range_m = 0;             // 0: one step
  double tl_max_depth_m = 0;             // 0: deepest seabed
  double alpha = 0.1;                    // fractional range-average window of TLr, Eq. 5.22
  std::string tl_weights = "cell_area";  // "cell_area" (m²) or "uniform"
  PeSettings pe;
};

// Search space and Monte-Carlo defaults of the yoyo_params problem (thesis Ch. 6.3, 7.2, 9.4): the
// optional "yoyo" block of the instance file; the defaults below work on every bundled instance.
struct YoyoSpec {
  bool given = false;                               // the file has a "yoyo" block
  int p_min = 2, p_max = 100;                       // p: samples in the least-squares |dc/dz| window (integer >= 2)
  double gamma_min_per_s = 0, gamma_max_per_s = 3;  // threshold gamma on |dc/dz|, s^-1
  // Exhaustive grid (thesis: about 4 promising p x 4 promising gamma), increasing, inside the bounds.
  std::vector<int> grid_p = {10, 20, 30, 40};
  std::vector<double> grid_gamma_per_s = {0.1, 0.5, 0.9, 1.3};
  int empirical_p = 20;  // the thesis's empirically chosen pair (Fig. 9-18/9-19)
  double empirical_gamma_per_s = 0.5;
  int truths = 20;              // truths T of the expectation in f(p, gamma) (Eq. 6.10)
  int realizations = 20;        // posterior realizations R per truth (Monte-Carlo evaluator)
  unsigned long long seed = 1;  // truths and noise (common random numbers across (p, gamma))
};

struct BestKnown {
  std::string objective;       // objective name, e.g. "svp_variance"
  double value = 0;            // in that objective's unit
  std::vector<double> path_m;  // the path that reached it, if known
  std::string solver;
};

// Optional "geo" block: where the section lies on the Earth. Range r runs from the origin along
// the great circle with initial bearing `bearing_deg` (degrees clockwise from true north) on a
// sphere of radius kEarthRadiusM (io/include/areabench/io/geo.hpp).
struct GeoReference {
  bool present = false;
  double origin_lat_deg = 0, origin_lon_deg = 0;  // r = 0; latitude in [-90, 90], longitude in [-180, 360]
  double bearing_deg = 90;                        // in [0, 360)
};

// Optional "provenance" block: how an imported instance was made (areabench import netcdf).
struct ProvenanceSource {
  std::string role;  // "temperature", "salinity", "sound_speed", "bathymetry", "spread_temperature", ...
  std::string file, variable;
  int member_index = -1;  // selected time/ensemble index, -1 when every member was used (or none)
};
struct Provenance {
  bool present = false;
  std::string tool, command, date, formula, pressure, sigma, notes;
  std::vector<ProvenanceSource> sources;
  std::vector<std::pair<std::string, long long>> points;  // named counts (samples, filled points, ...)
};

// Optional `routing` block (adaptive_routing problem, thesis Ch. 7.4, Fig. 7-15): the candidate
// tree (base path and branches) and, optionally, two-regime truths. instances/README.md.
struct RoutingBranch {
  int stage = 1;                 // leaves the base path after waypoint `stage` (1..N-1)
  std::vector<double> depths_m;  // z_{stage+1}, ... of the branch; then it rejoins the base path
};
struct RoutingSpec {
  std::vector<double> base_path_m;      // z0..zN; empty: the solver's look-back path
  std::vector<RoutingBranch> branches;  // explicit branches; empty: generated from the fields below
  std::vector<int> decision_stages;     // generated branches leave the base at these waypoints (empty: solver default)
  std::vector<int> offset_levels;       // ... this many graph levels off the base (empty: solver default)
  int length_stages = 0;                // ... for this many segments before rejoining (0: solver default)
  // Truths whose principal estimate is displaced vertically by one of these shifts (m, positive
  // down), each with equal probability: c_true(r, z) = c̄(r, z - shift) + c1(r, z). Empty: c̄ + c1.
  std::vector<double> regime_shift_m;
};

struct Instance;

// Optional "fleet" file (issue 24, the thesis's future work 4): an area of parallel vertical
// sections, each a single-section instance on a line at cross-range y_m (all ranges from one
// baseline r = 0), and K vehicles, each planning one path on its section. The prior of C1 is
// Eq. 5.16 times exp(-(dy/Ly)^2/2) across sections (problems/fleet/README.md).
struct FleetSection {
  double y_m = 0;      // cross-range of the section's line, m
  std::string source;  // the section's file as resolved ("" when given inline)
  // The section as a single-section instance, its auv.depth_max_m raised to the deepest vehicle
  // on it (the OA grid must hold every vehicle's data).
  std::shared_ptr<const Instance> instance;
};
struct FleetVehicle {
  std::string name;  // "v<i>" unless given
  int section = 0;   // index into FleetSpec::sections
  // The section as this vehicle sees it: its auv block (the section's, overridden field by field),
  // max_range_m cut to the stages it can fly within its mission time.
  std::shared_ptr<const Instance> plan;
  double mission_time_s = std::numeric_limits<double>::infinity();  // in force (own, else shared); inf: none
};
struct FleetSpec {
  double Ly_m = 0;                                                  // cross-section correlation length of C1, m (> 0)
  double mission_time_s = std::numeric_limits<double>::infinity();  // shared limit; inf: none
  std::vector<FleetSection> sections;
  std::vector<FleetVehicle> vehicles;
};

struct Instance {
  std::string name, description;
  std::string file;          // where it was loaded from ("" if built in code)
  std::string content_hash;  // hex FNV-1a 64 of the canonical JSON (comments and whitespace removed)
  // Canonical JSON, stored in the results database and read back by parse_instance() only: no
  // other layer parses it (a block a problem needs, e.g. "yoyo" or "routing", is parsed here
  // into a field of Instance).
  std::string raw_json;
  Section section;
  SvpPrior svp;
  Auv auv;
  GraphSpec graph;
  OaGridSpec oa;
  std::string svp_weights = "cell_area";  // "cell_area" (m²) or "uniform"
  Acoustics acoustics;
  // false when the file has no "acoustics" block (then `acoustics` holds only the defaults and
  // no TL objective applies); an Instance built in code counts its defaults as a set-up.
  bool has_acoustics = true;
  std::vector<BestKnown> best_known;
  YoyoSpec yoyo;
  GeoReference geo;
  Provenance provenance;
  std::optional<RoutingSpec> routing;  // the `routing` block when present
  // A fleet file: the area and its vehicles (then the fields above are those of section 0, and
  // no single-section problem or objective applies); null for a single-section instance.
  std::shared_ptr<const FleetSpec> fleet;

  int stages() const;  // N = max_range / Δr
  const BestKnown* best_for(const std::string& objective) const;
};

// Size figures of the acoustic set-up for work estimates (doubles, never overflowing; computed
// as the parser's limits are): operations of one PE march (range steps x depth points x Pade
// terms) and an upper bound of the TL points (TL ranges x TL depths).
double pe_march_ops(const Instance& inst);
double tl_point_bound(const Instance& inst);

// Parses and validates. Throws InputError (file, field path, expectation) on any problem.
Instance load_instance(const std::string& path);
Instance parse_instance(const std::string& text, const std::string& file_label);

// For globs such as `instances/*.json`: false for a file that is plainly not an instance (a JSON
// Schema "*.schema.json", or a JSON object with none of "section", "svp", "auv"), so that callers
// skip it with a note; true otherwise (a broken instance is then reported by load_instance).
bool looks_like_instance(const std::string& path);

}  // namespace areabench
