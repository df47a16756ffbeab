#include "report_page.hpp"

#include <filesystem>
#include <set>
#include <sstream>

#include "areabench/format.hpp"
#include "areabench/version.hpp"
#include "areabench/runner/context.hpp"
#include "report_plotter.hpp"
#include "report_text.hpp"

namespace areabench::runner {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

// Inline markdown of our tables: `code` spans; units typeset outside code.
std::string inline_md(const std::string& s) {
  std::string o, part;
  bool code = false;
  auto flush = [&] {
    o += code ? html_escape(part) : html_escape(typeset_unit(part));
    part.clear();
  };
  for (char c : s) {
    if (c == '`') {
      flush();
      o += code ? "</code>" : "<code>";
      code = !code;
    } else {
      part += c;
    }
  }
  flush();
  if (code) o += "</code>";
  return o;
}
std::vector<std::string> split_row(const std::string& line) {
  std::vector<std::string> cells;
  std::string cur;
  for (size_t i = 1; i < line.size(); ++i) {
    if (line[i] == '|') {
      size_t a = cur.find_first_not_of(' '), b = cur.find_last_not_of(' ');
      cells.push_back(a == std::string::npos ? "" : cur.substr(a, b - a + 1));
      cur.clear();
    } else {
      cur += line[i];
    }
  }
  return cells;
}
// The compare markdown (headings, paragraphs, pipe tables) as HTML; headings get anchors.
std::string md_to_html(const std::string& md, std::vector<std::pair<std::string, std::string>>& toc) {
  std::istringstream in(md);
  std::ostringstream out;
  std::string line;
  bool table = false, header = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] == '|') {
      if (!table) out << "<table class=\"static\">\n", table = true, header = true;
      auto cells = split_row(line);
      if (!cells.empty() && cells[0].find("---") != std::string::npos) continue;
      out << (header ? "<thead><tr>" : "<tr>");
      for (const auto& c : cells) out << (header ? "<th>" : "<td>") << inline_md(c) << (header ? "</th>" : "</td>");
      out << (header ? "</tr></thead><tbody>\n" : "</tr>\n");
      header = false;
      continue;
    }
    if (table) out << "</tbody></table>\n", table = false;
    if (line.rfind("## ", 0) == 0) {
      const std::string id = "t-" + file_slug(line.substr(3), '_');
      out << "<h3 id=\"" << id << "\">" << inline_md(line.substr(3)) << "</h3>\n";
      toc.emplace_back(id, line.substr(3));
    } else if (line.rfind("# ", 0) == 0) {
      out << "<p><b>" << inline_md(line.substr(2)) << "</b></p>\n";
    } else if (!line.empty()) {
      out << "<p>" << inline_md(line) << "</p>\n";
    }
  }
  if (table) out << "</tbody></table>\n";
  return out.str();
}

// The leaderboards in Markdown (summary.md): names through md_text, so a name such as "<script>"
// prints as written.
std::string leaderboard_markdown(const json& data) {
  std::ostringstream md;
  for (const auto& p : data["problems"]) {
    md << "## Leaderboard: " << md_text(p["name"].get<std::string>()) << "\n\n" << md_text(p["summary"].get<std::string>())
       << "\n\nCells: median gap to the reference (★ a run proved optimality; **bold**: best of the row).\n\n| instance | problem | reference |";
    for (const auto& s : p["solvers"]) md << " " << md_text(s.get<std::string>()) << " |";
    md << "\n|---|---|---:|";
    for (size_t i = 0; i < p["solvers"].size(); ++i) md << "---:|";
    md << "\n";
    for (const auto& id : p["rows"]) {
      const json& g = data["groups"][id.get<std::string>()];
      md << "| " << md_text(g["instance"].get<std::string>()) << " | " << md_text(g["problem"].get<std::string>()) << " | "
         << (g["reference"].is_number() ? areabench::num(g["reference"].get<double>(), 8) : std::string("-"))
         << (g["proven_optimal"].get<bool>() ? " (proven)" : "") << " |";
      for (const auto& s : p["solvers"]) {
        const std::string sn = s.get<std::string>();
        if (!g["cells"].contains(sn)) {
          md << " |";
          continue;
        }
        const json& c = g["cells"][sn];
        const json gap = c.contains("gap_median") && c["gap_median"].is_number() ? c["gap_median"] : c["gap_mean"];
        std::string t = gap.is_number() ? areabench::num(100 * gap.get<double>(), 3) + " %" : std::string("no value");
        if (c["optimal"].get<bool>()) t = "★ " + t;
        if (c["best"].get<bool>()) t = "**" + t + "**";
        md << " " << t << " |";
      }
      md << "\n";
    }
    md << "\n";
  }
  return md.str();
}

