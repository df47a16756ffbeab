// The per-group print figures of `areabench report --figures all` (gnuplot SVG): each drawn
// (instance, problem) group's prior and posterior σ map (and var(TLr) for linear_tl_path) with
// every solver's best path, the gap bars and the anytime curves; and per problem the print
// versions of the page's profiles and ECDFs. The page draws the same numbers from the data file.
#include "report_figures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <sstream>

#include "areabench/format.hpp"
#include "areabench/instance.hpp"
#include "areabench/oa/svp_variance.hpp"
#include "areabench/params.hpp"
#include "areabench/tl/linear_tl.hpp"
#include "gnuplot_run.hpp"
#include "report_text.hpp"

namespace areabench::runner {

namespace {

using json = nlohmann::json;

const char* kPalette = "set palette defined (0 '#30123b', 1 '#4686fb', 2 '#1be5b5', 3 '#a4fc3c', 4 '#fbb938', 5 '#e4460a', 6 '#7a0403')\n";

// Gaps on log axes: a gap of 0 (the reference itself) is drawn at this floor, in percent.
constexpr double kGapFloorPct = 1e-4;
double gap_pct_for_log(double gap) { return std::max(kGapFloorPct, 100 * gap); }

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

// One drawn group's figures: its runs, the best run with a path per solver, the files shared by
// its panels (seabed, best paths).
struct GroupDraw {
  const Comparison& C;
  const CompareGroup& G;
  const std::vector<const StoredRun*>& M;
  const std::string base, primary, unit;
  const Instance* inst;  // parsed once by load_runs(); null only for hand-made runs
  const std::map<std::string, const StoredRun*>& best;
  Plotter& P;
  const std::map<std::string, SolverStyle>& styles;
  const std::function<std::string(const std::string&)>& sslug;
  std::vector<ReportFigure>& figs;
  std::string bfile;                         // seabed (r, z)
  std::map<std::string, std::string> pfile;  // solver -> best path (r, z)

  std::string color(const std::string& s) const { return styles.count(s) ? styles.at(s).color : std::string("#000000"); }
  int dt(const std::string& s) const { return styles.count(s) ? styles.at(s).gnuplot_dashtype() : 1; }
  int pt(const std::string& s) const { return styles.count(s) ? styles.at(s).gnuplot_pointtype() : 7; }

  void seabed_and_paths() {
    std::ostringstream bathy;
    for (const auto& [r, z] : inst->section.bathymetry_m.pts)
      if (r <= inst->section.max_range_m + 1e-9) bathy << r << " " << z << "\n";
    bfile = P.data(base + "-seabed.dat", bathy.str());
    const double dr = inst->graph.stage_spacing_m;
    for (const auto& [s, r] : best) {
      std::ostringstream d;
      for (size_t k = 0; k < r->path_m.size(); ++k) d << k * dr << " " << r->path_m[k] << "\n";
      pfile[s] = P.data(base + "-path-" + sslug(s) + ".dat", d.str());
    }
  }

  // Multi-panel map: the prior, then the posterior after each solver's best path.
  // panel_data(file, run) -> per-box rows "r z r0 r1 z0 z1 v"; "" when a panel cannot be made.
  void map_figure(const std::string& name, const std::string& what, const std::string& cblabel, double zshow,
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
      b << "set title \"" << gq("posterior " + what + " after " + s + " (" + primary + " = " + num(r->value, 4) + " " + unit + ")")
        << "\"\n";
      b << "plot '" << post << "' u 1:2:3:4:5:6:7 w boxxyerror fc palette notitle, '" << bfile
        << "' u 1:2 w lines lw 3 lc rgb '#000000' title 'seabed', '" << pfile[s] << "' u 1:2 w linespoints lw 2 pt 7 ps 0.5 lc rgb '"
        << color(s) << "' dt " << dt(s) << " title \"" << kq(s) << "\"\n";
    }
    P.render(name, 1400, 330 * rows, b.str());
    figs.push_back({name, title, caption});
  }

  // The σ map (Eq. 5.9) and, for linear_tl_path, the var(TLr) map (Eq. 5.29).
  void maps() {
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
  void gap_bars() {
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
                          num(kGapFloorPct, 4) + " %. Points: the best run." +
                          (G.has_bound ? " A proven " + std::string(G.sense == Sense::Minimize ? "lower" : "upper") +
                                             " bound on the graph-path optimum is " + num(G.bound, 10) + " " + unit + " (" +
                                             G.bound_source + "): the reference is within " + num(100 * G.reference_gap_to_bound, 3) +
                                             " % of the optimum."
                                       : std::string())});
    }
  }

  // Anytime curves: median and interquartile band of the best-so-far gap over the repetitions.
  void anytime() {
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
                            num(kGapFloorPct, 4) + " %."});
      }
    }
  }
};

}  // namespace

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

std::map<std::string, std::vector<ReportFigure>> group_print_figures(const std::vector<StoredRun>& runs, const Comparison& C,
                                                                     const GroupKeys& keys,
                                                                     const std::map<std::string, SolverStyle>& styles,
                                                                     Plotter& P) {
  // File names from names and specs: one slug per distinct string, never shared.
  std::map<std::string, std::string> slug_of;
  std::set<std::string> slug_used;
  auto uslug = [&](const std::string& key, const std::string& readable) {
    auto it = slug_of.find(key);
    if (it != slug_of.end()) return it->second;
    std::string b = file_slug(readable, '_'), u = b;
    for (int k = 2; slug_used.count(u); ++k) u = b + "-" + std::to_string(k);
    slug_used.insert(u);
    return slug_of[key] = u;
  };
  const std::function<std::string(const std::string&)> sslug = [&](const std::string& solver) {
    return uslug("solver\n" + solver, solver);
  };
  std::map<std::string, std::vector<ReportFigure>> group_figs;
  for (size_t gi = 0; gi < C.groups.size(); ++gi) {
    const CompareGroup& G = C.groups[gi];
    if (!keys.drawn[gi]) continue;
    std::vector<const StoredRun*> M;
    for (const auto& r : runs)
      if (r.instance_hash == G.instance_hash && r.problem == G.problem) M.push_back(&r);
    if (M.empty()) continue;
    std::map<std::string, const StoredRun*> best;  // best run with a path per solver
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
    const std::string base = uslug("group\n" + G.instance_hash + "\n" + G.problem, G.instance + "-" + G.problem);
    GroupDraw g{C, G, M, base, primary, typeset_unit(G.unit), M.front()->parsed.get(), best, P, styles, sslug,
                group_figs[keys.id[gi]], {}, {}};
    if (g.inst && !best.empty()) {
      g.seabed_and_paths();
      g.maps();
    }
    if (G.has_reference) {
      g.gap_bars();
      g.anytime();
    }
  }
  for (auto& [id, figs] : group_figs)
    for (auto& f : figs) f.name = P.file(f.name);
  return group_figs;
}

}  // namespace areabench::runner
