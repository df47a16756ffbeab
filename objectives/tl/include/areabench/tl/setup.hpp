#pragma once
// Instance -> PE set-up adapter (thesis Ch. 5.3.2): the acoustic section of an areabench instance
// as an areabench::pe::Problem, and the TL grid on which TL / TLr and A = ∂TLr/∂c live.
//
// Choices (documented in objectives/tl/README.md):
// - Source: the hydrophone, at r = 0 and acoustics.hydrophone_depth_m (reciprocity, Ch. 5.3.2).
// - Water: a pe::SoundSpeedGrid on the SVP grid itself (bilinear between SVP nodes; the PE clamps
//   outside it, so the field is constant below the SVP grid's last depth and beyond its ranges).
//   The values are the principal estimate c̄ at every SVP node, including nodes below the seabed
//   (they shape the field between the last water node and the seabed and are never perturbed).
// - Seabed: the instance's sediment profiles (depth below the seabed) become one RAM profile set
//   per range where the seabed depth has moved by >= max(dz, 1 m) since the last set (checked
//   every max(dr, 50 m)); each set holds c, ρ and attenuation against absolute depth.
// - Computational depth zmax = pe.max_depth_m, or 2 x the deepest seabed when 0.
// - Absorbing layer (RAM style, an attenuation ramp in the sediment): thickness
//   L = pe.absorbing_layer_m, or 2/3 of (zmax - deepest seabed) when 0; the attenuation rises
//   linearly from the sediment value at zmax - L to 10 dB/λ at zmax - L/3 and stays there.
// - TL grid: ranges r_k = r_min + k·Δr_TL <= max range (r_min = tl_min_range_m, or Δr_TL when 0),
//   depths z_j = (j+1)·Δz_TL <= tl_max_depth_m (or the deepest seabed when 0). Only points in the
//   water at their range (z <= zb(r)) are TL points. Weight W_TL: "uniform" 1, "cell_area" the
//   water area (m²) of the cell between midpoints (first range cell from r - Δr/2, last to the
//   max range; first depth cell from the surface, each clipped at the seabed).
#include <Eigen/Core>
#include <vector>

#include "areabench/instance.hpp"
#include "areabench/pe/input.hpp"
#include "areabench/pe/solver.hpp"

namespace areabench::tl {

struct TlGrid {
  std::vector<double> ranges_m, depths_m;  // the receiver rectangle
  // TL points (in the water), ordered by range then depth: rectangle indices and weights.
  std::vector<int> range_index, depth_index;
  Eigen::VectorXd weights;  // W_TL diagonal, m² ("cell_area") or 1 ("uniform")
  std::string weight_unit;  // "m^2" or ""
  int size() const { return static_cast<int>(range_index.size()); }
  double range(int q) const { return ranges_m[range_index[q]]; }
  double depth(int q) const { return depths_m[depth_index[q]]; }
  // Index of TL point q in pe::Result::tl_db / tlr_db column-major order (depth + nd·range).
  int rect_index(int q) const { return depth_index[q] + static_cast<int>(depths_m.size()) * range_index[q]; }
};

struct PeSetup {
  pe::Problem problem;       // water field: SoundSpeedGrid on the SVP grid, values c̄
  pe::OutputRequest request; // TL grid receivers, α = acoustics.alpha, no tl.line
  TlGrid grid;
  double zmax_m = 0, absorbing_layer_m = 0;  // as chosen (see above)
  // Canonical text of everything the PE result depends on (for cache keys).
  std::string describe() const;
};

// Throws InputError (file, "acoustics...", expectation) when the set-up cannot work: no TL point,
// a PE input the solver rejects (its message is passed on), a layer thicker than the sediment.
PeSetup make_pe_setup(const Instance& inst);

// Whether the instance file has an "acoustics" block (Instance always carries defaults).
bool has_acoustics(const Instance& inst);

// make_pe_setup's checks alone, for an instance with an acoustic set-up (nothing otherwise):
// the TL objectives' ObjectiveInfo::check, run by validate_instance.
void check_pe_setup(const Instance& inst);

// TL and TLr (dB) at the TL points for one PE solve.
struct TlField {
  Eigen::VectorXd tl_db, tlr_db;
};
// Extracts the TL points from a full-rectangle PE result.
TlField tl_points(const TlGrid& g, const pe::Result& r);
// The same into out's storage (no allocation once out has the size).
void tl_points(const TlGrid& g, const pe::Result& r, TlField& out);

// Solves with the given SVP-grid water values (row-major ir * nz_svp + iz, m/s) on a reusable
// solver (built from setup.problem). Not thread-safe per solver.
TlField solve_tl(pe::Solver& solver, const PeSetup& setup, const std::vector<double>& c_grid, pe::Result& scratch);
// The same into out (the Monte-Carlo hot loop: no allocation after the first run on a solver).
void solve_tl(pe::Solver& solver, const PeSetup& setup, const std::vector<double>& c_grid, pe::Result& scratch,
              TlField& out);

}  // namespace areabench::tl
