// Extra report sections: one line per maker (see ReportSectionMaker in report.hpp).
#include "areabench/runner/report.hpp"

namespace areabench::runner {

std::vector<ReportSectionMaker> extra_report_sections() {
  return {
  };
}

}  // namespace areabench::runner
