#include "areabench/runner/report.hpp"

#include "report_routing.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>

#include "areabench/instance.hpp"
#include "areabench/oa/svp_variance.hpp"

namespace areabench::runner {

namespace fs = std::filesystem;

namespace {

const char* kColors[] = {"#e41a1c", "#377eb8", "#4daf4a", "#984ea3", "#ff7f00", "#a65628", "#f781bf",
                         "#999999", "#000000", "#17becf", "#bcbd22", "#1f3a93"};
std::string color(size_t i) { return kColors[i % (sizeof kColors / sizeof kColors[0])]; }

std::string slug(const std::string& s) {
  std::string o;
  for (char c : s) o += std::isalnum(static_cast<unsigned char>(c)) || c == '-' ? c : '_';
  return o;
}
// A string inside a gnuplot double-quoted literal.
std::string gq(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (c == '_' || c == '^' || c == '{' || c == '}' || c == '@' || c == '&' || c == '~') o += "\\\\";
    o += c;
  }
  return o;
}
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
// Inline markdown of our tables: `code` spans.
std::string inline_md(const std::string& s) {
  std::string e = html_escape(s), o;
  bool code = false;
  for (char c : e) {
    if (c == '`') {
      o += code ? "</code>" : "<code>";
      code = !code;
    } else {
      o += c;
    }
  }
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
// The compare markdown (headings, paragraphs, pipe tables) as HTML.
std::string md_to_html(const std::string& md) {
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
    if (line.rfind("## ", 0) == 0) out << "<h3>" << inline_md(line.substr(3)) << "</h3>\n";
    else if (line.rfind("# ", 0) == 0) out << "<h2>" << inline_md(line.substr(2)) << "</h2>\n";
    else if (!line.empty()) out << "<p>" << inline_md(line) << "</p>\n";
  }
  if (table) out << "</table>\n";
  return out.str();
}

struct Figure {
  std::string name, title, caption;
};

class Plotter {
 public:
  Plotter(std::string gnuplot, std::string dir) : gnuplot_(std::move(gnuplot)), dir_(std::move(dir)) {
    fs::create_directories(fs::path(dir_) / "data");
  }
  std::string data(const std::string& name, const std::string& content) {
    const std::string rel = "data/" + name;
    std::ofstream f(fs::path(dir_) / rel);
    f << content;
    return rel;
  }
  // Renders `body` (gnuplot commands, run in dir_) to NAME.svg and NAME.png.
  void render(const std::string& name, int w, int h, const std::string& body) {
    std::ostringstream s;
    s << "set encoding utf8\n";
    s << "set terminal svg size " << w << "," << h << " dynamic enhanced font 'Helvetica,12' background '#ffffff'\n";
    s << "set output '" << name << ".svg'\n" << body << "\nunset multiplot\nset output\nreset\n";
    s << "set terminal pngcairo size " << w << "," << h << " enhanced font 'Helvetica,10' background '#ffffff'\n";
    s << "set output '" << name << ".png'\n" << body << "\nunset multiplot\nset output\n";
    const std::string script = data(name + ".gp", s.str());
    const std::string cmd = "cd '" + dir_ + "' && '" + gnuplot_ + "' '" + script + "' > 'data/" + name + ".log' 2>&1";
    const int rc = std::system(cmd.c_str());
    if (rc != 0 || !fs::exists(fs::path(dir_) / (name + ".svg")) || !fs::exists(fs::path(dir_) / (name + ".png")))
      throw std::runtime_error("gnuplot failed on figure '" + name + "' (script " + dir_ + "/" + script + ", log " + dir_ +
                               "/data/" + name + ".log)");
  }

