#pragma once
// Helpers for solvers that leave the graph (GA repair, NLopt, Ipopt, OMPL): the constraints of a
// path z0..zN at ranges k·Δr written as bounds and linear inequalities, a repair onto the feasible
// set, and the nearest feasible graph path of any depth vector. Depths and ranges in metres.
#include <string>
#include <vector>

#include "areabench/graph.hpp"
#include "areabench/instance.hpp"

namespace areabench::solvers {

// One linear inequality a0·z_k + a1·z_{k+1} <= b over consecutive waypoints (k = 0 is the fixed
// start depth; constraints with k = 0 then bound z1 alone).
struct LinearConstraint {
  int k = 0;
  double a0 = 0, a1 = 0, b = 0;
  const char* what = "";  // "pitch" or "seabed clearance"
};

// The feasible set of a path (thesis Ch. 5.2): z0 fixed; UB <= zk <= min(LB, zb(rk) - clearance)
// for k >= 1; |z_{k+1} - z_k| <= Δr·tan(θmax) (Eq. of Fig. 5-3); and the clearance at every
// bathymetry vertex strictly inside a segment, which is linear in (z_k, z_{k+1}) because both the
// path and the seabed are piecewise linear (areabench::segment_feasible checks the same points).
class PathGeometry {
 public:
  explicit PathGeometry(const Instance& inst);
  const Instance& instance() const { return *inst_; }
  int stages() const { return n_; }
  double dr() const { return dr_; }
  double z0() const { return z0_; }
  double max_step() const { return dmax_; }
  double lower(int k) const { return lo_[k]; }  // shallowest depth of waypoint k (k >= 1)
  double upper(int k) const { return hi_[k]; }  // deepest depth of waypoint k (k >= 1)
  const std::vector<LinearConstraint>& constraints() const { return cons_; }

  // Largest violation over every bound and constraint, metres (<= 0: feasible up to rounding).
  double violation(const std::vector<double>& z) const;
  // Exact check through areabench::check_path semantics (segment_feasible per segment).
  bool feasible(const std::vector<double>& z, std::string* why = nullptr) const;

  // Feasible interval of z_{k+1} given z_k (bounds, pitch and the interior clearance of segment k).
  // Empty (lo > hi) when no feasible continuation exists.
  void next_interval(int k, double zk, double& lo, double& hi) const;
  // Maps z (size N+1, z[0] ignored and set to z0) onto the feasible set waypoint by waypoint:
  // z_{k+1} is clamped into next_interval(k, z_k). Returns false if some interval was empty (the
  // path is then left partially repaired and is infeasible).
  bool repair(std::vector<double>& z) const;

 private:
  const Instance* inst_;
  int n_ = 0;
  double dr_ = 0, z0_ = 0, dmax_ = 0;
  std::vector<double> lo_, hi_;
  std::vector<LinearConstraint> cons_;
  std::vector<std::vector<int>> seg_cons_;  // indices into cons_ of the clearance rows per segment
};

// Nearest feasible graph path (least sum of squared depth differences over waypoints 1..N) to any
// depth vector z0..zN, by dynamic programming over the graph's stages; ties go to the lower node
// id, so the result is deterministic. Returns the node sequence (start .. stage-N node), or an
// empty vector when the graph has no start-end path.
std::vector<int> nearest_graph_nodes(const PathGraph& g, const std::vector<double>& depths_m);
// Same, as depths z0..zN.
std::vector<double> snap_to_graph(const PathGraph& g, const std::vector<double>& depths_m);

}  // namespace areabench::solvers