std::string provenance_html(const json& prov) {
  std::ostringstream h;
  h << "<table class=\"static prov\"><thead><tr><th>experiment</th><th>suite</th><th>date (UTC)</th><th>commit of the binary</th>"
       "<th>build</th><th>host</th><th>CPU (cores)</th><th>load average at start</th><th>jobs × ranks</th><th>command</th></tr></thead><tbody>\n";
  for (const auto& e : prov["experiments"]) {
    const std::string commit = e["commit"].get<std::string>();
    h << "<tr><td>" << e["id"].get<long long>() << "</td><td>" << html_escape(e["suite"].get<std::string>()) << " <code>"
      << html_escape(e["suite_file"].get<std::string>()) << "</code> (seed " << e["seed"].get<long long>() << ")</td><td>"
      << html_escape(e["date"].get<std::string>()) << "</td><td><code title=\"" << html_escape(commit) << "\">"
      << html_escape(commit.substr(0, 12)) << "</code></td><td>" << html_escape(e["build"].get<std::string>()) << ", "
      << html_escape(e["compiler"].get<std::string>()) << "</td><td>" << html_escape(e["host"].get<std::string>()) << "</td><td>"
      << html_escape(e["cpu"].get<std::string>()) << " (" << e["cores"].get<int>() << ")</td><td>"
      << html_escape(e["load_avg"].get<std::string>().empty() ? std::string("not recorded") : e["load_avg"].get<std::string>())
      << "</td><td>" << e["jobs"].get<int>() << " × " << e["ranks"].get<int>() << "</td><td><code>"
      << html_escape(e["command"].get<std::string>()) << "</code></td></tr>\n";
  }
  h << "</tbody></table>\n";
  return h.str();
}

std::string figure_html(const std::string& file, const std::string& title, const std::string& caption) {
  const std::string id = "fig-" + file.substr(0, file.size() - 4);  // NAME.svg -> fig-NAME
  return "<figure id=\"" + html_escape(id) + "\"><img src=\"" + html_escape(file) + "\" alt=\"" + html_escape(title) + "\" loading=\"lazy\"><figcaption><b>" +
         html_escape(title) + ".</b> " + html_escape(caption) + " (<a href=\"" + html_escape(file) + "\">SVG</a>)</figcaption></figure>\n";
}

std::string figures_markdown(const std::vector<ReportFigure>& figs) {
  std::string md;
  for (const auto& f : figs)
    md += "![" + md_text(f.title) + "](" + f.name + ".svg)\n\n*" + md_text(f.title) + ".* " + md_text(f.caption) + "\n\n";
  return md;
}

// The sections (significance, yoyo, routing, scaling, ...): a section with charts gets their
// container (drawn by report.js from data.sections[]), one without shows its figures inline.
void sections_html(const std::vector<ReportSection>& sections, std::ostringstream& html, std::ostringstream& nav,
                   std::ostringstream& md) {
  for (const auto& s : sections) {
    nav << "<li><a href=\"#" << s.id << "\">" << html_escape(s.title) << "</a></li>\n";
    html << "<section class=\"extra\"><h2 id=\"" << s.id << "\">" << html_escape(s.title) << "</h2>\n" << s.html;
    if (!s.charts.empty()) {
      html << "<div class=\"section-charts\" data-section=\"" << html_escape(s.id) << "\"></div>\n";
      if (!s.figures.empty()) html << "<p class=\"summary\">Print versions (SVG): <a href=\"#print\">Print figures</a>.</p>\n";
    } else {
      for (const auto& f : s.figures) html << figure_html(f.name + ".svg", f.title, f.caption);
    }
    html << "</section>\n";
    md << "## " << md_text(s.title) << "\n\n" << s.markdown << figures_markdown(s.figures);
  }
}

