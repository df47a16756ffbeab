#include "areabench/runner/report.hpp"

#include <unistd.h>

#include "gnuplot_run.hpp"
#include "report_assets.hpp"
#include "report_data.hpp"
#include "report_stats.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>

#include "areabench/fileio.hpp"
#include "areabench/instance.hpp"
#include "areabench/oa/svp_variance.hpp"
#include "areabench/params.hpp"
#include "areabench/tl/linear_tl.hpp"
#include "areabench/version.hpp"
#include "areabench/runner/context.hpp"
#include "areabench/runner/significance.hpp"
#include "report_text.hpp"
#include "report_yoyo.hpp"

namespace areabench::runner {

namespace fs = std::filesystem;
using json = nlohmann::json;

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

namespace {

std::string slug(const std::string& s) { return file_slug(s, '_'); }
std::string gq(const std::string& s) { return gnuplot_quote(s); }
// Key entries: the keys are noenhanced, so names go in plain (printed as written, no backslashes).
std::string kq(const std::string& s) { return gnuplot_plain_quote(s); }
// Text in a gnuplot data file column: double-quoted there, so no quotes or control characters.
std::string data_text(const std::string& s) {
  std::string o;
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    o += (u < 0x20 || u == 0x7f || c == '"') ? ' ' : c;
  }
  return o;
}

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
      const std::string id = "t-" + slug(line.substr(3));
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

}  // namespace

// A report file written whole or not at all (areabench/fileio.hpp: temporary beside it, fsync,
// rename). Throws InputError (exit 2) naming the file and the errno of the failing call.
void write_text_file(const std::string& path, const std::string& content) {
  write_file_atomic(path, content, "report --out");  // the output-path policy of areabench/fileio.hpp
}

namespace {

// Print figures: gnuplot to NAME.svg only (one vector format). A figure whose SVG is byte for byte
// one drawn before (e.g. the same yoyo tracks under three evaluators) is not kept twice: the file
// is removed and file(NAME) names the first one.
class Plotter : public ReportPlotter {
 public:
  Plotter(std::string gnuplot, std::string dir, std::function<void(const std::string&)> on_figure)
      : gnuplot_(std::move(gnuplot)), dir_(std::move(dir)), on_figure_(std::move(on_figure)) {
    fs::create_directories(fs::path(dir_) / "data");
  }
  // Names come from instance and solver names: a long one is cut and given a hash of the whole
  // name, so that every file stays within the file-name limit (255 bytes) and stays distinct.
  static std::string short_name(const std::string& name) {
    if (name.size() <= 120) return name;
    return name.substr(0, 100) + "-" + fmt::format("{:016x}", std::hash<std::string>{}(name));
  }
  std::string data(const std::string& name, const std::string& content) override {
    const std::string rel = "data/" + short_name(name);
    write_text_file((fs::path(dir_) / rel).string(), content);
    return rel;
  }
  void render(const std::string& full_name, int w, int h, const std::string& body) override {
    const std::string name = short_name(full_name);
    if (name != full_name) alias_[full_name] = name;
    if (on_figure_) on_figure_(name);
    std::ostringstream head;
    head << "set encoding utf8\n";
    head << "set terminal svg size " << w << "," << h << " dynamic enhanced font 'Helvetica,12' background '#ffffff'\n";
    const std::string tail = body + "\nunset multiplot\nset output\n";
    const std::string script = data(name + ".gp", head.str() + "set output '" + name + ".svg'\n" + tail);  // for re-plotting by hand
    const std::string log = (fs::path(dir_) / "data" / (name + ".log")).string();
    const fs::path svg = fs::path(dir_) / (name + ".svg");
    check_output_path(svg.string(), "report --out");  // before gnuplot's work
    std::string content;
    const int rc = run_gnuplot_svg(gnuplot_, dir_, head.str(), tail, log, &content);
    if (rc != 0)
      throw std::runtime_error("gnuplot failed on figure '" + name + "' (exit status " + std::to_string(rc) + "; script " +
                               dir_ + "/" + script + ", log " + log + ")");
    const auto [it, fresh] = by_content_.emplace(content, name);
    if (fresh) {
      write_text_file(svg.string(), content);
    } else {
      alias_[name] = it->second;
      alias_[full_name] = it->second;
    }
  }
  // The figure's file base name: NAME, or the earlier figure it duplicates.
  std::string file(const std::string& name) const {
    auto it = alias_.find(name);
    if (it == alias_.end()) return name;
    const auto again = alias_.find(it->second);  // a shortened name that duplicates an earlier figure
    return again == alias_.end() ? it->second : again->second;
  }

