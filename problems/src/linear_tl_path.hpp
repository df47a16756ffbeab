#pragma once
// The linearised-TL path problem (thesis Ch. 5.4.5, Eq. 5.44-5.45): the decision space of the
// SVP-variance path (waypoint depths on the path graph, or continuous depths), scored by the
// linear_tl objective tr(W_TL A UR Aᵀ). report() adds the SVP-variance figures and, with mc=true,
// the Monte-Carlo expected posterior TLr variance (Eq. 5.23) as the check of the linear value.
#include "areabench/registry.hpp"

namespace areabench {

ProblemInfo linear_tl_path_info();

}  // namespace areabench
