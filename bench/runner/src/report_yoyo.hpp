#pragma once
// Report section of the yoyo_params problem (thesis Fig. 9-18/9-19 and 6-1 style), one per drawn
// (instance, problem) group (ReportContext::is_drawn: report --family-figures): f over the (p, gamma) grid as a heat map from the grid solver's run
// (its typed study, runs.study_json), the grid optimum, every solver's choice and the empirical
// pair marked; and the tracks flown in one truth that the runs recorded (the grid optimum, the
// empirical pair, gamma = inf), their CTD samples coloured by the measured sound speed. Charts for
// the page and gnuplot print figures from the same data; nothing is re-simulated here.
// Registered in report_sections.cpp.
#include <vector>

#include "areabench/runner/report.hpp"

namespace areabench::runner {

std::vector<ReportSection> yoyo_sections(ReportContext& ctx);

}  // namespace areabench::runner