 private:
  std::string gnuplot_, dir_;
  std::map<std::string, std::string> by_content_;  // SVG text -> first figure name
  std::map<std::string, std::string> alias_;
  std::function<void(const std::string&)> on_figure_;
};

const char* kPalette = "set palette defined (0 '#30123b', 1 '#4686fb', 2 '#1be5b5', 3 '#a4fc3c', 4 '#fbb938', 5 '#e4460a', 6 '#7a0403')\n";

// Gaps on log axes: a gap of 0 (the reference itself) is drawn at this floor, in percent.
constexpr double kGapFloorPct = 1e-4;
double gap_pct_for_log(double gap) { return std::max(kGapFloorPct, 100 * gap); }

std::string num(double v, int digits = 4) {
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}

}  // namespace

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

// Per problem (all its groups), the print versions of the page's profiles and ECDFs, from the
// same curves the data file holds.
std::vector<ReportFigure> problem_print_figures(const json& problem, Plotter& P,
                                                const std::map<std::string, SolverStyle>& styles) {
  std::vector<ReportFigure> out;
  if (problem["curves"].empty()) return out;
  const json& c = problem["curves"][0];
  const std::string name = problem["name"].get<std::string>();
  const std::string slugged = file_slug(name, '_');
  auto steps = [&](const std::string& fig, const json& curves, double x0, double xscale, double x1) {
    std::string plot;
    for (const auto& cv : curves) {
      const std::string s = cv["solver"].get<std::string>();
      std::ostringstream d;
      d << x0 << " 0\n";
      double last = 0;
      for (const auto& p : cv["points"]) {
        if (!p[0].is_number() || !p[1].is_number()) continue;
        d << std::max(x0, xscale * p[0].get<double>()) << " " << p[1].get<double>() << "\n";
        last = p[1].get<double>();
      }
      d << x1 << " " << last << "\n";
      const std::string f = P.data(fig + "-" + file_slug(s, '_') + ".dat", d.str());
      const SolverStyle& st = styles.at(s);
      plot += std::string(plot.empty() ? "plot " : ", ") + "'" + f + "' u 1:2 w steps lw 2 lc rgb '" + st.color + "' dt " +
              std::to_string(st.gnuplot_dashtype()) + " title \"" + kq(s) + "\"";
    }
    return plot;
  };
  auto xmax_of = [](const json& curves, double scale) {
    double m = 1;
    for (const auto& cv : curves)
      for (const auto& p : cv["points"])
        if (p[0].is_number()) m = std::max(m, scale * p[0].get<double>());
    return m;
  };
  auto fig = [&](const std::string& key, const std::string& title, const std::string& xlabel, bool logx, double x0,
                 double scale, const std::string& caption) {
    const json& curves = c[key];
    const double xmax = logx ? xmax_of(curves, scale) * 2 : 1 + (xmax_of(curves, scale) - 1) * 1.1 + 1e-3;
    const std::string figname = slugged + "-" + file_slug(key, '-');
    const std::string plot = steps(figname, curves, x0, scale, xmax);
    if (plot.empty()) return;
    std::ostringstream b;
    b << (logx ? "set logscale x\nset format x '10^{%L}'\n" : "") << "set xlabel \"" << gq(xlabel) << "\"\n"
      << "set ylabel 'share'\nset yrange [0:1.05]\nset xrange [" << x0 << ":" << xmax << "]\nset grid\n"
      << "set key outside right top noenhanced\nset title \"" << kq(title + " (" + name + ")") << "\" noenhanced\n";
    P.render(figname, 900, 480, b.str() + plot + "\n");
    out.push_back({figname, title + " (" + name + ")", caption});
  };
  fig("quality_profile", "Performance profile: solution quality", "τ (ratio to the best mean objective)", false, 1, 1,
      "Dolan-Moré profile over the " + name + " groups only: share of groups on which a solver's mean objective is within ratio τ of the best solver's.");
  fig("time_profile", "Performance profile: wall time", "τ (ratio to the fastest solving solver)", true, 1, 1,
      "Share of " + name + " groups solved (mean gap within the solved gap) within τ times the fastest solving solver's wall time.");
  fig("ecdf_evaluations", "Fixed target: ECDF over evaluations", "objective evaluations", true, 1, 1,
      "COCO-style runtime distribution over the " + name + " groups: share of (run, target) pairs whose best-so-far gap reached the target within x evaluations.");
  fig("ecdf_time", "Fixed target: ECDF over time", "wall time (s)", true, 1e-6, 1,
      "Share of (run, target) pairs of the " + name + " groups whose best-so-far gap reached the target by wall time t.");
  fig("final_gap", "Fixed budget: ECDF of the final gap", "final gap to the reference (%)", true, 1e-4, 100,
      "Share of the runs of each solver on the " + name + " groups whose final gap is at most x (a gap of 0 is drawn at 1e-4 %).");
  return out;
}

