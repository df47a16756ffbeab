#pragma once
#include <string>
#include <vector>

#include "areabench/graph.hpp"
#include "areabench/instance.hpp"

namespace areabench::test {

inline Instance bundled(const std::string& name) {
  return load_instance(std::string(AREABENCH_INSTANCES) + "/" + name);
}

// A feasible non-trivial graph path: bounce between the shallowest and deepest reachable levels.
inline std::vector<double> zigzag(const Instance& inst) {
  const PathGraph g(inst);
  std::vector<double> z{g.start_depth()};
  bool down = true;
  for (int k = 1; k <= g.stages(); ++k) {
    double best = z.back();
    for (double c : g.levels_m()) {
      std::string why;
      if (!g.segment_feasible((k - 1) * g.stage_spacing(), z.back(), k * g.stage_spacing(), c, &why)) continue;
      if (down ? c > best : c < best) best = c;
    }
    if (best == z.back()) down = !down;
    z.push_back(best);
  }
  return z;
}

}  // namespace areabench::test
