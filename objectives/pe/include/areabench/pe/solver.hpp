// Split-step Padé PE march (RAM 1.5 semantics, double precision).
//
// Normalisation: the solver marches the envelope u; the reduced pressure psi = f3·u (f3 =
// sqrt(cw/c0) in water, sqrt(rhob·cb/c0) in the seabed) gives the complex pressure
//   p(r, z) = psi(z)·exp(i·k0·r) / sqrt(r),
// scaled so that |p| = 1 at 1 m from the source; TL = -20·log10|p| = -20·log10|psi| + 10·log10 r,
// which is RAM's tl.line / tl.grid value. Intensity I = |p|² = |psi|²/r.
//
// March: start() runs Collins' self-starter and leaves the field at r = dr (step_index() == 1);
// each step() advances by dr. Before the step from r to r+dr the seabed index is taken from the
// bathymetry at r + dr/2, RAM profile sets with range <= r are loaded, the stability
// constraints are dropped once r >= rs, and a 2-D water field is evaluated at r + dr/2. The march
// ends at the first r_k = k·dr >= rmax (n_steps() outputs, RAM's loop).
//
// Thread safety: a Solver is not shared between threads; distinct Solver objects are fully
// independent (no global state). step() does not allocate; run(request, out) does not allocate
// after its first call when the request keeps its sizes and out is reused (the receivers' range
// windows are recomputed only when the receiver ranges or α change): the Monte-Carlo loops run
// thousands of PE solves on one solver (issue 13).
#pragma once

#include <Eigen/Core>
#include <complex>
#include <span>
#include <vector>

#include "areabench/pe/input.hpp"
#include "areabench/pe/pade.hpp"
#include "areabench/pe/range_average.hpp"
#include "areabench/pe/tridiag.hpp"

namespace areabench::pe {

// Derived grid quantities (RAM names).
struct GridInfo {
  int nz = 0;  // RAM nz: grid points 1..nz+2
  int n = 0;   // nz + 2
  double dz_m = 0.0;
  double dr_m = 0.0;
  double omega = 0.0;                                   // rad/s
  double k0 = 0.0;                                      // omega / c0, 1/m
  int n_steps = 0;                                      // number of march ranges r_k = k·dr, k = 1..n_steps
  int nzplt = 0;                                        // RAM tl.grid: points I = ndz, 2·ndz, ..., <= nzplt
  double depth(int i) const { return (i - 1) * dz_m; }  // depth of 1-based point i, m
};

// Linear interpolation in depth between grid points i and i+1 (RAM's receiver rule on psi).
struct DepthSampler {
  int i = 2;
  double w = 0.0;  // weight of point i+1
};

struct OutputRequest {
  bool ram_line = true;         // TL at Config::receiver_depth_m at every march range (tl.line)
  bool line_every_ndr = false;  // tl.line only at every ndr-th march range (RAM 1.5 writes all)
  bool ram_grid = false;        // RAM tl.grid: every ndr-th range, points I = ndz, 2ndz, .. <= nzplt
  // Receiver grid for tl_db / tlr_db. Ranges in [dr, n_steps·dr]; depths inside the grid.
  std::vector<double> receiver_ranges_m;
  std::vector<double> receiver_depths_m;
  // Eq. 5.22 fractional bandwidth α (thesis uses 0.1); 0 disables tlr_db.
  double range_average_alpha = 0.0;
  double range_average_nsigma = 3.0;  // window truncated at |r - r0| <= nsigma·α·r0
  // Ranges at which to keep psi on the whole grid; each is snapped to the nearest march range.
  std::vector<double> field_ranges_m;
};

struct FieldSnapshot {
  double range_m = 0.0;
  std::vector<cplx> psi;  // psi[i] at depth i·dz, i = 0..n-1 (0-based here)
};

struct Result {
  // tl.line: r_k = k·dr (m), TL (dB re 1 m) at receiver_depth_m.
  std::vector<double> line_range_m, line_tl_db;
  // tl.grid: grid_tl_db(d, r) at depth grid_depth_m[d], range grid_range_m[r].
  std::vector<double> grid_range_m, grid_depth_m;
  Eigen::MatrixXd grid_tl_db;
  // Receiver grid: tl_db(d, r), tlr_db(d, r) at receiver_depths_m[d], receiver_ranges_m[r].
  Eigen::MatrixXd tl_db, tlr_db;
  std::vector<FieldSnapshot> fields;
};

class Solver {
 public:
  // Validates (std::invalid_argument naming the field) and allocates everything.
  explicit Solver(Problem problem);

