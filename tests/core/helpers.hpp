#pragma once
#include <string>
#include <vector>

#include "areabench/graph.hpp"
#include "areabench/instance.hpp"

namespace areabench::test {

inline std::string instance_path(const std::string& name) { return std::string(AREABENCH_INSTANCES) + "/" + name; }
inline Instance bundled(const std::string& name) { return load_instance(instance_path(name)); }

// A feasible non-trivial graph path: bounce between the shallowest and deepest reachable levels.
inline std::vector<double> zigzag(const Instance& inst) {
  const PathGraph g(inst);
  std::vector<double> z{g.start_depth()};
  bool down = true;
  for (int k = 1; k <= g.stages(); ++k) {
    double best = z.back();
    for (double c : g.levels_m()) {
      if (!g.segment_feasible((k - 1) * g.stage_spacing(), z.back(), k * g.stage_spacing(), c, nullptr)) continue;
      if (down ? c > best : c < best) best = c;
    }
    if (best == z.back()) down = !down;
    z.push_back(best);
  }
  return z;
}

// A small flat-bottom instance in text form; `extra` replaces fields by simple substitution.
inline std::string tiny_instance_text(double lr = 500, double lz = 5, double rw = 0.04) {
  return R"({
    "name": "tiny",
    "section": {"max_range_m": 2000, "bathymetry_m": [[0, 100], [2000, 100]]},
    "svp": {
      "grid": {"ranges_m": {"start": 0, "stop": 2000, "step": 250}, "depths_m": {"start": 0, "stop": 100, "step": 5}},
      "model": {"type": "thermocline", "thermocline_depth_m": 25, "thermocline_thickness_m": 10, "speed_drop_m_s": 25},
      "Lr_m": )" + std::to_string(lr) + R"(, "Lz_m": )" + std::to_string(lz) + R"(,
      "noise_variance_m2_s2": )" + std::to_string(rw) + R"(
    },
    "auv": {"max_pitch_deg": 2, "depth_min_m": 5, "depth_max_m": 45, "start_depth_m": 5},
    "graph": {"stage_spacing_m": 500, "level_spacing_m": 10},
    "oa_grid": {"range_step_m": 125, "depth_step_m": 2.5}
  })";
}

}  // namespace areabench::test
