// Extra report sections: one line per maker (see ReportSectionMaker in report.hpp).
#include "areabench/runner/report.hpp"
#include "report_routing.hpp"

namespace areabench::runner {

std::vector<ReportSectionMaker> extra_report_sections() {
  return {
      routing_sections,  // adaptive_routing (issue 10)
  };
}

}  // namespace areabench::runner
