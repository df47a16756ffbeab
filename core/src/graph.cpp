#include "areabench/graph.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "areabench/errors.hpp"
#include "areabench/format.hpp"

namespace areabench {

namespace {
constexpr double kTol = 1e-6;  // m: depths and pitch steps are compared with this slack

std::string fmt_m(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v << " m";
  return s.str();
}
}  // namespace

PathGraph::PathGraph(const Instance& inst) : inst_(&inst) {
  stages_ = inst.stages();
  dr_ = inst.graph.stage_spacing_m;
  z0_ = inst.auv.start_depth_m;
  max_dz_ = dr_ * std::tan(inst.auv.max_pitch_deg * M_PI / 180.0);
  for (int j = 0;; ++j) {
    const double z = inst.auv.depth_min_m + j * inst.graph.level_spacing_m;
    if (z > inst.auv.depth_max_m + kTol) break;
    levels_.push_back(z);
  }
  const int L = static_cast<int>(levels_.size());
  at_.assign(stages_ + 1, std::vector<int>(L, -1));
  stage_nodes_.assign(stages_ + 1, {});

  nodes_.push_back({0, level_of(z0_), 0.0, z0_});
  succ_.emplace_back();
  stage_nodes_[0].push_back(0);
  if (nodes_[0].level >= 0) at_[0][nodes_[0].level] = 0;
  // Forward sweep: keep only nodes reachable from the start.
  for (int k = 0; k < stages_; ++k) {
    for (int from : stage_nodes_[k]) {
      const double zf = nodes_[from].depth_m;
      for (int j = 0; j < L; ++j) {
        if (!segment_feasible(k * dr_, zf, (k + 1) * dr_, levels_[j], nullptr)) continue;
        int& id = at_[k + 1][j];
        if (id < 0) {
          id = static_cast<int>(nodes_.size());
          nodes_.push_back({k + 1, j, (k + 1) * dr_, levels_[j]});
          succ_.emplace_back();
          stage_nodes_[k + 1].push_back(id);
        }
        succ_[from].push_back(id);
      }
    }
    std::sort(stage_nodes_[k + 1].begin(), stage_nodes_[k + 1].end(),
              [&](int a, int b) { return nodes_[a].level < nodes_[b].level; });
  }
  const int end_id = static_cast<int>(nodes_.size());
  nodes_.push_back({stages_ + 1, -1, stages_ * dr_, 0.0});
  succ_.emplace_back();
  for (int id : stage_nodes_[stages_]) succ_[id].push_back(end_id);
}

int PathGraph::node_at(int stage, int level) const {
  if (stage < 0 || stage > stages_ || level < 0 || level >= static_cast<int>(levels_.size())) return -1;
  return at_[stage][level];
}

int PathGraph::arc_count() const {
  int a = 0;
  for (const auto& s : succ_) a += static_cast<int>(s.size());
  return a;
}

BigCount PathGraph::path_count() const {
  // Paths from the start to each node, in topological (node id) order.
  std::vector<BigCount> c(nodes_.size());
  c[0] = BigCount(1);
  for (size_t u = 0; u < nodes_.size(); ++u)
    for (int v : succ_[u]) c[v] += c[u];
  return c.back();
}

int PathGraph::level_of(double depth_m) const {
  for (int j = 0; j < static_cast<int>(levels_.size()); ++j)
    if (std::abs(levels_[j] - depth_m) <= kTol) return j;
  return -1;
}

bool PathGraph::segment_feasible(double r0, double z0, double r1, double z1, std::string* why) const {
  return areabench::segment_feasible(*inst_, r0, z0, r1, z1, why);
}

bool segment_feasible(const Instance& inst, double r0, double z0, double r1, double z1, std::string* why) {
  const auto& A = inst.auv;
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (std::abs(z1 - z0) > (r1 - r0) * std::tan(A.max_pitch_deg * M_PI / 180.0) + kTol) {
    std::ostringstream s;
    s << "pitch limit: |dz| = " << std::abs(z1 - z0) << " m over dr = " << (r1 - r0) << " m exceeds dr*tan(" << A.max_pitch_deg
      << " deg) = " << (r1 - r0) * std::tan(A.max_pitch_deg * M_PI / 180.0) << " m";
    return fail(s.str());
  }
  for (double z : {z0, z1}) {
    if (z < A.depth_min_m - kTol && !(r0 == 0 && z == z0 && std::abs(z - A.start_depth_m) <= kTol))
      return fail("depth bound: " + fmt_m(z) + " is above depth_min_m (UB) = " + fmt_m(A.depth_min_m));
    if (z > A.depth_max_m + kTol && !(r0 == 0 && z == z0 && std::abs(z - A.start_depth_m) <= kTol))
      return fail("depth bound: " + fmt_m(z) + " is below depth_max_m (LB) = " + fmt_m(A.depth_max_m));
  }
  // Both the path and the seabed are piecewise linear: checking the ends and the bathymetry
  // vertices inside the segment is exact.
  std::vector<double> rs = {r0, r1};
  for (const auto& p : inst.section.bathymetry_m.pts)
    if (p.first > r0 && p.first < r1) rs.push_back(p.first);
  for (double r : rs) {
    const double z = z0 + (z1 - z0) * (r - r0) / (r1 - r0);
    const double zb = inst.section.seabed_depth(r);
    if (z > zb - A.seabed_clearance_m + kTol) {
      std::ostringstream s;
      s << "seabed clearance: depth " << z << " m at range " << r << " m is within " << A.seabed_clearance_m
        << " m of the seabed at " << zb << " m";
      return fail(s.str());
    }
  }
  return true;
}

std::vector<int> PathGraph::nodes_of(const std::vector<double>& depths_m) const {
  check_path(*inst_, depths_m);
  std::vector<int> ids{0};
  for (int k = 1; k <= stages_; ++k) {
    const int j = level_of(depths_m[k]);
    if (j < 0) {
      std::ostringstream s;
      s << "waypoint " << k << " (range " << k * dr_ << " m): depth " << depths_m[k] << " m is not a graph level (UB + j*VR)";
      throw InfeasibleSolution(s.str());
    }
    const int id = node_at(k, j);
    if (id < 0) throw InfeasibleSolution("waypoint " + std::to_string(k) + ": node not in the graph");
    ids.push_back(id);
  }
  return ids;
}

std::vector<double> PathGraph::depths_of(const std::vector<int>& ids) const {
  std::vector<double> z;
  for (int id : ids)
    if (id != end()) z.push_back(nodes_[id].depth_m);
  return z;
}

void check_path(const Instance& inst, const std::vector<double>& depths_m) {
  const int N = inst.stages();
  if (static_cast<int>(depths_m.size()) != N + 1)
    throw InfeasibleSolution("path: expected " + std::to_string(N + 1) + " depths z0..z" + std::to_string(N) + " (one per " +
                             num(inst.graph.stage_spacing_m) + " m stage), got " + std::to_string(depths_m.size()));
  for (size_t k = 0; k < depths_m.size(); ++k)
    if (!std::isfinite(depths_m[k])) throw InfeasibleSolution("waypoint " + std::to_string(k) + ": depth is not finite");
  if (std::abs(depths_m[0] - inst.auv.start_depth_m) > kTol)
    throw InfeasibleSolution("waypoint 0: start depth must be start_depth_m = " + fmt_m(inst.auv.start_depth_m) + ", got " +
                             fmt_m(depths_m[0]));
  const double dr = inst.graph.stage_spacing_m;
  for (int k = 0; k < N; ++k) {
    std::string why;
    if (!segment_feasible(inst, k * dr, depths_m[k], (k + 1) * dr, depths_m[k + 1], &why))
      throw InfeasibleSolution("segment " + std::to_string(k + 1) + " (waypoint " + std::to_string(k) + " -> " + num(k + 1) +
                               ", range " + num(k * dr) + "-" + num((k + 1) * dr) + " m): " + why);
  }
}

}  // namespace areabench
