#include "areabench/runner/report.hpp"

#include <unistd.h>

#include "report_assets.hpp"
#include "report_data.hpp"
#include "report_figures.hpp"
#include "report_page.hpp"
#include "report_plotter.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "areabench/version.hpp"
#include "areabench/runner/context.hpp"
#include "areabench/runner/significance.hpp"

namespace areabench::runner {

std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '&': o += "&amp;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string typeset_unit(const std::string& s) {
  std::string o;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s.compare(i, 3, "^-1") == 0) o += "⁻¹", i += 2;
    else if (s.compare(i, 3, "^-2") == 0) o += "⁻²", i += 2;
    else if (s.compare(i, 2, "^2") == 0) o += "²", i += 1;
    else if (s.compare(i, 2, "^3") == 0) o += "³", i += 1;
    else if (s[i] == '*' && i > 0 && i + 1 < s.size() && s[i - 1] != ' ' && s[i + 1] != ' ') o += "·";
    else o += s[i];
  }
  return o;
}

// A string inside a gnuplot double-quoted literal with enhanced text on: its markup characters
// are escaped so that they print as themselves. gnuplot substitutes `backquoted` shell commands
// inside double quotes, so a backquote becomes an apostrophe; a control character (a newline
// would end the command) becomes a space.
std::string gnuplot_quote(const std::string& s) {
  std::string o;
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) c = ' ';
    if (c == '`') c = '\'';
    if (c == '"' || c == '\\') o += '\\';
    if (c == '_' || c == '^' || c == '{' || c == '}' || c == '@' || c == '&' || c == '~') o += "\\\\";
    o += c;
  }
  return o;
}

std::string find_gnuplot(const std::string& hint) {
  std::vector<std::string> cands;
  if (!hint.empty()) return access(hint.c_str(), X_OK) == 0 ? hint : "";
  if (const char* e = std::getenv("AREABENCH_GNUPLOT")) return access(e, X_OK) == 0 ? e : "";
  if (const char* p = std::getenv("PATH")) {
    std::stringstream ss(p);
    std::string d;
    while (std::getline(ss, d, ':'))
      if (!d.empty()) cands.push_back(d + "/gnuplot");
  }
  cands.push_back("/usr/bin/gnuplot");
  for (const auto& c : cands)
    if (access(c.c_str(), X_OK) == 0) return c;
  return "";
}

namespace {

namespace fs = std::filesystem;

// The checks before anything is written: gnuplot found, runs present, --figures known, the output
// folder a writable folder (made when missing). Returns the folder's absolute path.
std::string prepare(const std::vector<StoredRun>& runs, const ReportOptions& o, std::string& gnuplot) {
  gnuplot = find_gnuplot(o.gnuplot);
  if (gnuplot.empty())
    throw std::runtime_error("gnuplot not found (needed for the report figures); install it with `apt-get install gnuplot-nox`");
  if (runs.empty()) throw std::invalid_argument("the results database holds no runs: nothing to report");
  if (o.figures != "summary" && o.figures != "all")
    throw std::invalid_argument("report --figures '" + o.figures + "': expected summary or all");
  std::error_code ec;
  if (fs::exists(o.out_dir, ec) && !fs::is_directory(o.out_dir, ec))
    throw std::invalid_argument("report --out '" + o.out_dir + "': exists and is not a folder (expected a folder, new or existing)");
  fs::create_directories(o.out_dir, ec);
  if (ec) throw std::invalid_argument("report --out '" + o.out_dir + "': cannot create the folder: " + ec.message());
  if (access(o.out_dir.c_str(), W_OK) != 0) throw std::invalid_argument("report --out '" + o.out_dir + "': the folder is not writable");
  return fs::absolute(o.out_dir).string();
}

ReportDataOptions data_options(const ReportOptions& o) {
  ReportDataOptions d;
  d.report = &o;
  d.report_commit = build_commit();
  d.report_version = kVersion;
  d.report_date = now_utc_iso();
  d.report_load = load_average();
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  d.report_host = host;
  return d;
}

// The sections of report_sections.cpp (empty ones dropped), figure names as written.
std::vector<ReportSection> make_sections(ReportContext& ctx, const Plotter& P) {
  std::vector<ReportSection> out;
  for (const auto& make : extra_report_sections())
    for (auto& s : make(ctx)) {
      if (s.figures.empty() && s.html.empty() && s.charts.empty()) continue;
      for (auto& f : s.figures) f.name = P.file(f.name);
      out.push_back(std::move(s));
    }
  return out;
}

// data.sections[]: what report.js draws into each section's chart container.
nlohmann::json sections_data(const std::vector<ReportSection>& sections) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& s : sections)
    if (!s.charts.empty()) out.push_back({{"id", s.id}, {"title", s.title}, {"charts", s.charts}});
  return out;
}

}  // namespace

ReportFiles write_report(const std::vector<StoredRun>& runs, const ReportOptions& o) {
  std::string gp;
  const std::string dir = prepare(runs, o, gp);
  Plotter P(gp, dir, o.on_figure);
  const Comparison C = compare(runs, o.compare);
  const Significance S = significance(C, runs);
  const std::map<std::string, SolverStyle> styles = solver_styles(C.solvers);
  const GroupKeys keys = group_keys(C, runs, o.family_figures);
  std::map<std::string, std::vector<ReportFigure>> group_figs;
  if (o.figures == "all") group_figs = group_print_figures(runs, C, keys, styles, P);  // report_figures.cpp
  nlohmann::json data = report_data(runs, C, S, keys, styles, group_figs, data_options(o));

  ReportPage page;
  page.dir = dir;
  page.database = o.database;
  page.runs = runs.size();
  page.comparison = &C;
  for (const auto& p : data["problems"])
    for (auto f : problem_print_figures(p, P, styles)) {
      f.name = P.file(f.name);
      page.print_figures.push_back(std::move(f));
    }
  std::set<std::pair<std::string, std::string>> drawn;
  for (size_t gi = 0; gi < C.groups.size(); ++gi)
    if (keys.drawn[gi]) drawn.insert({C.groups[gi].instance_hash, C.groups[gi].problem});
  ReportContext ctx{runs, C, P, [&](const std::string& s) { return styles.count(s) ? styles.at(s).color : std::string("#000000"); },
                    &S, &drawn};
  page.sections = make_sections(ctx, P);
  for (const auto& s : page.sections)
    if (!s.charts.empty()) page.print_figures.insert(page.print_figures.end(), s.figures.begin(), s.figures.end());
  data["sections"] = sections_data(page.sections);
  page.data = &data;

  // The page: assets, the data file, index.html, summary.md, leaderboard.json.
  write_report_assets(dir);
  write_text_file((fs::path(dir) / "data" / "report-data.js").string(),
                  "// Written by areabench report; schema: bench/runner/README.md (Report data).\nwindow.AREABENCH_REPORT = " +
                      data.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + ";\n");
  write_text_file((fs::path(dir) / "leaderboard.json").string(),
                  leaderboard_only(data).dump(1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
  ReportFiles files;
  write_page(page, files.html, files.markdown);
  for (const auto& f : page.print_figures) files.figures.push_back(f.name);
  for (const auto& s : page.sections)
    if (s.charts.empty())
      for (const auto& f : s.figures) files.figures.push_back(f.name);
  for (const auto& [id, figs] : group_figs)
    for (const auto& f : figs) files.figures.push_back(f.name);
  return files;
}

}  // namespace areabench::runner
