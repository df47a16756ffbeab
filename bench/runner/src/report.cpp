#include "areabench/runner/report.hpp"

#include <unistd.h>

#include "gnuplot_run.hpp"
#include "report_stats.hpp"

#include <algorithm>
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

const char* kColors[] = {"#e41a1c", "#377eb8", "#4daf4a", "#984ea3", "#ff7f00", "#a65628", "#f781bf",
                         "#999999", "#000000", "#17becf", "#bcbd22", "#1f3a93"};
std::string color_at(size_t i) { return kColors[i % (sizeof kColors / sizeof kColors[0])]; }

std::string slug(const std::string& s) { return file_slug(s, '_'); }
std::string gq(const std::string& s) { return gnuplot_quote(s); }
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
      if (!table) out << "<table>\n", table = true, header = true;
      auto cells = split_row(line);
      if (!cells.empty() && cells[0].find("---") != std::string::npos) continue;
      out << "<tr>";
      for (const auto& c : cells) out << (header ? "<th>" : "<td>") << inline_md(c) << (header ? "</th>" : "</td>");
      out << "</tr>\n";
      header = false;
      continue;
    }
    if (table) out << "</table>\n", table = false;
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
  if (table) out << "</table>\n";
  return out.str();
}

class Plotter : public ReportPlotter {
 public:
  Plotter(std::string gnuplot, std::string dir) : gnuplot_(std::move(gnuplot)), dir_(std::move(dir)) {
    fs::create_directories(fs::path(dir_) / "data");
  }
  std::string data(const std::string& name, const std::string& content) override {
    const std::string rel = "data/" + name;
    std::ofstream f(fs::path(dir_) / rel);
    f << content;
    return rel;
  }
  // Renders `body` (gnuplot commands, run in dir_) to NAME.svg and NAME.png.
  void render(const std::string& name, int w, int h, const std::string& body) override {
    std::ostringstream s;
    s << "set encoding utf8\n";
    s << "set terminal svg size " << w << "," << h << " dynamic enhanced font 'Helvetica,12' background '#ffffff'\n";
    s << "set output '" << name << ".svg'\n" << body << "\nunset multiplot\nset output\nreset\n";
    s << "set terminal pngcairo size " << w << "," << h << " enhanced font 'Helvetica,10' background '#ffffff'\n";
    s << "set output '" << name << ".png'\n" << body << "\nunset multiplot\nset output\n";
    const std::string script = data(name + ".gp", s.str());  // kept for re-plotting by hand
    const std::string log = (fs::path(dir_) / "data" / (name + ".log")).string();
    const int rc = run_gnuplot(gnuplot_, dir_, s.str(), log);
    if (rc != 0 || !fs::exists(fs::path(dir_) / (name + ".svg")) || !fs::exists(fs::path(dir_) / (name + ".png")))
      throw std::runtime_error("gnuplot failed on figure '" + name + "' (exit status " + std::to_string(rc) + "; script " +
                               dir_ + "/" + script + ", log " + log + ")");
  }

 private:
  std::string gnuplot_, dir_;
};

const char* kPalette = "set palette defined (0 '#30123b', 1 '#4686fb', 2 '#1be5b5', 3 '#a4fc3c', 4 '#fbb938', 5 '#e4460a', 6 '#7a0403')\n";

// Gaps on log axes: a gap of 0 (the reference itself) is drawn at this floor, in percent.
constexpr double kGapFloorPct = 1e-4;
double gap_pct_for_log(double gap) { return std::max(kGapFloorPct, 100 * gap); }

double paths_number(const std::string& s) {
  if (s.empty()) return std::nan("");
  return std::strtod(s.c_str(), nullptr);  // exact digits; double is enough for a log axis
}

std::string num(double v, int digits = 4) {
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}

