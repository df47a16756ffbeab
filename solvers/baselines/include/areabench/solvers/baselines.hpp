#pragma once
// The two baselines of thesis Ch. 9, as plain path constructors (also used by other solvers as
// starting points).
#include <vector>

#include "areabench/graph.hpp"

namespace areabench::solvers {

// Non-adaptive yoyo: from the start, dive to the deepest reachable level at each stage, turn when
// no deeper successor exists, climb to the shallowest, and so on (largest pitch the graph allows).
std::vector<double> yoyo_path(const PathGraph& g);

// Predetermined: head at full pitch for the level of largest mean prior variance σ² (averaged
// along the section) and stay there (or as close as the seabed allows).
std::vector<double> predetermined_path(const PathGraph& g, const Instance& inst);

}  // namespace areabench::solvers