 private:
  std::string gnuplot_, dir_;
};

const char* kPalette = "set palette defined (0 '#30123b', 1 '#4686fb', 2 '#1be5b5', 3 '#a4fc3c', 4 '#fbb938', 5 '#e4460a', 6 '#7a0403')\n";

double paths_number(const std::string& s) {
  if (s.empty()) return std::nan("");
  return std::strtod(s.c_str(), nullptr);  // exact digits; double is enough for a log axis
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

ReportFiles write_report(const std::vector<StoredRun>& runs, const ReportOptions& o) {
  const std::string gp = find_gnuplot(o.gnuplot);
  if (gp.empty())
    throw std::runtime_error("gnuplot not found (needed for the report figures); install it with `apt-get install gnuplot-nox`");
  if (runs.empty()) throw std::invalid_argument("the results database holds no runs: nothing to report");
  fs::create_directories(o.out_dir);
  const std::string dir = fs::absolute(o.out_dir).string();
  Plotter P(gp, dir);
  const Comparison C = compare(runs, o.compare);
  std::map<std::string, size_t> solver_color;
  for (size_t i = 0; i < C.solvers.size(); ++i) solver_color[C.solvers[i]] = i;

  std::vector<std::pair<std::string, std::vector<Figure>>> sections;  // section title -> figures

  // Per group: σ maps, objective bars, anytime curves.
  for (size_t gi = 0; gi < C.groups.size(); ++gi) {
    const CompareGroup& G = C.groups[gi];
    std::vector<const StoredRun*> M;
    for (const auto& r : runs)
      if (r.instance == G.instance && r.problem == G.problem) M.push_back(&r);
    if (M.empty()) continue;
    std::vector<Figure> figs;
    const std::string base = slug(G.instance + "-" + G.problem);
    // Best run with a path per solver.
    std::map<std::string, const StoredRun*> best;
    for (const auto* r : M) {
      if (!r->has_value || r->path_m.empty()) continue;
      auto& b = best[r->solver];
      if (!b || (G.sense == "min" ? r->value < b->value : r->value > b->value)) b = r;
    }

    std::unique_ptr<Instance> inst;
    try {
      inst = std::make_unique<Instance>(parse_instance(M.front()->instance_json, M.front()->instance_source));
    } catch (const std::exception&) {
      try {
        inst = std::make_unique<Instance>(load_instance(M.front()->instance_source));
      } catch (const std::exception&) {
      }
    }
    if (inst && !best.empty()) {
      const oa::SvpVarianceObjective obj(*inst);
      const auto& model = obj.model();
      const Field2D& S = inst->svp.sigma_m_s;
      const int nr = S.r.size(), nz = S.z.size();
      const double zshow = std::min(S.z.x.back(), std::max(1.5 * inst->auv.depth_max_m, inst->auv.depth_max_m + 20));
      auto grid_file = [&](const std::string& name, const Eigen::VectorXd* post) {
        std::vector<double> v(static_cast<size_t>(nr * nz), std::nan(""));
        for (int i = 0; i < model.size(); ++i) v[model.svp_grid_index(i)] = post ? (*post)[i] : model.sigma()[i];
        // One box per SVP point (centre, half widths to the neighbours' midpoints), σ in m/s.
        auto half = [](const Axis& a, int i, bool lower) {
          if (a.size() < 2) return 0.5;
          if (lower) return i > 0 ? 0.5 * (a.x[i] - a.x[i - 1]) : 0.5 * (a.x[1] - a.x[0]);
          return i + 1 < a.size() ? 0.5 * (a.x[i + 1] - a.x[i]) : 0.5 * (a.x[i] - a.x[i - 1]);
        };
        std::ostringstream d;
        for (int ir = 0; ir < nr; ++ir)
          for (int iz = 0; iz < nz; ++iz) {
            const double x = v[static_cast<size_t>(ir * nz + iz)];
            if (!std::isfinite(x)) continue;
            const double r0 = S.r.x[ir] - half(S.r, ir, true), r1 = S.r.x[ir] + half(S.r, ir, false);
            const double z0 = S.z.x[iz] - half(S.z, iz, true), z1 = S.z.x[iz] + half(S.z, iz, false);
            d << S.r.x[ir] << " " << S.z.x[iz] << " " << r0 << " " << r1 << " " << z0 << " " << z1 << " " << x << "\n";
          }
        return P.data(name, d.str());
      };
      std::ostringstream bathy;
      for (const auto& [r, z] : inst->section.bathymetry_m.pts)
        if (r <= inst->section.max_range_m + 1e-9) bathy << r << " " << z << "\n";
      const std::string bfile = P.data(base + "-seabed.dat", bathy.str());
      const double dr = inst->graph.stage_spacing_m;
      std::map<std::string, std::string> pfile;
      for (const auto& [s, r] : best) {
        std::ostringstream d;
        for (size_t k = 0; k < r->path_m.size(); ++k) d << k * dr << " " << r->path_m[k] << "\n";
        pfile[s] = P.data(base + "-path-" + slug(s) + ".dat", d.str());
      }
      const double smax = model.size() > 0 ? model.sigma().maxCoeff() : 1.0;
      const int panels = 1 + static_cast<int>(best.size());
      const int cols = panels > 1 ? 2 : 1, rows = (panels + cols - 1) / cols;
      std::ostringstream b;
      b << kPalette << "set style fill solid 1.0 noborder\n";
      b << "set xrange [0:" << inst->section.max_range_m << "]\nset yrange [" << zshow << ":0]\n";
      b << "set cbrange [0:" << smax << "]\nset cblabel 'σ (m/s)'\nset xlabel 'range r (m)'\nset ylabel 'depth z (m)'\n";
      b << "set multiplot layout " << rows << "," << cols << "\n";
      b << "set key outside right top samplen 2 font ',9' noenhanced\n";
      b << "set title 'prior σ, best path of every solver'\n";
      b << "plot '" << grid_file(base + "-sigma-prior.dat", nullptr) << "' u 1:2:3:4:5:6:7 w boxxyerror fc palette notitle, '" << bfile
        << "' u 1:2 w lines lw 3 lc rgb '#000000' title 'seabed'";
      for (const auto& [s, f] : pfile)
        b << ", '" << f << "' u 1:2 w linespoints lw 2 pt 7 ps 0.5 lc rgb '" << color(solver_color[s]) << "' title \"" << gq(s) << "\"";
      b << "\n";
      for (const auto& [s, r] : best) {
        Eigen::VectorXd post;
        try {
          post = obj.posterior_sigma(r->path_m);
        } catch (const std::exception&) {
          continue;
        }
        char t[256];
        std::snprintf(t, sizeof t, "posterior σ after %s (%s = %.4g %s)", s.c_str(), G.objective.c_str(), r->value, G.unit.c_str());
        b << "set title \"" << gq(t) << "\"\n";
        b << "plot '" << grid_file(base + "-sigma-post-" + slug(s) + ".dat", &post) << "' u 1:2:3:4:5:6:7 w boxxyerror fc palette notitle, '" << bfile
          << "' u 1:2 w lines lw 3 lc rgb '#000000' title 'seabed', '" << pfile[s] << "' u 1:2 w linespoints lw 2 pt 7 ps 0.5 lc rgb '"
          << color(solver_color[s]) << "' title \"" << gq(s) << "\"\n";
      }
      const std::string name = base + "-sigma";
      P.render(name, 1400, 330 * rows, b.str());
      figs.push_back({name, "Prior and posterior σ with the solvers' paths",
                      "Prediction-error standard deviation σ of the SVP (m/s) on the SVP grid in the water (thesis Fig. 9-12 "
                      "style): the prior from the instance, then the posterior after each solver's best path "
                      "(sqrt(σ² − UR_ii + Λc2), Eq. 5.9). Black: seabed."});
    }

    // Objective bars (mean ± sd), thesis Fig. 9-13 style.
    {
      std::ostringstream d;
      int n = 0;
      for (int ci : G.cells) {
        const auto& c = C.cells[ci];
        if (c.objectives.empty()) continue;
        d << '"' << c.solver << "\" " << c.objectives.front().mean << " " << c.objectives.front().sd << " "
          << std::stol(color(solver_color[c.solver]).substr(1), nullptr, 16) << "\n";
        ++n;
      }
      if (n > 0) {
        const std::string f = P.data(base + "-bars.dat", d.str());
        std::ostringstream b;
        b << "set style fill solid 0.8 border -1\nset boxwidth 0.7\nset xtics rotate by -30 left noenhanced\n";
        b << "set ylabel \"" << gq(G.objective + " (" + G.unit + ")") << "\"\nset xlabel 'solver'\n";
        b << "set title \"" << gq(G.instance + ": " + G.objective + " per solver, mean ± sd over runs") << "\"\n";
        b << "set key top left\nset grid ytics\nset yrange [0:*]\nset offsets 0.5,0.5,0,0\n";
        b << "plot '" << f << "' u 0:2:(0.7):4 w boxes lc rgb variable notitle, '' u 0:2:3:xtic(1) w yerrorbars lc rgb '#000000' pt 0 lw 1.5 title 'mean ± sd'\n";
        const std::string name = base + "-bars";
        P.render(name, 900, 520, b.str());
        figs.push_back({name, "Objective per solver", "Primary objective per solver (thesis Fig. 9-13 style), mean ± standard deviation over the runs with a solution."});
      }
    }

    // Anytime curves: gap of the best-so-far against time, repetition 0 of each solver.
    if (G.has_reference) {
      std::ostringstream b;
      b << "set logscale x\nset format x '10^{%L}'\nset xlabel 'time since the solve started (s)'\nset ylabel 'gap to the reference (%)'\n";
      b << "set title \"" << gq(G.instance + ": anytime best-so-far gap (repetition 0)") << "\"\nset key outside right top noenhanced\nset grid\nset yrange [0:*]\n";
      std::string plot;
      for (const auto& s : C.solvers) {
        const StoredRun* r0 = nullptr;
        for (const auto* r : M)
          if (r->solver == s && !r->progress.empty() && (!r0 || r->repetition < r0->repetition)) r0 = r;
        if (!r0) continue;
        std::ostringstream d;
        for (const auto& e : r0->progress) d << std::max(1e-6, e.elapsed_s) << " " << 100 * relative_gap(e.best_value, G.reference, G.sense) << "\n";
        d << std::max(1e-6, std::max(r0->wall_s, r0->progress.back().elapsed_s)) << " "
          << 100 * relative_gap(r0->progress.back().best_value, G.reference, G.sense) << "\n";
        const std::string f = P.data(base + "-anytime-" + slug(s) + ".dat", d.str());
        plot += std::string(plot.empty() ? "plot " : ", ") + "'" + f + "' u 1:2 w steps lw 2 lc rgb '" + color(solver_color[s]) +
                "' title \"" + gq(s) + "\", '" + f + "' u 1:2 w points pt 7 ps 0.5 lc rgb '" + color(solver_color[s]) + "' notitle";
      }
      if (!plot.empty()) {
        const std::string name = base + "-anytime";
        P.render(name, 900, 480, b.str() + plot + "\n");
        figs.push_back({name, "Anytime curves", "Gap of the incumbent to the reference value against time (progress table), first repetition of each solver; each curve ends at the run's wall time."});
      }
    }
    sections.emplace_back(G.instance + " / " + G.problem, figs);
  }

  // Summary figures.
  std::vector<Figure> summary;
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
    std::string plot;
    for (const auto& c : prof) {
      std::ostringstream d;
      d << 1 << " " << 0 << "\n";
      for (const auto& [x, y] : c.points) d << x << " " << y << "\n";
      d << xmax << " " << (c.points.empty() ? 0.0 : c.points.back().second) << "\n";
      const std::string f = P.data(name + "-" + slug(c.solver) + ".dat", d.str());
      plot += std::string(plot.empty() ? "plot " : ", ") + "'" + f + "' u 1:2 w steps lw 2 lc rgb '" + color(solver_color[c.solver]) +
              "' title \"" + gq(c.solver) + "\"";
    }
    P.render(name, 900, 480, b.str() + plot + "\n");
    summary.push_back({name, title, caption});
  };
  profile_fig("profile-quality", C.quality_profile, "τ (ratio to the best mean objective)", "Performance profile: solution quality",
              false, "Dolan-Moré profile of solution quality: share of (instance, problem) groups on which a solver's mean objective is within ratio τ of the best solver's (1 + |best − mean|/|best|).");
  char tcap[256];
  std::snprintf(tcap, sizeof tcap, "Dolan-Moré profile of wall time: share of groups solved (mean gap ≤ %.3g%%) within τ times the fastest solving solver's time.",
                100 * o.compare.solved_gap);
  profile_fig("profile-time", C.time_profile, "τ (ratio to the fastest solving solver wall time)", "Performance profile: wall time",
              true, tcap);
  {
    std::ostringstream b;
    b << "set logscale x\nset format x '10^{%L}'\nset xlabel 'time (s)'\nset ylabel 'share of (run, target) pairs reached'\nset yrange [0:1.05]\nset grid\n";
    b << "set key outside right top noenhanced\nset title 'ECDF of runtime to reach the target gaps'\n";
    double tmax = 1e-3, tmin = 1e9;
    for (const auto& c : C.ecdf)
      for (const auto& p : c.points) tmax = std::max(tmax, p.first), tmin = std::min(tmin, p.first);
    tmin = std::max(1e-6, std::min(tmin, tmax) / 2);
    std::string plot;
    for (const auto& c : C.ecdf) {
      std::ostringstream d;
      d << tmin << " 0\n";
      for (const auto& [x, y] : c.points) d << std::max(tmin, x) << " " << y << "\n";
      d << tmax * 2 << " " << (c.points.empty() ? 0.0 : c.points.back().second) << "\n";
      const std::string f = P.data("ecdf-" + slug(c.solver) + ".dat", d.str());
      plot += std::string(plot.empty() ? "plot " : ", ") + "'" + f + "' u 1:2 w steps lw 2 lc rgb '" + color(solver_color[c.solver]) +
              "' title \"" + gq(c.solver) + "\"";
    }
    P.render("ecdf", 900, 480, b.str() + "set xrange [" + std::to_string(tmin) + ":" + std::to_string(tmax * 2) + "]\n" + plot + "\n");
    std::string targets;
    for (double g : o.compare.target_gaps) targets += (targets.empty() ? "" : ", ") + std::to_string(100 * g).substr(0, 5) + "%";
    summary.push_back({"ecdf", "Runtime ECDF", "Share of (run, target gap) pairs whose best-so-far reached the target by time t, targets " + targets + "."});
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
      const std::string f = P.data("timing-" + slug(s) + ".dat", d.str());
      plot += std::string(plot.empty() ? "plot " : ", ") + "'" + f + "' u 1:2 w linespoints lw 1.5 pt 7 lc rgb '" +
              color(solver_color[s]) + "' title \"" + gq(s) + "\"";
    }
    if (!plot.empty()) {
      P.render("timing", 900, 480, b.str() + plot + "\n");
      summary.push_back({"timing", "Timing against problem size", "Mean wall time of each solver on each instance against the number of start-end paths of its graph (supported pairs)."});
    }
  }
  sections.insert(sections.begin(), {"Summary", summary});
  // Adaptive routing (report_routing.cpp).
  for (auto& rs : routing_sections(
           runs, [&](const std::string& n, const std::string& c) { return P.data(n, c); },
           [&](const std::string& n, int w, int h, const std::string& b) { P.render(n, w, h, b); })) {
    std::vector<Figure> figs;
    for (auto& f : rs.figures) figs.push_back({f.name, f.title, f.caption});
    sections.emplace_back(rs.title, figs);
  }