// Half widths of the box around grid node i of an axis (to the neighbours' midpoints).
double half_width(const std::vector<double>& x, size_t i, bool lower) {
  if (x.size() < 2) return 0.5;
  if (lower) return i > 0 ? 0.5 * (x[i] - x[i - 1]) : 0.5 * (x[1] - x[0]);
  return i + 1 < x.size() ? 0.5 * (x[i + 1] - x[i]) : 0.5 * (x[i] - x[i - 1]);
}

// Quantile q in [0,1] of sorted values, linear between neighbours; +inf entries (no solution
// yet) sort last and make every quantile that touches them +inf.
double quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return std::nan("");
  const double pos = q * static_cast<double>(sorted.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos)), hi = std::min(sorted.size() - 1, lo + 1);
  const double frac = pos - static_cast<double>(lo);
  if (!std::isfinite(sorted[lo]) || (frac > 0 && !std::isfinite(sorted[hi]))) return std::numeric_limits<double>::infinity();
  return frac > 0 ? sorted[lo] + frac * (sorted[hi] - sorted[lo]) : sorted[lo];
}

// COCO-style targets: gap fractions 10^0, 10^-0.2, ..., 10^-6 (31 targets) and exactly 0.
std::vector<double> many_targets() {
  std::vector<double> t;
  for (int k = 0; k <= 30; ++k) t.push_back(std::pow(10.0, -k / 5.0));
  t.push_back(0.0);
  return t;
}

struct Section {
  std::string id, title, html;
  std::vector<ReportFigure> figures;
  std::string markdown;  // before the figures in summary.md (extra sections)
};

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

