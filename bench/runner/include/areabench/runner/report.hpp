#pragma once
// `areabench report`: a static HTML page (opens offline) with gnuplot figures, SVG and PNG:
// prior and posterior σ maps with every solver's path (thesis Fig. 9-12 style), objective bars per
// solver (Fig. 9-13 style), performance profiles, anytime curves, runtime ECDF and timing against
// problem size. Also writes summary.md (the compare tables plus the figures) beside index.html.
#include <string>
#include <vector>

#include "areabench/runner/compare.hpp"
#include "areabench/runner/database.hpp"

namespace areabench::runner {

struct ReportOptions {
  std::string out_dir;
  std::string gnuplot;  // empty: $AREABENCH_GNUPLOT, else `gnuplot` on PATH
  CompareOptions compare;
};

struct ReportFiles {
  std::string html, markdown;
  std::vector<std::string> figures;  // base names (without .svg / .png), relative to out_dir
};

// Throws std::runtime_error naming the Debian package (gnuplot-nox) when gnuplot is missing, and
// naming the figure when gnuplot fails.
ReportFiles write_report(const std::vector<StoredRun>& runs, const ReportOptions& o);

// The gnuplot executable to use, or "" when none is found.
std::string find_gnuplot(const std::string& hint);

}  // namespace areabench::runner
