#pragma once
// `areabench report` (issue 21): an interactive page that opens offline from file:// (index.html,
// assets/ with ECharts and our report.js, data/report-data.js: the one data file the page draws):
// first a leaderboard per problem (rows (instance, problem), columns solvers, each cell the median
// gap to the proven optimum or the best known with its bootstrap CI and statuses; a row of Friedman
// mean ranks per family; a "what this shows" paragraph computed from the leaderboard, ranks and
// claims), then per problem (never pooled across problems) the quality and time profiles and the
// fixed-target / fixed-budget ECDFs, selectable per family; an explorer for one (instance, problem)
// (anytime curves with zoom, per-run gaps, σ and var(TLr) maps with one colour scale per map);
// provenance (commits of the runs and of the report, warning when they differ, hosts, load);
// print figures in SVG (gnuplot), summary.md, and leaderboard.json (the leaderboard alone).
//
// Extra sections (e.g. the yoyo and routing problems) plug in through ReportSectionMaker: write a
// function in your own .cpp and add one line to report_sections.cpp.
#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "areabench/runner/compare.hpp"
#include "areabench/runner/database.hpp"
#include "areabench/runner/significance.hpp"

namespace areabench::runner {

struct ReportOptions {
  std::string out_dir;
  std::string gnuplot;  // empty: $AREABENCH_GNUPLOT, else `gnuplot` on PATH
  CompareOptions compare;
  std::vector<StoredExperiment> experiments;  // provenance (load_experiments); may be empty
  std::string database;                       // shown in the provenance
  // Per-instance figure sections drawn per (generated family, problem): the first N instances
  // (bundled instances are always drawn); -1: all.
  int family_figures = 1;
  // gnuplot print figures (SVG): "summary" (per problem: profiles and ECDFs; the yoyo grid; the
  // significance and extra sections) or "all" (also each drawn group's maps, gap bars, anytime).
  std::string figures = "summary";
  // Called before each figure is rendered, with its name (progress of `areabench report`).
  std::function<void(const std::string& figure)> on_figure;
};

struct ReportFiles {
  std::string html, markdown;
  std::vector<std::string> figures;  // base names of the print figures (NAME.svg), relative to out_dir
};

// Throws std::runtime_error naming the Debian package (gnuplot-nox) when gnuplot is missing, and
// naming the figure when gnuplot fails.
ReportFiles write_report(const std::vector<StoredRun>& runs, const ReportOptions& o);

// The gnuplot executable to use, or "" when none is found.
std::string find_gnuplot(const std::string& hint);

// --- Extension points for extra report sections ---------------------------------------------
struct ReportFigure {
  std::string name, title, caption;  // name: NAME.svg rendered by ReportPlotter
};
struct ReportSection {
  std::string id, title;             // id: the HTML anchor (letters, digits, '-', '_')
  std::string html;                  // optional HTML before the figures (escaped by the maker)
  std::vector<ReportFigure> figures;  // gnuplot print figures
  std::string markdown;              // optional Markdown before the figures in summary.md
  // Interactive charts drawn by web/report.js from the data file (`sections[].charts`), each an
  // object {"kind": "plane" | "cd", "title", "caption", ...} (bench/runner/README.md, "Section
  // charts"). A section with charts shows them in place of its figures; the print SVGs of its
  // figures are then listed under "Print figures".
  nlohmann::json charts = nlohmann::json::array();
};
class ReportPlotter {
 public:
  virtual ~ReportPlotter() = default;
  // Writes data/NAME (relative to the report folder) and returns that relative path.
  virtual std::string data(const std::string& name, const std::string& content) = 0;
  // Renders gnuplot commands `body` (run in the report folder) to NAME.svg.
  virtual void render(const std::string& name, int width, int height, const std::string& body) = 0;
};
struct ReportContext {
  const std::vector<StoredRun>& runs;
  const Comparison& comparison;
  ReportPlotter& plotter;
  std::function<std::string(const std::string& solver)> color;  // "#rrggbb", one per solver
  const Significance* significance = nullptr;  // the Friedman / Nemenyi / Holm results of `comparison`
  // (instance hash, problem) of the groups whose details are drawn (report --family-figures: the
  // bundled instances and the first N of each generated family); null: every group.
  const std::set<std::pair<std::string, std::string>>* drawn = nullptr;
  bool is_drawn(const std::string& instance_hash, const std::string& problem) const {
    return !drawn || drawn->count({instance_hash, problem}) > 0;
  }
};
using ReportSectionMaker = std::function<std::vector<ReportSection>(ReportContext&)>;
// The extra sections, one line each in bench/runner/src/report_sections.cpp.
std::vector<ReportSectionMaker> extra_report_sections();

// Text helpers shared with the section makers: HTML escaping, units typeset ("(m/s)^2*m^2" ->
// "(m/s)²·m²"), a string inside a gnuplot double-quoted enhanced-text literal.
std::string html_escape(const std::string& s);
std::string typeset_unit(const std::string& s);
std::string gnuplot_quote(const std::string& s);

}  // namespace areabench::runner
