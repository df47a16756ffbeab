#include "areabench/solvers/continuous_path.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace areabench::solvers {

PathGeometry::PathGeometry(const Instance& inst) : inst_(&inst) {
  n_ = inst.stages();
  dr_ = inst.graph.stage_spacing_m;
  z0_ = inst.auv.start_depth_m;
  dmax_ = dr_ * std::tan(inst.auv.max_pitch_deg * M_PI / 180.0);
  lo_.assign(n_ + 1, z0_);
  hi_.assign(n_ + 1, z0_);
  const double c = inst.auv.seabed_clearance_m;
  for (int k = 1; k <= n_; ++k) {
    lo_[k] = inst.auv.depth_min_m;
    hi_[k] = std::min(inst.auv.depth_max_m, inst.section.seabed_depth(k * dr_) - c);
  }
  seg_cons_.assign(n_, {});
  for (int k = 0; k < n_; ++k) {
    cons_.push_back({k, -1.0, 1.0, dmax_, "pitch"});
    cons_.push_back({k, 1.0, -1.0, dmax_, "pitch"});
    const double r0 = k * dr_, r1 = (k + 1) * dr_;
    for (const auto& p : inst.section.bathymetry_m.pts) {
      if (!(p.first > r0 && p.first < r1)) continue;
      const double a = (p.first - r0) / dr_;
      seg_cons_[k].push_back(static_cast<int>(cons_.size()));
      cons_.push_back({k, 1.0 - a, a, p.second - c, "seabed clearance"});
    }
  }
}

double PathGeometry::violation(const std::vector<double>& z) const {
  double v = std::abs(z[0] - z0_);
  for (int k = 1; k <= n_; ++k) v = std::max({v, lo_[k] - z[k], z[k] - hi_[k]});
  for (const auto& c : cons_) v = std::max(v, c.a0 * z[c.k] + c.a1 * z[c.k + 1] - c.b);
  return v;
}

bool PathGeometry::feasible(const std::vector<double>& z, std::string* why) const {
  if (static_cast<int>(z.size()) != n_ + 1) {
    if (why) *why = "path has " + std::to_string(z.size()) + " waypoints, expected " + std::to_string(n_ + 1);
    return false;
  }
  if (std::abs(z[0] - z0_) > 1e-6) {
    if (why) *why = "start depth differs from start_depth_m";
    return false;
  }
  for (int k = 0; k < n_; ++k)
    if (!segment_feasible(*inst_, k * dr_, z[k], (k + 1) * dr_, z[k + 1], why)) return false;
  return true;
}

void PathGeometry::next_interval(int k, double zk, double& lo, double& hi) const {
  lo = std::max(lo_[k + 1], zk - dmax_);
  hi = std::min(hi_[k + 1], zk + dmax_);
  for (int i : seg_cons_[k]) {
    const auto& c = cons_[i];  // a0·zk + a1·z <= b with a1 > 0
    hi = std::min(hi, (c.b - c.a0 * zk) / c.a1);
  }
}

bool PathGeometry::repair(std::vector<double>& z) const {
  z.resize(n_ + 1, z0_);
  z[0] = z0_;
  bool ok = true;
  for (int k = 0; k < n_; ++k) {
    double lo, hi;
    next_interval(k, z[k], lo, hi);
    if (lo > hi) {
      ok = false;
      z[k + 1] = std::clamp(z[k + 1], std::min(lo, hi), std::max(lo, hi));
      continue;
    }
    z[k + 1] = std::clamp(z[k + 1], lo, hi);
  }
  return ok;
}

std::vector<int> nearest_graph_nodes(const PathGraph& g, const std::vector<double>& t) {
  const int N = g.stages();
  const auto& nodes = g.nodes();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> best(nodes.size(), inf);
  std::vector<int> pred(nodes.size(), -1);
  best[g.start()] = 0;
  for (int k = 0; k < N; ++k) {
    const double target = k + 1 < static_cast<int>(t.size()) ? t[k + 1] : t.back();
    for (int u : g.stage_nodes(k)) {
      if (best[u] == inf) continue;
      for (int v : g.successors(u)) {
        if (v == g.end()) continue;
        const double d = nodes[v].depth_m - target;
        const double c = best[u] + d * d;
        if (c < best[v]) best[v] = c, pred[v] = u;
      }
    }
  }
  int last = -1;
  for (int v : g.stage_nodes(N))
    if (best[v] < inf && (last < 0 || best[v] < best[last])) last = v;
  if (last < 0) return {};
  std::vector<int> ids;
  for (int v = last; v >= 0; v = pred[v]) ids.push_back(v);
  std::reverse(ids.begin(), ids.end());
  return ids;
}

std::vector<double> snap_to_graph(const PathGraph& g, const std::vector<double>& depths_m) {
  const auto ids = nearest_graph_nodes(g, depths_m);
  return ids.empty() ? std::vector<double>{} : g.depths_of(ids);
}

}  // namespace areabench::solvers