ReportFiles write_report(const std::vector<StoredRun>& runs, const ReportOptions& o) {
  const std::string gp = find_gnuplot(o.gnuplot);
  if (gp.empty())
    throw std::runtime_error("gnuplot not found (needed for the report figures); install it with `apt-get install gnuplot-nox`");
  if (runs.empty()) throw std::invalid_argument("the results database holds no runs: nothing to report");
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
  Plotter P(gp, dir);
  const Comparison C = compare(runs, o.compare);
  CompareOptions many = o.compare;
  many.target_gaps = many_targets();
  const Comparison CM = compare(runs, many);  // the ECDFs over many targets
  std::map<std::string, size_t> solver_color;
  for (size_t i = 0; i < C.solvers.size(); ++i) solver_color[C.solvers[i]] = i;
  auto color = [&](const std::string& s) { return color_at(solver_color.count(s) ? solver_color[s] : 0); };
  // File names from names and specs: one slug per distinct string, never shared (a figure of one
  // instance must not overwrite another's: "a b" and "a_b" both slug to a_b).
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

  std::vector<Section> sections;

  // --- Provenance ---------------------------------------------------------------------------
  {
    Section s{"provenance", "Provenance", "", {}, ""};
    std::set<long long> used;
    for (const auto& r : runs) used.insert(r.experiment_id);
    std::ostringstream h;
    h << "<p>Report written " << html_escape(now_utc_iso()) << " by areabench " << kVersion << " (commit <code>"
      << html_escape(build_commit()) << "</code>, " << html_escape(kBuildType) << ") from "
      << (o.database.empty() ? std::string("the results database") : "<code>" + html_escape(o.database) + "</code>") << ": "
      << runs.size() << " runs, " << C.groups.size() << " (instance, problem) groups, " << C.solvers.size()
      << " solver configurations.</p>\n";
    if (!o.experiments.empty()) {
      h << "<table class=\"prov\"><tr><th>experiment</th><th>suite</th><th>date (UTC)</th><th>commit of the binary</th>"
           "<th>build</th><th>host</th><th>CPU (cores)</th><th>jobs × ranks</th><th>command</th></tr>\n";
      for (const auto& e : o.experiments) {
        if (!used.count(e.id)) continue;
        h << "<tr><td>" << e.id << "</td><td>" << html_escape(e.suite) << " <code>" << html_escape(e.suite_file)
          << "</code> (seed " << e.suite_seed << ")</td><td>" << html_escape(e.date) << "</td><td><code title=\""
          << html_escape(e.git_commit) << "\">" << html_escape(e.git_commit.substr(0, 12)) << "</code></td><td>"
          << html_escape(e.build_type) << ", " << html_escape(e.compiler) << "</td><td>" << html_escape(e.host) << "</td><td>"
          << html_escape(e.cpu) << " (" << e.cores << ")</td><td>" << e.jobs << " × " << e.ranks << "</td><td><code>"
          << html_escape(e.command) << "</code></td></tr>\n";
      }
      h << "</table>\n";
    }
    s.html = h.str();
    sections.push_back(std::move(s));
  }

  // --- Per group --------------------------------------------------------------------------
  // Members of a generated family beyond the first o.family_figures per (family, problem) get no
  // section of their own: their numbers are in the tables, compare.csv and the significance
  // section (a 120-instance families suite would otherwise draw ~900 files, ~150 MB).
  std::map<std::pair<std::string, std::string>, int> family_groups, family_drawn;
  auto group_family = [&](const CompareGroup& G) {
    for (const auto& r : runs)
      if (r.instance_hash == G.instance_hash) return instance_family(r);
    return std::string("bundled");
  };
  for (const auto& G : C.groups) ++family_groups[{group_family(G), G.problem}];
  std::vector<Section> group_sections;
  for (size_t gi = 0; gi < C.groups.size(); ++gi) {
    const CompareGroup& G = C.groups[gi];
    std::vector<const StoredRun*> M;
    for (const auto& r : runs)
      if (r.instance_hash == G.instance_hash && r.problem == G.problem) M.push_back(&r);
    if (M.empty()) continue;
    const std::string family = group_family(G);
    std::string family_note;
    if (family != "bundled" && o.family_figures >= 0) {
      const std::pair<std::string, std::string> fk{family, G.problem};
      if (family_drawn[fk] >= o.family_figures) continue;
      if (++family_drawn[fk] == 1 && family_groups[fk] > o.family_figures)
        family_note = "<p>Family <code>" + html_escape(family) + "</code>: " + std::to_string(family_groups[fk]) +
                      " instances; the figures of the first " + std::to_string(o.family_figures) +
                      " are drawn (<code>report --family-figures N</code>), the others are in the tables, the "
                      "significance section and compare.csv.</p>\n";
    }
    const std::string base = uslug("group\n" + G.instance_hash + "\n" + G.problem, G.instance + "-" + G.problem);
    Section sec{"g-" + base, G.instance + " / " + G.problem, family_note, {}, ""};
    std::vector<ReportFigure>& figs = sec.figures;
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
        b << ", '" << f << "' u 1:2 w linespoints lw 2 pt 7 ps 0.5 lc rgb '" << color(s) << "' title \"" << gq(s) << "\"";
      b << "\n";
      for (const auto& [s, r] : best) {
        const std::string post = panel_data(name + "-post-" + sslug(s) + ".dat", r);
        if (post.empty()) continue;
        b << "set title \"" << gq("posterior " + what + " after " + s + " (" + primary + " = " + num(r->value) + " " + unit + ")")
          << "\"\n";
        b << "plot '" << post << "' u 1:2:3:4:5:6:7 w boxxyerror fc palette notitle, '" << bfile
          << "' u 1:2 w lines lw 3 lc rgb '#000000' title 'seabed', '" << pfile[s] << "' u 1:2 w linespoints lw 2 pt 7 ps 0.5 lc rgb '"
          << color(s) << "' title \"" << gq(s) << "\"\n";
      }
      P.render(name, 1400, 330 * rows, b.str());
      figs.push_back({name, title, caption});
    };

    if (inst && !best.empty()) {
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
          sec.html += "<p>var(TLr) maps unavailable: " + html_escape(e.what()) + "</p>\n";
        }
      }
    }

    // Gap to the reference per solver, log axis (bars from zero would hide 0.1 % differences).
    if (G.has_reference) {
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
    if (G.has_reference) {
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
            plot += std::string(plot.empty() ? "plot " : ", ") + "'" + fm + "' u 1:2 w lines lw 2 lc rgb '" + color(s) +
                    "' title \"" + gq(s + " (" + std::to_string(R.size()) + " runs)") + "\"";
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
    group_sections.push_back(std::move(sec));
  }

  // --- Summary figures ----------------------------------------------------------------------
  Section summary{"summary", "Summary", "", {}, ""};
  auto steps_plot = [&](const std::string& name, const std::vector<Curve1D>& curves, double x0, double x1) {
    std::string plot;
    for (const auto& c : curves) {
      std::ostringstream d;
      d << x0 << " " << 0 << "\n";
      for (const auto& [x, y] : c.points) d << std::max(x0, x) << " " << y << "\n";
      d << x1 << " " << (c.points.empty() ? 0.0 : c.points.back().second) << "\n";
      const std::string f = P.data(name + "-" + sslug(c.solver) + ".dat", d.str());
      plot += std::string(plot.empty() ? "plot " : ", ") + "'" + f + "' u 1:2 w steps lw 2 lc rgb '" + color(c.solver) +
              "' title \"" + gq(c.solver) + "\"";
    }
    return plot;
  };
  auto profile_fig = [&](const std::string& name, const std::vector<Curve1D>& prof, const std::string& xlabel,
                         const std::string& title, bool logx, const std::string& caption) {
    double xmax = 1;
    for (const auto& c : prof)
      for (const auto& p : c.points) xmax = std::max(xmax, p.first);
    xmax = logx ? xmax * 2 : 1 + (xmax - 1) * 1.1 + 1e-3;
    std::ostringstream b;
    b << (logx ? "set logscale x\nset format x '10^{%L}'\n" : "") << "set xlabel '" << xlabel << "'\nset ylabel 'share of problems ρ(τ)'\n";
    b << "set yrange [0:1.05]\nset xrange [1:" << xmax << "]\nset grid\nset key outside right top noenhanced\n";
    b << "set title '" << title << "'\n";
    const std::string plot = steps_plot(name, prof, 1, xmax);
    if (plot.empty()) return;
    P.render(name, 900, 480, b.str() + plot + "\n");
    summary.figures.push_back({name, title, caption});
  };
  profile_fig("profile-quality", C.quality_profile, "τ (ratio to the best mean objective)", "Performance profile: solution quality",
              false, "Dolan-Moré profile of solution quality: share of (instance, problem) groups on which a solver's mean objective is within ratio τ of the best solver's (1 + |best − mean|/|best|).");
  profile_fig("profile-time", C.time_profile, "τ (ratio to the fastest solving solver wall time)", "Performance profile: wall time",
              true, "Dolan-Moré profile of wall time: share of groups solved (mean gap ≤ " + num(100 * o.compare.solved_gap, 3) +
                        " %) within τ times the fastest solving solver's time.");
  const std::vector<double> targets = many_targets();
  const std::string target_text = std::to_string(targets.size()) + " targets: gaps 10⁰, 10^−0.2, …, 10⁻⁶ and exactly 0";
  // ECDF over evaluations (COCO style), as compare computes it (Comparison::ecdf_evaluations).
  {
    const std::vector<Curve1D>& curves = C.ecdf_evaluations;
    double emax = 1;
    for (const auto& c : curves)
      if (!c.points.empty()) emax = std::max(emax, c.points.back().first);
    const std::vector<double>& et = C.options.evaluation_targets;
    double tmax_gap = 0, tmin_gap = std::numeric_limits<double>::infinity();
    size_t zeros = 0;
    for (double t : et) {
      if (t > 0) tmax_gap = std::max(tmax_gap, t), tmin_gap = std::min(tmin_gap, t);
      else ++zeros;
    }
    const std::string eval_target_text = std::to_string(et.size()) + " targets: log-spaced gaps from " + num(100 * tmax_gap, 3) +
                                         " % down to " + num(100 * tmin_gap, 3) + " %" + (zeros ? " and exactly 0" : "");
    const std::string plot = steps_plot("ecdf-evals", curves, 1, emax * 2);
    if (!plot.empty()) {
      std::ostringstream b;
      b << "set logscale x\nset format x '10^{%L}'\nset xlabel 'objective evaluations'\nset ylabel 'share of (run, target) pairs reached'\n";
      b << "set yrange [0:1.05]\nset xrange [1:" << emax * 2 << "]\nset grid\nset key outside right top noenhanced\n";
      b << "set title 'ECDF of evaluations to reach the target gaps'\n";
      P.render("ecdf-evals", 900, 480, b.str() + plot + "\n");
      summary.figures.push_back({"ecdf-evals", "ECDF over evaluations",
                                 "COCO-style runtime distribution: share of (run, target) pairs whose best-so-far gap reached the "
                                 "target within x objective evaluations (counted inside the objective), over every group with a "
                                 "reference, " + eval_target_text + "."});
    }
  }
  {
    double tmax = 1e-3, tmin = 1e9;
    for (const auto& c : CM.ecdf)
      for (const auto& p : c.points) tmax = std::max(tmax, p.first), tmin = std::min(tmin, p.first);
    tmin = std::max(1e-6, std::min(tmin, tmax) / 2);
    const std::string plot = steps_plot("ecdf", CM.ecdf, tmin, tmax * 2);
    if (!plot.empty()) {
      std::ostringstream b;
      b << "set logscale x\nset format x '10^{%L}'\nset xlabel 'time (s)'\nset ylabel 'share of (run, target) pairs reached'\nset yrange [0:1.05]\nset grid\n";
      b << "set key outside right top noenhanced\nset title 'ECDF of wall time to reach the target gaps'\n";
      b << "set xrange [" << tmin << ":" << tmax * 2 << "]\n";
      P.render("ecdf", 900, 480, b.str() + plot + "\n");
      summary.figures.push_back({"ecdf", "ECDF over time",
                                 "Share of (run, target) pairs whose best-so-far gap reached the target by wall time t, " + target_text + "."});
    }
  }
  {
    std::ostringstream b;
    b << "set logscale xy\nset format x '10^{%L}'\nset format y '10^{%L}'\nset xlabel 'start-end paths in the graph'\nset ylabel 'mean wall time (s)'\nset grid\n";
    b << "set key outside right top noenhanced\nset title 'Wall time against problem size'\n";
    std::string plot;
    for (const auto& s : C.solvers) {
      std::vector<std::pair<double, double>> pts;
      for (const auto& G : C.groups)
        for (int ci : G.cells)
          if (C.cells[ci].solver == s && C.cells[ci].statuses.count("unsupported") == 0) {
            const double x = paths_number(G.paths);
            if (std::isfinite(x) && x > 0) pts.emplace_back(x, std::max(1e-6, C.cells[ci].wall_mean));
          }
      if (pts.empty()) continue;
      std::sort(pts.begin(), pts.end());
      std::ostringstream d;
      for (const auto& [x, y] : pts) d << x << " " << y << "\n";
      const std::string f = P.data("timing-" + sslug(s) + ".dat", d.str());
      plot += std::string(plot.empty() ? "plot " : ", ") + "'" + f + "' u 1:2 w linespoints lw 1.5 pt 7 lc rgb '" + color(s) +
              "' title \"" + gq(s) + "\"";
    }
    if (!plot.empty()) {
      P.render("timing", 900, 480, b.str() + plot + "\n");
      summary.figures.push_back({"timing", "Timing against problem size", "Mean wall time of each solver on each instance against the number of start-end paths of its graph (supported pairs)."});
    }
  }
  sections.push_back(std::move(summary));
  for (auto& s : group_sections) sections.push_back(std::move(s));

  // --- Extra sections (report_sections.cpp) -------------------------------------------------
  {
    ReportContext ctx{runs, C, P, color};
    for (const auto& make : extra_report_sections())
      for (auto& s : make(ctx)) sections.push_back({s.id, s.title, s.html, s.figures, s.markdown});
  }

  // --- HTML and Markdown --------------------------------------------------------------------
  ReportFiles files;
  const std::string md_tables = format_markdown(C);
  std::vector<std::pair<std::string, std::string>> table_toc;
  const std::string tables_html = md_to_html(md_tables, table_toc);
  std::ostringstream html, md, toc;
  html << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
          "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"><title>areabench report</title>\n<style>"
          "body{font-family:Helvetica,Arial,sans-serif;max-width:1200px;margin:2em auto;padding:0 1em;color:#222;line-height:1.4}"
          "nav{background:#f6f6f6;border:1px solid #ddd;padding:.5em 1em;font-size:14px}nav ul{margin:.3em 0;padding-left:1.2em}"
          "table{border-collapse:collapse;margin:1em 0;font-size:12px;max-width:100%}"
          "td,th{border:1px solid #bbb;padding:3px 6px;text-align:right;overflow-wrap:anywhere;vertical-align:top}"
          "th{background:#eee}td:first-child,th:first-child{text-align:left}table.prov td{text-align:left}"
          "figure{margin:1.5em 0}img{max-width:100%;height:auto;border:1px solid #ddd}"
          "figcaption{font-size:13px;color:#444;max-width:1000px}code{font-size:11px;overflow-wrap:anywhere}"
          "h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:2em}</style></head><body>\n"
          "<h1 id=\"top\">areabench report</h1>\n";
  toc << "<nav id=\"toc\"><b>Contents</b><ul>\n";
  md << "# areabench report\n\nFigures: SVG and PNG beside this file; the HTML version is index.html.\n\n";
  std::ostringstream body;
  for (const auto& s : sections) {
    if (s.figures.empty() && s.html.empty()) continue;
    toc << "<li><a href=\"#" << s.id << "\">" << html_escape(s.title) << "</a></li>\n";
    body << "<h2 id=\"" << s.id << "\">" << html_escape(s.title) << "</h2>\n" << s.html;
    md << "## " << s.title << "\n\n" << s.markdown;
    for (const auto& f : s.figures) {
      body << "<figure id=\"fig-" << f.name << "\"><img src=\"" << f.name << ".svg\" alt=\"" << html_escape(f.title)
           << "\"><figcaption><b>" << html_escape(f.title) << ".</b> " << html_escape(f.caption) << " (<a href=\"" << f.name
           << ".png\">PNG</a>, <a href=\"" << f.name << ".svg\">SVG</a>)</figcaption></figure>\n";
      md << "![" << f.title << "](" << f.name << ".png)\n\n*" << f.title << ".* " << f.caption << "\n\n";
      files.figures.push_back(f.name);
    }
  }
  const StatsSection stats = significance_section(C, runs, gp, dir);  // report_stats.cpp
  md << stats.markdown;
  files.figures.insert(files.figures.end(), stats.figures.begin(), stats.figures.end());
  toc << "<li><a href=\"#tables\">Tables</a><ul>\n";
  for (const auto& [id, title] : table_toc) toc << "<li><a href=\"#" << id << "\">" << inline_md(title) << "</a></li>\n";
  toc << "</ul></li></ul></nav>\n";
  html << toc.str() << body.str() << stats.html << "<h2 id=\"tables\">Tables</h2>\n" << tables_html
       << "<p><a href=\"#top\">Back to the top</a></p></body></html>\n";
  md << md_tables;
  files.html = (fs::path(dir) / "index.html").string();
  files.markdown = (fs::path(dir) / "summary.md").string();
  std::ofstream(files.html) << html.str();
  std::ofstream(files.markdown) << md.str();
  return files;
}

}  // namespace areabench::runner