  const Problem& problem() const { return problem_; }
  const GridInfo& grid() const { return grid_; }

  // New values for a SoundSpeedGrid water field of the same shape (Monte-Carlo loops);
  // throws std::invalid_argument if the field is not a grid, the size differs or a value is
  // not finite and positive. Takes effect at the next start().
  void set_water_grid_values(std::span<const double> c_mps);
  // Replaces the water field (validated like the constructor). Takes effect at the next start().
  void set_water_field(WaterField field);

  // Self-starter: field at r = dr.
  void start();
  // One range step r -> r + dr. Requires start().
  void step();
  int step_index() const { return step_; }
  double range() const { return step_ * grid_.dr_m; }
  bool done() const { return step_ >= grid_.n_steps; }

  // Sampler for depth z (0 <= z < (n-1)·dz; throws std::invalid_argument otherwise).
  DepthSampler sampler(double z_m) const;
  cplx psi(const DepthSampler& s) const { return (1.0 - s.w) * pc_.f3[s.i] * u_[s.i] + s.w * pc_.f3[s.i + 1] * u_[s.i + 1]; }
  // psi at grid point i (1-based).
  cplx psi(int i) const { return pc_.f3[i] * u_[i]; }
  // |p|² at the current range.
  double intensity(const DepthSampler& s) const;

  // Full run. The second form reuses out's storage.
  Result run(const OutputRequest& request);
  void run(const OutputRequest& request, Result& out);

  // Building blocks, for tangent-linear code. All 1-based arrays of size n+1.
  const std::vector<cplx>& envelope() const { return u_; }
  const PointCoefficients& point_coefficients() const { return pc_; }
  const StageMatrices& stage_matrices() const { return mats_; }
  const std::vector<double>& water_speed() const { return cw_; }  // cw at each point, m/s
  int interface_index() const { return iz_; }
  // Hook called inside start()/step() after every Padé stage, with the stage index, the
  // stage matrices and the envelope before and after (for tangent-linear marching). phase:
  // 0 = starter (1-X)^{-1} divisions, 1 = starter operator, 2 = propagation step.
  struct StageObserver {
    virtual ~StageObserver() = default;
    virtual void on_source(const std::vector<cplx>& u0) = 0;
    virtual void on_stage(int phase, int j, const StageMatrices& m, const cplx* u_in, const cplx* u_out) = 0;
  };
  void set_observer(StageObserver* obs) { observer_ = obs; }
  // Portable factorisation kernels instead of the AVX2 ones (tridiag.hpp: bit-identical; for
  // tests and A/B timings).
  void set_portable(bool portable) {
    mats_.set_portable(portable);
    starter_.set_portable(portable);
  }

 private:
  void load_profiles(std::size_t set);
  void eval_water(double r);
  void update_points(int a, int b);
  void rebuild(int a, int b);
  void march_stages(int phase, const StageMatrices& m);

  Problem problem_;
  GridInfo grid_;
  double eta_ = 0.0;
  std::vector<double> cw_, cb_, rhob_, attn_, alpw_, ksqw_, alpb_;
  std::vector<cplx> ksqb_;
  std::vector<int> wz_idx_;  // SoundSpeedGrid depth bracket per point
  std::vector<double> wz_w_;
  PointCoefficients pc_;
  PadeCoefficients pade_;
  // The coefficient sets start()/step() switch between, computed once (they depend on the
  // config only): starter division, self-starter, propagator with ns and with ns = 0.
  PadeCoefficients pade_division_, pade_self_, pade_prop_, pade_prop0_;
  StageMatrices mats_, starter_;
  std::vector<cplx> u_, v_, u_prev_;
  std::vector<BathymetryPoint> bathy_;  // with RAM's sentinel at 2·rmax
  int iz_ = 0, ns_ = 0, step_ = 0;
  std::size_t ib_ = 0;
  std::size_t next_set_ = 1;
  double rs_ = 0.0;
  bool has_field_ = false;
  StageObserver* observer_ = nullptr;
  // run() scratch, kept between runs: receiver samplers, the range windows of the last request
  // (valid when win_ranges_ / win_alpha_ / win_nsigma_ match it), intensity history nd x ns.
  std::vector<DepthSampler> run_rd_;
  std::vector<RangeWindow> win_tl_, win_tlr_;
  std::vector<double> win_ranges_;
  double win_alpha_ = -1.0, win_nsigma_ = -1.0;
  std::vector<int> run_snap_k_, run_gpts_;
  std::vector<double> run_ihist_;
};

}  // namespace areabench::pe
