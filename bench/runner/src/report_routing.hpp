#pragma once
// Adaptive-routing section of `areabench report` (report_routing.cpp), one per (instance,
// adaptive_routing problem): the Fig. 9-15 / 9-17 bar chart, the candidate tree over the prior σ
// and the per-test-truth choices. Registered in report_sections.cpp.
#include <vector>

#include "areabench/runner/report.hpp"

namespace areabench::runner {

std::vector<ReportSection> routing_sections(ReportContext& ctx);

}  // namespace areabench::runner
