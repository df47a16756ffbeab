// The report's sections after the leaderboards, profiles and explorer: one line per maker (see
// ReportSectionMaker in report.hpp), in page order.
#include "areabench/runner/report.hpp"
#include "report_routing.hpp"
#include "report_scaling.hpp"
#include "report_stats.hpp"
#include "report_yoyo.hpp"

namespace areabench::runner {

std::vector<ReportSectionMaker> extra_report_sections() {
  return {
      significance_sections,  // Friedman / Nemenyi CD diagrams, claims (issue 14)
      yoyo_sections,          // yoyo_params: f over the (p, gamma) grid, flown tracks (issue 23 item 2)
      routing_sections,       // adaptive_routing (issue 10)
      scaling_sections,       // cost against graph size over a generated family series (issue 13)
  };
}

}  // namespace areabench::runner
