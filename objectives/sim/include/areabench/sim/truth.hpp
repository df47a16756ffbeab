#pragma once
// "True" oceans for simulation (issue 9): c = c̄ + c1 (+ c2 and CTD noise in the measurement).
//
// c1 ~ N(0, (σσᵀ)∘ρ) with the separable correlation of Eq. 5.16, drawn on a fine rectangular
// "truth grid" by Kronecker factors as tl::PriorSampler does (X = F_r Z F_zᵀ; F = the 1-D
// correlation's eigenvectors times √λ, eigenvalues below 1e-12·λ_max dropped, which has the law of
// the symmetric square root and needs k << n normals per axis on a fine grid; never a dense
// Cholesky of the full grid), c1 = σ·X at the nodes (σ
// bilinear from the instance's SVP grid, as oa::OaModel::node_sigma). Between nodes c = c̄ + c1 is
// bilinear. c2 and the CTD noise are white and together have variance Rω per raw sample
// (instance svp.noise_variance, Eq. 5.5, 5.15): noise_at() returns that sum.
//
// Truth grid rule (TruthOptions max_dr_m / max_dz_m = 0): the sorted union of the SVP axes and the
// OA grid axes, every interval split evenly so that Δr <= min(Lr/8, OA Δr) and
// Δz <= min(Lz/8, OA Δz). At h = L/8 the bilinear interpolation error of a Gaussian-correlated
// field has sd <= 0.34 % of σ (midpoint: 1 - 2ρ(h/2) + (1+ρ(h))/2 = 1.1e-5), and a 1-s CTD
// sample moves v·dt·sin(pitch) <= v·dt vertically, so a controller's least-squares gradient over
// p >= 2 samples sees a field whose gradient is resolved to about h/L. SVP points and OA nodes are
// truth-grid nodes, so at_svp_points() and values at OA nodes are exact (no interpolation), and
// c̄ (bilinear on the SVP grid) is reproduced exactly between nodes. Ranges 0..max range, depths
// 0..max(deepest SVP depth, deepest OA node); outside, constant extrapolation.
//
// Common random numbers: truth t is drawn from a stream seeded by (seed, t) only, and the noise
// of a sample by (seed, t, its position rounded to 1 mm), so every candidate scored on truth t
// sees the same ocean and the same noise at the same sample position.
// Lifetime: a TruthSet keeps a reference to the model (and through it the instance); a
// TruthField is self-contained (shares the immutable grid).
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "areabench/oa/oa.hpp"

namespace areabench::sim {

struct TruthOptions {
  std::uint64_t seed = 1;
  double max_dr_m = 0;  // truth-grid spacing caps, metres; 0: the rule above
  double max_dz_m = 0;
  // Truths kept in memory by shared_truth() (FIFO beyond this): r.size()·z.size()·8 bytes each,
  // 0.18 MB on mb06-b5, 0.52 MB on its Lr = 400 m twin. 0 disables the cache.
  int cache_truths = 128;
};

// The truth grid and the fields that do not depend on the truth (c̄, σ at the nodes).
struct TruthGrid {
  std::vector<double> r, z;       // node coordinates, metres, strictly increasing
  Eigen::MatrixXd mean, sigma;    // c̄ and σ at the nodes (r.size() x z.size()), m/s
  std::vector<int> svp_r, svp_z;  // truth-grid indices of the model's active SVP points
  // Cell of a coordinate: i with r[i] <= v < r[i+1] clamped to [0, n-2], fraction in [0, 1].
  void locate_r(double v, int& i, double& f) const;
  void locate_z(double v, int& j, double& f) const;
  // Builds the uniform lookup tables that make locate O(1); call after filling r and z (TruthSet
  // does; tests that build an analytic grid by hand call it themselves).
  void build_index();
  double r_bucket = 1, z_bucket = 1;  // bucket -> first candidate cell

  std::vector<int> r_hint, z_hint;
};

class TruthField {
 public:
  TruthField() = default;
  TruthField(std::shared_ptr<const TruthGrid> grid, Eigen::MatrixXd c1_nodes);
  double c(double r_m, double z_m) const;     // c̄ + c1, m/s, bilinear
  double c1(double r_m, double z_m) const;    // m/s, bilinear
  double mean(double r_m, double z_m) const;  // c̄, m/s (bilinear on the SVP grid, exactly)
  // c̄ + c1 at the model's active SVP points, m/s (exact: they are nodes).
  Eigen::VectorXd at_svp_points() const;
  const TruthGrid& grid() const { return *grid_; }
  Eigen::MatrixXd c1_nodes() const { return c_ - grid_->mean; }  // m/s
  const Eigen::MatrixXd& c_nodes() const { return c_; }          // c̄ + c1 at the nodes, m/s

 private:
  std::shared_ptr<const TruthGrid> grid_;
  Eigen::MatrixXd c_;
};

class TruthSet {
 public:
  TruthSet(const oa::OaModel& model, TruthOptions opt = {});
  // Truth t >= 0, deterministic in (seed, t). A draw costs k_r·k_z normals and two small
  // products (0.3 ms on mb06-b5); shared_truth() keeps the last cache_truths draws, so scoring
  // many candidates on truths 0..T-1 draws each truth once. Both thread-safe.
  TruthField truth(int t) const;
  std::shared_ptr<const TruthField> shared_truth(int t) const;
  // White c2 + CTD noise of one raw sample, N(0, Rω), m/s; deterministic in (seed, t, position
  // rounded to 1 mm). Thread-safe, O(1).
  double noise_at(int t, double r_m, double z_m) const;
  const oa::OaModel& model() const { return model_; }
  const TruthOptions& options() const { return opt_; }
  const std::shared_ptr<const TruthGrid>& grid() const { return grid_; }
  double noise_sd() const { return noise_sd_; }  // sqrt(Rω), m/s

 private:
  const oa::OaModel& model_;
  TruthOptions opt_;
  std::shared_ptr<const TruthGrid> grid_;
  Eigen::MatrixXd Sr_, Sz_;  // low-rank factors of the 1-D correlation matrices (n x k)
  double noise_sd_ = 0;
  struct Cache;
  std::shared_ptr<Cache> cache_;
  TruthField draw(int t) const;
};

}  // namespace areabench::sim
