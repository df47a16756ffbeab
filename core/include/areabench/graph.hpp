#pragma once
// The path graph of thesis Fig. 5-3 / 7-10: stages k = 0..N at ranges k·Δr, depth levels
// UB + j·VR <= LB, one start node (stage 0, start depth z0), an artificial end node joined from
// every node of stage N. Only nodes reachable from the start are kept (Fig. 7-10: 17 nodes,
// 46 arcs, 139 paths). An arc (k,j)->(k+1,j') exists when |Δz| <= Δr·tan(θmax) and the whole
// segment keeps the seabed clearance.
#include <string>
#include <vector>

#include "areabench/bigcount.hpp"
#include "areabench/instance.hpp"

namespace areabench {

struct GraphNode {
  int stage = 0;       // k
  int level = -1;      // j; -1 for the start node when z0 is not a level, and for the end node
  double range_m = 0;  // k·Δr
  double depth_m = 0;
};

class PathGraph {
 public:
  explicit PathGraph(const Instance& inst);

  int stages() const { return stages_; }  // N (number of segments)
  const std::vector<double>& levels_m() const { return levels_; }
  double stage_range(int k) const { return k * dr_; }
  double stage_spacing() const { return dr_; }
  double start_depth() const { return z0_; }

  // Nodes: 0 is the start, the last is the artificial end; stage nodes in between.
  const std::vector<GraphNode>& nodes() const { return nodes_; }
  int start() const { return 0; }
  int end() const { return static_cast<int>(nodes_.size()) - 1; }
  const std::vector<int>& successors(int node) const { return succ_[node]; }
  // Node id at (stage, level), or -1 if absent (unreachable, or below the clearance).
  int node_at(int stage, int level) const;
  // Nodes of stage k (for k = 0 the start node).
  const std::vector<int>& stage_nodes(int k) const { return stage_nodes_[k]; }

  int node_count() const { return static_cast<int>(nodes_.size()); }
  int arc_count() const;        // including the arcs into the end node
  BigCount path_count() const;  // exact number of start-to-end paths

  // Level index of a depth, or -1 if it is not within 1e-6 m of a level.
  int level_of(double depth_m) const;
  // Node sequence of a path given by its depths z0..zN; throws InfeasibleSolution if a depth is
  // not a level or an arc is missing (the message names the segment).
  std::vector<int> nodes_of(const std::vector<double>& depths_m) const;
  // Depths of a node sequence (start .. stage-N node, end node excluded).
  std::vector<double> depths_of(const std::vector<int>& nodes) const;

  // Geometry checks shared with continuous paths (all in metres).
  bool segment_feasible(double r0, double z0, double r1, double z1, std::string* why) const;
  double max_step_m() const { return max_dz_; }  // Δr·tan(θmax)

 private:
  const Instance* inst_;
  int stages_ = 0;
  double dr_ = 0, z0_ = 0, max_dz_ = 0;
  std::vector<double> levels_;
  std::vector<GraphNode> nodes_;
  std::vector<std::vector<int>> succ_;
  std::vector<std::vector<int>> stage_nodes_;
  std::vector<std::vector<int>> at_;  // at_[k][j] -> node id or -1
};

// One segment against the pitch limit, depth bounds and seabed clearance (metres); on failure
// `why` (if given) says which constraint. The start waypoint (r0 = 0, z0 = start depth) may lie
// outside [UB, LB].
bool segment_feasible(const Instance& inst, double r0, double z0, double r1, double z1, std::string* why);

// Checks a path z0..zN at ranges k·Δr against every constraint (start depth, depth bounds, seabed
// clearance, pitch). Throws InfeasibleSolution naming the segment (or waypoint) and the constraint.
void check_path(const Instance& inst, const std::vector<double>& depths_m);

}  // namespace areabench
