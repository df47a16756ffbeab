#pragma once
// The report's one data file (issue 21): everything the interactive page draws, as JSON, built
// from compare() and significance() and nothing else, so that no figure on the page is computed
// in the browser from anything but these numbers. Schema in bench/runner/README.md ("Report data").
// Private to the runner library.
#include <nlohmann/json.hpp>

#include <map>
#include <string>
#include <vector>

#include "areabench/runner/compare.hpp"
#include "areabench/runner/database.hpp"
#include "areabench/runner/report.hpp"
#include "areabench/runner/significance.hpp"

namespace areabench::runner {

// One colour (Okabe-Ito and Tol's colour-blind-safe sets, 15 hues) with a dash pattern and a
// marker per solver, in database order: (colour, dash) never repeats below 45 solvers, and a
// solver keeps its style in every chart, table and print figure of one report.
struct SolverStyle {
  std::string color;   // "#rrggbb"
  int dash = 0;        // 0 solid, 1 dashed, 2 dotted
  int marker = 0;      // index into kMarkers of the page (circle, rect, triangle, diamond, pin, arrow, roundRect)
  int gnuplot_dashtype() const { return dash == 0 ? 1 : dash == 1 ? 2 : 3; }
  int gnuplot_pointtype() const;
};
std::map<std::string, SolverStyle> solver_styles(const std::vector<std::string>& solvers);

// A (instance, problem) group's key in the data and the page's anchors: "g-<slug>".
struct GroupKeys {
  std::vector<std::string> id;      // per C.groups index
  std::vector<std::string> family;  // instance_family of the group's runs
  std::vector<bool> drawn;          // maps and anytime details kept (report --family-figures)
};
GroupKeys group_keys(const Comparison& C, const std::vector<StoredRun>& runs, int family_figures);

struct ReportDataOptions {
  const ReportOptions* report = nullptr;
  std::string report_commit, report_version, report_date, report_host, report_load;
};

// The whole data document (provenance, solvers with styles, problems with leaderboards, rank rows,
// per-family curves and claims, group details). `figures` maps group id -> print figures drawn.
nlohmann::json report_data(const std::vector<StoredRun>& runs, const Comparison& C, const Significance& S,
                           const GroupKeys& keys, const std::map<std::string, SolverStyle>& styles,
                           const std::map<std::string, std::vector<ReportFigure>>& figures, const ReportDataOptions& o);

// The leaderboard part alone (provenance, solvers, problems without curves or group details):
// what results/reference/leaderboard.json keeps in git.
nlohmann::json leaderboard_only(const nlohmann::json& data);

// Quantile q in [0, 1] of sorted values, linear between neighbours; +inf entries (no solution yet)
// sort last and make every quantile touching them +inf. Used by the data file and the print figures.
double quantile(const std::vector<double>& sorted, double q);
// Half width of the box around grid node i of an axis, towards its lower or upper neighbour (m).
double half_width(const std::vector<double>& x, size_t i, bool lower);

// "What this shows" of one problem as Markdown-free text, from the data's leaderboard, ranks and
// claims (also printed into summary.md).
std::string problem_summary_text(const nlohmann::json& problem);

}  // namespace areabench::runner
