#pragma once
// `areabench report`: one static HTML page (opens offline) with a table of contents and anchors:
// provenance (build commit, build type, host, date, suite of every experiment), summary figures
// (performance profiles, ECDFs over evaluations and over time with many targets, timing), then per
// (instance, problem): prior and posterior σ maps with every solver's path (thesis Fig. 9-12
// style), prior and posterior var(TLr) maps for the linear-TL problem (Fig. 5-6 style), the gap to
// the reference per solver on a log axis, anytime curves (median and quartile band over the
// repetitions), and the comparison tables. Figures in SVG and PNG (gnuplot); summary.md beside
// index.html holds the tables and the figures.
//
// Extra sections (e.g. the yoyo and routing problems) plug in through ReportSectionMaker: write a
// function in your own .cpp and add one line to report_sections.cpp.
#include <functional>
#include <string>
#include <vector>

#include "areabench/runner/compare.hpp"
#include "areabench/runner/database.hpp"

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

// --- Extension points for extra report sections ---------------------------------------------
struct ReportFigure {
  std::string name, title, caption;  // name: NAME.svg / NAME.png rendered by ReportPlotter
};
struct ReportSection {
  std::string id, title;             // id: the HTML anchor (letters, digits, '-', '_')
  std::string html;                  // optional HTML before the figures (escaped by the maker)
  std::vector<ReportFigure> figures;
  std::string markdown;              // optional Markdown before the figures in summary.md
};
class ReportPlotter {
 public:
  virtual ~ReportPlotter() = default;
  // Writes data/NAME (relative to the report folder) and returns that relative path.
  virtual std::string data(const std::string& name, const std::string& content) = 0;
  // Renders gnuplot commands `body` (run in the report folder) to NAME.svg and NAME.png.
  virtual void render(const std::string& name, int width, int height, const std::string& body) = 0;
};
struct ReportContext {
  const std::vector<StoredRun>& runs;
  const Comparison& comparison;
  ReportPlotter& plotter;
  std::function<std::string(const std::string& solver)> color;  // "#rrggbb", one per solver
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
