// Extra report sections: one line per maker (see ReportSectionMaker in report.hpp).
#include "areabench/runner/report.hpp"
#include "report_routing.hpp"
#include "report_scaling.hpp"

namespace areabench::runner {

std::vector<ReportSectionMaker> extra_report_sections() {
  return {
      routing_sections,  // adaptive_routing (issue 10)
      scaling_sections,  // cost against graph size over a generated family series (issue 13)
  };
}

}  // namespace areabench::runner
