#pragma once
// The report's significance section (issue 14): per family a critical-difference diagram
// (Friedman mean ranks, bars joining solvers within the Nemenyi CD; a chart on the page and a
// gnuplot SVG print figure), the robustness of the thesis's orderings with Wilson intervals, and a
// summary sentence saying which solver differences are significant and which are not. Private to
// the runner library.
#include <string>
#include <vector>

#include "areabench/runner/compare.hpp"
#include "areabench/runner/report.hpp"
#include "areabench/runner/database.hpp"
#include "areabench/runner/significance.hpp"

namespace areabench::runner {

// Groups of solvers (indices into the rank-sorted order) whose mean ranks span at most cd:
// maximal runs of consecutive solvers, only those of two or more (Demšar 2006, Fig. 1).
std::vector<std::pair<int, int>> cd_cliques(const std::vector<double>& sorted_ranks, double cd);

// One sentence per family: Nemenyi decisions (pairs whose mean ranks differ by more than the CD)
// and the pairs that do not differ, given the Friedman test's p.
std::string significance_summary(const Significance& s);

// The significance section (registered in report_sections.cpp): the summary, the claims table,
// per family a CD chart for the page and its gnuplot print figure cd-FAMILY-PROBLEM.svg. Empty
// without ctx.significance.
std::vector<ReportSection> significance_sections(ReportContext& ctx);

}  // namespace areabench::runner