  // HTML and Markdown.
  ReportFiles files;
  const std::string md_tables = format_markdown(C);
  std::ostringstream html, md;
  html << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>areabench report</title>\n<style>"
          "body{font-family:Helvetica,Arial,sans-serif;max-width:1450px;margin:2em auto;padding:0 1em;color:#222}"
          "table{border-collapse:collapse;margin:1em 0;font-size:13px}td,th{border:1px solid #bbb;padding:3px 7px;text-align:right}"
          "th{background:#eee}td:first-child,th:first-child{text-align:left}figure{margin:1.5em 0}img{max-width:100%;border:1px solid #ddd}"
          "figcaption{font-size:13px;color:#444;max-width:1000px}code{font-size:12px}</style></head><body>\n"
          "<h1>areabench report</h1>\n";
  md << "# areabench report\n\nFigures: SVG and PNG beside this file; the HTML version is index.html.\n\n";
  for (const auto& [title, figs] : sections) {
    if (figs.empty()) continue;
    html << "<h2>" << html_escape(title) << "</h2>\n";
    md << "## Figures: " << title << "\n\n";
    for (const auto& f : figs) {
      html << "<figure><img src=\"" << f.name << ".svg\" alt=\"" << html_escape(f.title) << "\"><figcaption><b>" << html_escape(f.title)
           << ".</b> " << html_escape(f.caption) << " (<a href=\"" << f.name << ".png\">PNG</a>, <a href=\"" << f.name
           << ".svg\">SVG</a>)</figcaption></figure>\n";
      md << "![" << f.title << "](" << f.name << ".png)\n\n*" << f.title << ".* " << f.caption << "\n\n";
      files.figures.push_back(f.name);
    }
  }
  html << "<h2>Tables</h2>\n" << md_to_html(md_tables) << "</body></html>\n";
  md << md_tables;
  files.html = (fs::path(dir) / "index.html").string();
  files.markdown = (fs::path(dir) / "summary.md").string();
  std::ofstream(files.html) << html.str();
  std::ofstream(files.markdown) << md.str();
  return files;
}

}  // namespace areabench::runner