// Markdown text: characters that Markdown or HTML would read as markup are escaped, so a name
// such as "<script>" prints as written in summary.md.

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
         << (g["reference"].is_number() ? num(g["reference"].get<double>(), 8) : std::string("-"))
         << (g["proven_optimal"].get<bool>() ? " (proven)" : "") << " |";
      for (const auto& s : p["solvers"]) {
        const std::string sn = s.get<std::string>();
        if (!g["cells"].contains(sn)) {
          md << " |";
          continue;
        }
        const json& c = g["cells"][sn];
        const json gap = c.contains("gap_median") && c["gap_median"].is_number() ? c["gap_median"] : c["gap_mean"];
        std::string t = gap.is_number() ? num(100 * gap.get<double>(), 3) + " %" : std::string("no value");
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

}  // namespace

ReportFiles write_report(const std::vector<StoredRun>& runs, const ReportOptions& o) {
  const std::string gp = find_gnuplot(o.gnuplot);
  if (gp.empty())
    throw std::runtime_error("gnuplot not found (needed for the report figures); install it with `apt-get install gnuplot-nox`");
  if (runs.empty()) throw std::invalid_argument("the results database holds no runs: nothing to report");
  if (o.figures != "summary" && o.figures != "all")
    throw std::invalid_argument("report --figures '" + o.figures + "': expected summary or all");
  {
    std::error_code ec;
    if (fs::exists(o.out_dir, ec) && !fs::is_directory(o.out_dir, ec))
      throw std::invalid_argument("report --out '" + o.out_dir + "': exists and is not a folder (expected a folder, new or existing)");
    fs::create_directories(o.out_dir, ec);
    if (ec) throw std::invalid_argument("report --out '" + o.out_dir + "': cannot create the folder: " + ec.message());
    if (access(o.out_dir.c_str(), W_OK) != 0)
      throw std::invalid_argument("report --out '" + o.out_dir + "': the folder is not writable");
  }
  const std::string dir = fs::absolute(o.out_dir).string();
  Plotter P(gp, dir, o.on_figure);
  const Comparison C = compare(runs, o.compare);
  const Significance S = significance(C, runs);
  const std::map<std::string, SolverStyle> styles = solver_styles(C.solvers);
  auto color = [&](const std::string& s) { return styles.count(s) ? styles.at(s).color : std::string("#000000"); };
  auto dt = [&](const std::string& s) { return styles.count(s) ? styles.at(s).gnuplot_dashtype() : 1; };
  auto pt = [&](const std::string& s) { return styles.count(s) ? styles.at(s).gnuplot_pointtype() : 7; };
  const GroupKeys keys = group_keys(C, runs, o.family_figures);
  const bool all_figures = o.figures == "all";
  // File names from names and specs: one slug per distinct string, never shared.
  std::map<std::string, std::string> slug_of;
  std::set<std::string> slug_used;
  auto uslug = [&](const std::string& key, const std::string& readable) {
    auto it = slug_of.find(key);
    if (it != slug_of.end()) return it->second;
    std::string b = slug(readable), u = b;
    for (int k = 2; slug_used.count(u); ++k) u = b + "-" + std::to_string(k);
    slug_used.insert(u);
    return slug_of[key] = u;
  };
  auto sslug = [&](const std::string& solver) { return uslug("solver\n" + solver, solver); };

  // Print figures per drawn group (--figures all: maps, gaps, anytime; always: the yoyo grid).
  std::map<std::string, std::vector<ReportFigure>> group_figs;
  for (size_t gi = 0; gi < C.groups.size(); ++gi) {
    const CompareGroup& G = C.groups[gi];
    if (!keys.drawn[gi]) continue;
    std::vector<const StoredRun*> M;
    for (const auto& r : runs)
      if (r.instance_hash == G.instance_hash && r.problem == G.problem) M.push_back(&r);
    if (M.empty()) continue;
    const std::string base = uslug("group\n" + G.instance_hash + "\n" + G.problem, G.instance + "-" + G.problem);
    std::vector<ReportFigure>& figs = group_figs[keys.id[gi]];
    const std::string unit = typeset_unit(G.unit);
    // Best run with a path per solver.
    std::map<std::string, const StoredRun*> best;
    for (const auto* r : M) {
      if (!r->has_value || r->path_m.empty()) continue;
      auto& b = best[r->solver];
      if (!b || (G.sense == Sense::Minimize ? r->value < b->value : r->value > b->value)) b = r;
    }
    std::string primary = G.objective;  // the primary figure's name, e.g. svp_variance.reduction
    for (int ci : G.cells)
      if (!C.cells[ci].objectives.empty()) {
        primary = C.cells[ci].objectives.front().name;
        break;
      }

    const Instance* inst = M.front()->parsed.get();  // parsed once by load_runs(); null only for hand-made runs
    std::ostringstream bathy;
    if (inst)
      for (const auto& [r, z] : inst->section.bathymetry_m.pts)
        if (r <= inst->section.max_range_m + 1e-9) bathy << r << " " << z << "\n";
    const std::string bfile = P.data(base + "-seabed.dat", bathy.str());
    std::map<std::string, std::string> pfile;
    if (inst) {
      const double dr = inst->graph.stage_spacing_m;
      for (const auto& [s, r] : best) {
        std::ostringstream d;
        for (size_t k = 0; k < r->path_m.size(); ++k) d << k * dr << " " << r->path_m[k] << "\n";
        pfile[s] = P.data(base + "-path-" + sslug(s) + ".dat", d.str());
      }
    }
    // Multi-panel map: the prior, then the posterior after each solver's best path.
    // values(post) -> per-box rows "r z r0 r1 z0 z1 v"; returns "" when a panel cannot be made.
    auto map_figure = [&](const std::string& name, const std::string& what, const std::string& cblabel, double zshow,
                          const std::function<std::string(const std::string& file, const StoredRun* run)>& panel_data,
                          const std::string& title, const std::string& caption) {
      const int panels = 1 + static_cast<int>(best.size());
      const int cols = panels > 1 ? 2 : 1, rows = (panels + cols - 1) / cols;
      std::ostringstream b;
      b << kPalette << "set style fill solid 1.0 noborder\n";
      b << "set xrange [0:" << inst->section.max_range_m << "]\nset yrange [" << zshow << ":0]\n";
      b << "set cbrange [0:*]\nset cblabel \"" << gq(cblabel) << "\"\nset xlabel 'range r (m)'\nset ylabel 'depth z (m)'\n";
      b << "set multiplot layout " << rows << "," << cols << "\n";
      b << "set key outside right top samplen 2 font ',9' noenhanced\n";
      const std::string prior = panel_data(name + "-prior.dat", nullptr);
      if (prior.empty()) return;
      b << "set title \"" << gq("prior " + what + ", best path of every solver") << "\"\n";
      b << "plot '" << prior << "' u 1:2:3:4:5:6:7 w boxxyerror fc palette notitle, '" << bfile
        << "' u 1:2 w lines lw 3 lc rgb '#000000' title 'seabed'";
      for (const auto& [s, f] : pfile)
        b << ", '" << f << "' u 1:2 w linespoints lw 2 pt " << pt(s) << " ps 0.5 lc rgb '" << color(s) << "' dt " << dt(s) << " title \"" << kq(s) << "\"";
      b << "\n";
      for (const auto& [s, r] : best) {
        const std::string post = panel_data(name + "-post-" + sslug(s) + ".dat", r);
        if (post.empty()) continue;
        b << "set title \"" << gq("posterior " + what + " after " + s + " (" + primary + " = " + num(r->value) + " " + unit + ")")
          << "\"\n";
        b << "plot '" << post << "' u 1:2:3:4:5:6:7 w boxxyerror fc palette notitle, '" << bfile
          << "' u 1:2 w lines lw 3 lc rgb '#000000' title 'seabed', '" << pfile[s] << "' u 1:2 w linespoints lw 2 pt 7 ps 0.5 lc rgb '"
          << color(s) << "' dt " << dt(s) << " title \"" << kq(s) << "\"\n";
      }
      P.render(name, 1400, 330 * rows, b.str());
      figs.push_back({name, title, caption});
    };

    if (all_figures && inst && !best.empty()) {
      const oa::SvpVarianceObjective obj(*inst);
      const auto& model = obj.model();
      const Field2D& S = inst->svp.sigma_m_s;
      const int nz = S.z.size();
      const double zshow = std::min(S.z.x.back(), std::max(1.5 * inst->auv.depth_max_m, inst->auv.depth_max_m + 20));
      auto sigma_panel = [&](const std::string& file, const StoredRun* run) -> std::string {
        Eigen::VectorXd v = model.sigma();
        if (run) {
          try {
            v = obj.posterior_sigma(run->path_m);
          } catch (const std::exception&) {
            return "";
          }
        }
        std::ostringstream d;
        for (int i = 0; i < model.size(); ++i) {
          const int gidx = model.svp_grid_index(i), ir = gidx / nz, iz = gidx % nz;
          d << S.r.x[ir] << " " << S.z.x[iz] << " " << S.r.x[ir] - half_width(S.r.x, ir, true) << " "
            << S.r.x[ir] + half_width(S.r.x, ir, false) << " " << S.z.x[iz] - half_width(S.z.x, iz, true) << " "
            << S.z.x[iz] + half_width(S.z.x, iz, false) << " " << v[i] << "\n";
        }
        return P.data(file, d.str());
      };
      map_figure(base + "-sigma", "σ", "σ (m/s)", zshow, sigma_panel, "Prior and posterior σ with the solvers' paths",
                 "Prediction-error standard deviation σ of the SVP (m/s) on the SVP grid in the water (thesis Fig. 9-12 "
                 "style): the prior from the instance, then the posterior after each solver's best path "
                 "(√(σ² − UR_ii + Λc2), Eq. 5.9). Black: seabed.");

      // var(TLr) maps of the linear-TL problem (Eq. 5.29): diag(A Λc Aᵀ), prior and posterior.
      if (G.problem == "linear_tl_path") {
        try {
          const tl::LinearTlObjective lt(*inst, tl::jacobian_options(Params("linear_tl", tl::jacobian_param_specs(), {})));
          const tl::TlGrid& T = lt.setup().grid;
          const double tz = T.depths_m.empty() ? zshow : std::max(zshow, T.depths_m.back());
          auto tl_panel = [&](const std::string& file, const StoredRun* run) -> std::string {
            Eigen::VectorXd v;
            try {
              v = run ? lt.posterior_variance_map(run->path_m) : lt.prior_variance_map();
            } catch (const std::exception&) {
              return "";
            }
            std::ostringstream d;
            for (int q = 0; q < T.size(); ++q) {
              const size_t ir = static_cast<size_t>(T.range_index[q]), iz = static_cast<size_t>(T.depth_index[q]);
              d << T.range(q) << " " << T.depth(q) << " " << T.range(q) - half_width(T.ranges_m, ir, true) << " "
                << T.range(q) + half_width(T.ranges_m, ir, false) << " " << T.depth(q) - half_width(T.depths_m, iz, true) << " "
                << T.depth(q) + half_width(T.depths_m, iz, false) << " " << v[q] << "\n";
            }
            return P.data(file, d.str());
          };
          map_figure(base + "-vartl", "var(TLr)", "var(TLr) (dB²)", tz, tl_panel, "Prior and posterior var(TLr) with the solvers' paths",
                     "Linearised variance of the range-averaged transmission loss TLr (dB²) on the TL grid (thesis Fig. 5-6 "
                     "style): diag(A Λc(−) Aᵀ) a priori, then diag(A Λc(+) Aᵀ) after each solver's best path (Eq. 5.29), "
                     "with A = ∂TLr/∂c by the tangent-linear PE.");
        } catch (const std::exception& e) {
          std::fprintf(stderr, "report: no var(TLr) print figure for %s: %s\n", G.instance.c_str(), e.what());
        }
      }
    }

    // Gap to the reference per solver, log axis (bars from zero would hide 0.1 % differences).
    if (all_figures && G.has_reference) {
      std::ostringstream d;
      int n = 0;
      for (int ci : G.cells) {
        const auto& c = C.cells[ci];
        if (!std::isfinite(c.gap_mean)) continue;
        d << '"' << data_text(c.solver) << "\" " << gap_pct_for_log(c.gap_mean) << " " << gap_pct_for_log(c.gap_best) << " "
          << std::stol(color(c.solver).substr(1), nullptr, 16) << " \"" << num(100 * c.gap_mean, 3) << " %\"\n";
        ++n;
      }
      if (n > 0) {
        const std::string f = P.data(base + "-gap.dat", d.str());
        std::ostringstream b;
        b << "set style fill solid 0.8 border -1\nset boxwidth 0.7\nset xtics rotate by -30 left noenhanced\n";
        b << "set logscale y\nset format y '10^{%L}'\nset yrange [" << kGapFloorPct / 2 << ":*]\n";
        b << "set ylabel \"" << gq("gap of " + primary + " to the reference (%), log scale") << "\"\nset xlabel 'solver'\n";
        b << "set title \"" << gq(G.instance + ": mean gap per solver (bars), best run (points)") << "\"\n";
        b << "set key top left\nset grid ytics\nset offsets 0.5,0.5,0,0\n";
        b << "plot '" << f << "' u 0:2:(0.7):4:xtic(1) w boxes lc rgb variable notitle, '' u 0:3 w points pt 7 ps 1 lc rgb '#000000' "
          << "title 'best run', '' u 0:2:5 w labels offset 0,0.8 font ',9' notitle\n";
        const std::string name = base + "-gap";
        P.render(name, 900, 520, b.str());
        figs.push_back({name, "Gap to the reference per solver",
                        "Mean gap of the primary objective (" + primary + ", " + unit + ") to the group's reference (" +
                            G.reference_source + " = " + num(G.reference, 10) + " " + unit +
                            ") over the runs with a solution, on a log axis; a gap of 0 (the reference) is drawn at " +
                            num(kGapFloorPct) + " %. Points: the best run." +
                            (G.has_bound ? " A proven " + std::string(G.sense == Sense::Minimize ? "lower" : "upper") +
                                               " bound on the graph-path optimum is " + num(G.bound, 10) + " " + unit + " (" +
                                               G.bound_source + "): the reference is within " + num(100 * G.reference_gap_to_bound, 3) +
                                               " % of the optimum."
                                         : std::string())});
      }
    }

    // Anytime curves: median and interquartile band of the best-so-far gap over the repetitions.
    if (all_figures && G.has_reference) {
      double tmin = std::numeric_limits<double>::infinity(), tmax = 0;
      for (const auto* r : M)
        if (!r->progress.empty()) {
          tmin = std::min(tmin, std::max(1e-6, r->progress.front().elapsed_s));
          tmax = std::max({tmax, r->wall_s, r->progress.back().elapsed_s});
        }
      if (std::isfinite(tmin) && tmax > 0) {
        tmax = std::max(tmax, tmin * 1.01);
        constexpr int kSteps = 80;
        std::string plot;
        int reps_max = 0;
        for (const auto& s : C.solvers) {
          std::vector<const StoredRun*> R;
          for (const auto* r : M)
            if (r->solver == s && r->status != SolveStatus::Unsupported && (!r->progress.empty() || r->has_value)) R.push_back(r);
          if (R.empty()) continue;
          reps_max = std::max(reps_max, static_cast<int>(R.size()));
          std::ostringstream band, med;
          for (int k = 0; k <= kSteps; ++k) {
            const double t = tmin * std::pow(tmax / tmin, static_cast<double>(k) / kSteps);
            std::vector<double> gaps;
            for (const auto* r : R) {
              double g = std::numeric_limits<double>::infinity();  // no solution yet: worst
              for (const auto& e : r->progress)
                if (e.elapsed_s <= t) g = relative_gap(e.best_value, G.reference, G.sense);
              gaps.push_back(g);
            }
            std::sort(gaps.begin(), gaps.end());
            const double q1 = quantile(gaps, 0.25), q2 = quantile(gaps, 0.5), q3 = quantile(gaps, 0.75);
            if (std::isfinite(q3)) band << t << " " << gap_pct_for_log(q1) << " " << gap_pct_for_log(q3) << "\n";
            if (std::isfinite(q2)) med << t << " " << gap_pct_for_log(q2) << "\n";
          }
          const std::string fb = P.data(base + "-anytime-band-" + sslug(s) + ".dat", band.str());
          const std::string fm = P.data(base + "-anytime-median-" + sslug(s) + ".dat", med.str());
          if (!band.str().empty())
            plot += std::string(plot.empty() ? "plot " : ", ") + "'" + fb + "' u 1:2:3 w filledcurves fc rgb '" + color(s) +
                    "' fs transparent solid 0.2 notitle";
          if (!med.str().empty())
            plot += std::string(plot.empty() ? "plot " : ", ") + "'" + fm + "' u 1:2 w lines lw 2 lc rgb '" + color(s) + "' dt " +
                    std::to_string(dt(s)) + " title \"" + kq(s + " (" + std::to_string(R.size()) + " runs)") + "\"";
        }
        if (!plot.empty()) {
          std::ostringstream b;
          b << "set logscale xy\nset format x '10^{%L}'\nset format y '10^{%L}'\nset xlabel 'time since the solve started (s)'\n";
          b << "set ylabel 'best-so-far gap to the reference (%)'\nset yrange [" << kGapFloorPct / 2 << ":*]\n";
          b << "set title \"" << gq(G.instance + ": anytime gap, median and quartiles over repetitions") << "\"\n";
          b << "set key outside right top noenhanced\nset grid\n";
          const std::string name = base + "-anytime";
          P.render(name, 900, 480, b.str() + plot + "\n");
          figs.push_back({name, "Anytime curves",
                          "Best-so-far gap to the reference against time (progress table): median (line) and interquartile "
                          "band (shaded) over the repetitions of each solver, on " + std::to_string(kSteps + 1) +
                              " log-spaced times; a run without a solution yet counts as the worst; a gap of 0 is drawn at " +
                              num(kGapFloorPct) + " %."});
        }
      }
    }
    // yoyo_params: f over the (p, gamma) grid and flown tracks (report_yoyo.cpp).
    for (const auto& f : yoyo_figures(
             M, inst, base, [&](const std::string& n, const std::string& c) { return P.data(n, c); },
             [&](const std::string& n, int w, int h, const std::string& b) { P.render(n, w, h, b); }))
      figs.push_back({f.name, f.title, f.caption});
  }
  for (auto& [id, figs] : group_figs)
    for (auto& f : figs) f.name = P.file(f.name);

  ReportDataOptions dopt;
  dopt.report = &o;
  dopt.report_commit = build_commit();
  dopt.report_version = kVersion;
  dopt.report_date = now_utc_iso();
  dopt.report_load = load_average();
  {
    char host[256] = {};
    gethostname(host, sizeof host - 1);
    dopt.report_host = host;
  }
  const json data = report_data(runs, C, S, keys, styles, group_figs, dopt);

  // Static sections: per-problem print figures, significance, extra sections.
  std::ostringstream stat_html, stat_md, nav_static;
  ReportFiles files;
  {
    stat_html << "<section id=\"print\"><h2>Print figures (SVG)</h2>\n<p class=\"summary\">The profiles and ECDFs above as "
                 "gnuplot SVG for papers, one set per problem; <code>report --figures all</code> adds each group's maps, gap "
                 "bars and anytime curves.</p>\n";
    stat_md << "## Print figures\n\n";
    for (const auto& p : data["problems"])
      for (const auto& f : problem_print_figures(p, P, styles)) {
        const std::string file = P.file(f.name) + ".svg";
        stat_html << figure_html(file, f.title, f.caption);
        stat_md << "![" << md_text(f.title) << "](" << file << ")\n\n*" << md_text(f.title) << ".* " << md_text(f.caption) << "\n\n";
        files.figures.push_back(P.file(f.name));
      }
    stat_html << "</section>\n";
    nav_static << "<li><a href=\"#print\">Print figures</a></li>\n";
  }
  {
    const StatsSection stats = significance_section(C, S, runs, gp, dir);  // report_stats.cpp
    stat_html << "<section id=\"significance\">" << stats.html << "</section>\n";
    stat_md << stats.markdown;
    files.figures.insert(files.figures.end(), stats.figures.begin(), stats.figures.end());
    nav_static << "<li><a href=\"#significance\">Significance</a></li>\n";
  }
  {
    ReportContext ctx{runs, C, P, color};
    for (const auto& make : extra_report_sections())
      for (auto& s : make(ctx)) {
        if (s.figures.empty() && s.html.empty()) continue;
        nav_static << "<li><a href=\"#" << s.id << "\">" << html_escape(s.title) << "</a></li>\n";
        stat_html << "<section class=\"extra\"><h2 id=\"" << s.id << "\">" << html_escape(s.title) << "</h2>\n" << s.html;
        stat_md << "## " << md_text(s.title) << "\n\n" << s.markdown;
        for (const auto& f : s.figures) {
          const std::string file = P.file(f.name) + ".svg";
          stat_html << figure_html(file, f.title, f.caption);
          stat_md << "![" << md_text(f.title) << "](" << file << ")\n\n*" << md_text(f.title) << ".* " << md_text(f.caption) << "\n\n";
          files.figures.push_back(P.file(f.name));
        }
        stat_html << "</section>\n";
      }
  }
  for (const auto& [id, figs] : group_figs)
    for (const auto& f : figs) files.figures.push_back(f.name);

  // The page: assets, the data file, index.html, summary.md, leaderboard.json.
  write_report_assets(dir);
  write_text_file((fs::path(dir) / "data" / "report-data.js").string(),
                  "// Written by areabench report; schema: bench/runner/README.md (Report data).\nwindow.AREABENCH_REPORT = " +
                      data.dump(-1, ' ', false, json::error_handler_t::replace) + ";\n");
  write_text_file((fs::path(dir) / "leaderboard.json").string(),
                  leaderboard_only(data).dump(1, ' ', false, json::error_handler_t::replace) + "\n");
  const std::string md_tables = format_markdown(C);
  std::vector<std::pair<std::string, std::string>> table_toc;
  const std::string tables_html = md_to_html(md_tables, table_toc);
  const json& prov = data["provenance"];
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
          "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"><title>areabench report</title>\n"
          "<link rel=\"stylesheet\" href=\"assets/report.css\">\n<script src=\"assets/echarts.min.js\"></script>\n"
          "<script src=\"data/report-data.js\"></script>\n</head><body>\n"
          "<nav id=\"nav\"><b>areabench report</b><div id=\"nav-dynamic\"></div><b>Details</b><ul>\n"
       << nav_static.str()
       << "<li><a href=\"#tables\">Tables</a></li>\n<li><a href=\"#provenance\">Provenance</a></li>\n</ul></nav>"
          "<button id=\"nav-toggle\" type=\"button\" aria-label=\"show or hide the navigation\">☰</button>\n<main>\n"
          "<header id=\"top\"><h1>areabench report</h1>\n<p class=\"prov-line\">"
       << runs.size() << " runs, " << C.groups.size() << " (instance, problem) groups, " << C.solvers.size()
       << " solver configurations; report written " << html_escape(prov["report_date"].get<std::string>()) << " by areabench "
       << html_escape(kVersion) << " commit <code>" << html_escape(std::string(build_commit()).substr(0, 12)) << "</code> on "
       << html_escape(prov["report_host"].get<std::string>()) << " (load " << html_escape(prov["report_load_avg"].get<std::string>())
       << ") from <code>" << html_escape(o.database.empty() ? std::string("the results database") : o.database)
       << "</code>; runs by commit(s) ";
  {
    std::set<std::string> commits;
    for (const auto& e : prov["experiments"]) commits.insert(e["commit"].get<std::string>().substr(0, 12));
    bool first = true;
    for (const auto& c : commits) html << (first ? "" : ", ") << "<code>" << html_escape(c) << "</code>", first = false;
    if (commits.empty()) html << "unknown";
  }
  html << " (<a href=\"#provenance\">provenance</a>).</p>\n";
  for (const auto& w : prov["warnings"]) html << "<p class=\"warning\">⚠ " << html_escape(w.get<std::string>()) << "</p>\n";
  html << "</header>\n<div id=\"leaderboards\"></div>\n<div id=\"charts\"></div>\n<section id=\"explorer\"></section>\n"
       << stat_html.str() << "<section id=\"tables\"><h2>Tables</h2><details><summary>Every comparison table of "
       << "<code>areabench compare</code> (" << table_toc.size() << " tables; click to open; columns sort)</summary>\n"
       << tables_html << "</details></section>\n<section id=\"provenance\"><h2>Provenance</h2>\n" << provenance_html(prov)
       << "</section>\n</main>\n<script src=\"assets/report.js\"></script>\n</body></html>\n";
  files.html = (fs::path(dir) / "index.html").string();
  files.markdown = (fs::path(dir) / "summary.md").string();
  std::ostringstream md;
  md << "# areabench report\n\n" << runs.size() << " runs, " << C.groups.size() << " groups; written "
     << md_text(prov["report_date"].get<std::string>()) << " by areabench " << kVersion << " commit "
     << md_text(build_commit()) << ". Figures: SVG beside this file; the interactive version is index.html.\n\n";
  for (const auto& w : prov["warnings"]) md << "**Warning:** " << md_text(w.get<std::string>()) << "\n\n";
  md << leaderboard_markdown(data) << stat_md.str() << md_tables;
  write_text_file(files.html, html.str());
  write_text_file(files.markdown, md.str());
  return files;
}

}  // namespace areabench::runner