// The header line: runs, groups, solvers, the report's commit, host and load, the runs' commits.
std::string header_html(const ReportPage& page) {
  const json& prov = (*page.data)["provenance"];
  const Comparison& C = *page.comparison;
  std::ostringstream html;
  html << "<header id=\"top\"><h1>areabench report</h1>\n<p class=\"prov-line\">" << page.runs << " runs, " << C.groups.size()
       << " (instance, problem) groups, " << C.solvers.size() << " solver configurations; report written "
       << html_escape(prov["report_date"].get<std::string>()) << " by areabench " << html_escape(kVersion) << " commit <code>"
       << html_escape(std::string(build_commit()).substr(0, 12)) << "</code> on " << html_escape(prov["report_host"].get<std::string>())
       << " (load " << html_escape(prov["report_load_avg"].get<std::string>()) << ") from <code>"
       << html_escape(page.database.empty() ? std::string("the results database") : page.database) << "</code>; runs by commit(s) ";
  std::set<std::string> commits;
  for (const auto& e : prov["experiments"]) commits.insert(e["commit"].get<std::string>().substr(0, 12));
  bool first = true;
  for (const auto& c : commits) html << (first ? "" : ", ") << "<code>" << html_escape(c) << "</code>", first = false;
  if (commits.empty()) html << "unknown";
  html << " (<a href=\"#provenance\">provenance</a>).</p>\n";
  for (const auto& w : prov["warnings"]) html << "<p class=\"warning\">⚠ " << html_escape(w.get<std::string>()) << "</p>\n";
  html << "</header>\n";
  return html.str();
}

}  // namespace

void write_page(const ReportPage& page, std::string& html_path, std::string& markdown_path) {
  const json& data = *page.data;
  const json& prov = data["provenance"];
  std::ostringstream sec_html, nav, sec_md;
  sections_html(page.sections, sec_html, nav, sec_md);
  std::ostringstream print_html;
  print_html << "<section id=\"print\"><h2>Print figures (SVG)</h2>\n<p class=\"summary\">The charts above as gnuplot SVG "
                "for papers: per problem the profiles and ECDFs, then the sections' figures; <code>report --figures all</code> "
                "adds each group's maps, gap bars and anytime curves.</p>\n";
  for (const auto& f : page.print_figures) print_html << figure_html(f.name + ".svg", f.title, f.caption);
  print_html << "</section>\n";
  nav << "<li><a href=\"#print\">Print figures</a></li>\n";
  const std::string md_tables = format_markdown(*page.comparison);
  std::vector<std::pair<std::string, std::string>> table_toc;
  const std::string tables_html = md_to_html(md_tables, table_toc);
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
          "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"><title>areabench report</title>\n"
          "<link rel=\"stylesheet\" href=\"assets/report.css\">\n<script src=\"assets/echarts.min.js\"></script>\n"
          "<script src=\"data/report-data.js\"></script>\n</head><body>\n"
          "<nav id=\"nav\"><b>areabench report</b><div id=\"nav-dynamic\"></div><b>Details</b><ul>\n"
       << nav.str()
       << "<li><a href=\"#tables\">Tables</a></li>\n<li><a href=\"#provenance\">Provenance</a></li>\n</ul></nav>"
          "<button id=\"nav-toggle\" type=\"button\" aria-label=\"show or hide the navigation\">☰</button>\n<main>\n"
       << header_html(page) << "<div id=\"leaderboards\"></div>\n<div id=\"charts\"></div>\n<section id=\"explorer\"></section>\n"
       << sec_html.str() << print_html.str() << "<section id=\"tables\"><h2>Tables</h2><details><summary>Every comparison table of "
       << "<code>areabench compare</code> (" << table_toc.size() << " tables; click to open; columns sort)</summary>\n"
       << tables_html << "</details></section>\n<section id=\"provenance\"><h2>Provenance</h2>\n" << provenance_html(prov)
       << "</section>\n</main>\n<script src=\"assets/report.js\"></script>\n</body></html>\n";
  html_path = (fs::path(page.dir) / "index.html").string();
  markdown_path = (fs::path(page.dir) / "summary.md").string();
  std::ostringstream md;
  md << "# areabench report\n\n" << page.runs << " runs, " << page.comparison->groups.size() << " groups; written "
     << md_text(prov["report_date"].get<std::string>()) << " by areabench " << kVersion << " commit " << md_text(build_commit())
     << ". Figures: SVG beside this file; the interactive version is index.html.\n\n";
  for (const auto& w : prov["warnings"]) md << "**Warning:** " << md_text(w.get<std::string>()) << "\n\n";
  std::vector<ReportFigure> problem_figs;
  std::set<std::string> in_sections;
  for (const auto& s : page.sections)
    for (const auto& f : s.figures) in_sections.insert(f.name);
  for (const auto& f : page.print_figures)
    if (!in_sections.count(f.name)) problem_figs.push_back(f);
  md << leaderboard_markdown(data) << "## Print figures\n\n" << figures_markdown(problem_figs) << sec_md.str() << md_tables;
  write_text_file(html_path, html.str());
  write_text_file(markdown_path, md.str());
}

}  // namespace areabench::runner
