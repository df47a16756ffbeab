#include "report_yoyo.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "areabench/instance.hpp"
#include "areabench/runner/param_study.hpp"
#include "gnuplot_run.hpp"
#include "report_data.hpp"
#include "report_text.hpp"

namespace areabench::runner {

namespace {

using json = nlohmann::json;

const char* kPalette = "set palette defined (0 '#30123b', 1 '#4686fb', 2 '#1be5b5', 3 '#a4fc3c', 4 '#fbb938', 5 '#e4460a', 6 '#7a0403')\n";

std::string esc(const std::string& s) { return gnuplot_plain_quote(s); }  // noenhanced titles
json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// A box around each axis value; an axis of one value gets a box of 0.2 |x| (at least 1e-3) wide.
double half(const std::vector<double>& a, size_t i, bool lower) {
  return a.size() < 2 ? 0.5 * std::max(1e-3, std::abs(a[0]) * 0.2) : half_width(a, i, lower);
}

std::vector<double> axis(const std::vector<ScoredPoint>& pts, size_t k) {
  std::vector<double> v;
  for (const auto& q : pts) v.push_back(q.x[k]);
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

// One yoyo_params group: its runs, the grid run whose study has the most finite points (first
// repetition on ties), each solver's best run, the grid optimum.
struct YoyoGroup {
  std::vector<const StoredRun*> runs;
  const StoredRun* grid = nullptr;
  std::vector<ScoredPoint> points;  // the grid run's finite points (f finite, p finite, gamma finite)
  std::map<std::string, const StoredRun*> best;
  const ScoredPoint* optimum = nullptr;

  explicit YoyoGroup(std::vector<const StoredRun*> rs) : runs(std::move(rs)) {
    size_t grid_n = 0;
    for (const auto* r : runs) {
      size_t n = 0;
      for (const auto& q : r->study.points) n += std::isfinite(q.f);
      if (r->solver.rfind("grid", 0) == 0 && n > grid_n) grid = r, grid_n = n;
      if (!r->has_value || r->params.size() != 2) continue;
      auto& b = best[r->solver];
      if (!b || r->value < b->value) b = r;
    }
    if (grid)
      for (const auto& q : grid->study.points)
        if (q.x.size() == 2 && std::isfinite(q.f) && std::isfinite(q.x[0]) && std::isfinite(q.x[1])) points.push_back(q);
    for (const auto& q : points)
      if (!optimum || q.f < optimum->f) optimum = &q;
  }
};

// f over the grid: the page's chart (boxes with f, se and dse on hover; marks) and the print figure.
void grid_chart_and_figure(const YoyoGroup& Y, const Instance* inst, const std::string& base, ReportContext& ctx,
                           ReportSection& sec) {
  const std::vector<double> ps = axis(Y.points, 0), gs = axis(Y.points, 1);
  const std::string objective = Y.grid->objective, unit = Y.grid->unit;
  json cells = json::array(), info = json::array();
  std::ostringstream d, lab;
  for (const auto& q : Y.points) {
    const size_t i = static_cast<size_t>(std::lower_bound(ps.begin(), ps.end(), q.x[0]) - ps.begin());
    const size_t j = static_cast<size_t>(std::lower_bound(gs.begin(), gs.end(), q.x[1]) - gs.begin());
    const double x0 = ps[i] - half(ps, i, true), x1 = ps[i] + half(ps, i, false);
    const double y0 = gs[j] - half(gs, j, true), y1 = gs[j] + half(gs, j, false);
    cells.push_back({x0, x1, y0, y1, q.f});
    info.push_back({q.x[0], q.x[1], finite_or_null(q.se), finite_or_null(q.dse)});
    d << q.x[0] << " " << q.x[1] << " " << x0 << " " << x1 << " " << y0 << " " << y1 << " " << q.f << "\n";
    if (ps.size() * gs.size() <= 64) {
      const std::string t = std::isfinite(q.se) ? fmt::format("{:.4g}\\n±{:.2g}", q.f, q.se) : fmt::format("{:.4g}", q.f);
      lab << "set label \"" << t << "\" at " << q.x[0] << "," << q.x[1] << " center front font ',8' textcolor rgb '#ffffff'\n";
    }
  }
  json series = json::array();
  series.push_back({{"name", "grid optimum"}, {"type", "points"}, {"color", "#000000"}, {"symbol", "diamond"}, {"size", 16},
                    {"points", json::array({{Y.optimum->x[0], Y.optimum->x[1]}})}});
  std::ostringstream sv;
  for (const auto& [s, r] : Y.best) {
    sv << r->params[0] << " " << r->params[1] << " \"" << s << "\"\n";
    if (std::isfinite(r->params[1]))
      series.push_back({{"name", s}, {"solver", s}, {"type", "points"}, {"size", 11},
                        {"points", json::array({{r->params[0], r->params[1]}})}});
  }
  if (inst)
    series.push_back({{"name", fmt::format("empirical ({}, {:g})", inst->yoyo.empirical_p, inst->yoyo.empirical_gamma_per_s)},
                      {"type", "points"}, {"color", "#808080"}, {"symbol", "triangle"}, {"size", 13},
                      {"points", json::array({{inst->yoyo.empirical_p, inst->yoyo.empirical_gamma_per_s}})}});
  const std::string title = "Yoyo parameters: f over the (p, γ) grid";
  const std::string cap = fmt::format(
      "f(p, γ) over the grid (thesis Fig. 9-18/9-19 style), as recorded by the {} run with the shared yoyo objective ({}, {}; "
      "mean over the truths, its standard error se and, paired over the truths, the standard error dse of its difference to "
      "the empirical pair). Diamond: the grid optimum (p = {:g}, γ = {:g}); one marker per solver's best choice; triangle: the "
      "empirical pair.",
      Y.grid->solver, objective, unit, Y.optimum->x[0], Y.optimum->x[1]);
  sec.charts.push_back({{"kind", "plane"}, {"title", Y.grid->instance + ": " + title}, {"caption", cap}, {"height", 460},
                        {"x", {{"name", "p (CTD samples in the |dc/dz| fit)"}}}, {"y", {{"name", "γ (s⁻¹)"}}},
                        {"value", {{"name", "f"}, {"unit", unit}}}, {"cells", cells}, {"cell_fields", {"p", "γ", "se", "dse"}},
                        {"cell_info", info}, {"series", series}});
  // The print figure.
  const std::string fgrid = ctx.plotter.data(base + "-yoyo-grid.dat", d.str());
  const std::string fopt = ctx.plotter.data(base + "-yoyo-opt.dat", fmt::format("{} {}\n", Y.optimum->x[0], Y.optimum->x[1]));
  const std::string fsolv = ctx.plotter.data(base + "-yoyo-solvers.dat", sv.str());
  std::ostringstream b;
  b << kPalette << "set style fill solid 1.0 noborder\nset xlabel 'p (CTD samples in the |dc/dz| fit)'\nset ylabel 'γ (s^{-1})'\n";
  b << "set cblabel \"" << esc(objective + " (" + unit + ")") << "\" noenhanced\n";
  b << "set title \"" << esc(Y.grid->instance + ": f(p, γ) = " + objective + " over truths, " + Y.grid->solver + " run, " +
                             std::to_string(Y.points.size()) + " points (lower is better)")
    << "\" noenhanced\n";
  b << "set key outside right bottom noenhanced\n" << lab.str();
  b << "set xrange [" << ps.front() - half(ps, 0, true) << ":" << ps.back() + half(ps, ps.size() - 1, false) << "]\n";
  b << "set yrange [" << gs.front() - half(gs, 0, true) << ":" << gs.back() + half(gs, gs.size() - 1, false) << "]\n";
  b << "plot '" << fgrid << "' u 1:2:3:4:5:6:7 w boxxyerror fc palette notitle, '" << fopt
    << "' u 1:2 w points pt 3 ps 3.5 lw 3 lc rgb '#000000' title 'grid optimum', '" << fsolv
    << "' u 1:2 w points pt 6 ps 2.5 lw 2 lc rgb '#ff00ff' title \"solvers' choices\"";
  if (inst)
    b << ", '-' u 1:2 w points pt 2 ps 2.5 lw 3 lc rgb '#808080' title 'empirical (" << inst->yoyo.empirical_p << ", "
      << inst->yoyo.empirical_gamma_per_s << ")'\n" << inst->yoyo.empirical_p << " " << inst->yoyo.empirical_gamma_per_s << "\ne";
  b << "\n";
  ctx.plotter.render(base + "-yoyo-grid", 900, 620, b.str());
  sec.figures.push_back({base + "-yoyo-grid", title, cap});
}

// The tracks a run recorded: the grid optimum (the grid run's solution), the empirical pair
// (label "default") and gamma = inf, in the truth the problem reports on.
void tracks_chart_and_figure(const YoyoGroup& Y, const Instance& inst, const std::string& base, ReportContext& ctx,
                             ReportSection& sec) {
  const StoredRun* src = Y.grid;
  if (!src || src->study.tracks.empty())
    for (const auto* r : Y.runs)
      if (!r->study.tracks.empty()) src = r;
  if (!src || src->study.tracks.empty()) return;
  struct Shown {
    std::string title, color;
    const FlownTrack* t;
  };
  std::vector<Shown> shown;
  for (const auto& t : src->study.tracks) {
    const bool sol = t.label == "solution";
    if (sol && src != Y.grid) continue;  // another solver's choice: not the grid optimum
    const std::string what = sol ? "grid optimum" : t.label == "default" ? "empirical" : "γ = ∞ (UB-LB yoyo)";
    const std::string title = std::isfinite(t.params[1]) ? fmt::format("{} (p={}, γ={:g})", what, t.params[0], t.params[1]) : what;
    shown.push_back({title, sol ? "#000000" : t.label == "default" ? "#ff00ff" : "#808080", &t});
  }
  const double rmax = inst.section.max_range_m;
  const double zmax = std::max(inst.auv.depth_max_m + 10, 1.2 * inst.auv.depth_max_m);
  json series = json::array(), cells = json::array();
  std::ostringstream b, samples;
  double cmin = HUGE_VAL, cmax = -HUGE_VAL;
  for (const auto& s : shown)
    for (const auto& q : s.t->samples)
      if (std::isfinite(q[2])) {
        cmin = std::min(cmin, q[2]), cmax = std::max(cmax, q[2]);
        samples << q[0] << " " << q[1] << " " << q[2] << "\n";
        cells.push_back({q[0] - 0.002 * rmax, q[0] + 0.002 * rmax, q[1] - 0.006 * zmax, q[1] + 0.006 * zmax, q[2]});
      }
  b << kPalette << "set xrange [0:" << rmax << "]\nset yrange [" << zmax << ":0]\nset xlabel 'range r (m)'\nset ylabel 'depth z (m)'\n";
  b << "set cblabel 'measured c (m/s)'\n" << (cmin < cmax ? fmt::format("set cbrange [{}:{}]\n", cmin, cmax) : "");
  b << "set key below noenhanced\n";
  b << "set title \"" << esc(inst.name + ": tracks flown in truth " + std::to_string(shown.front().t->truth) + ", CTD samples by measured c")
    << "\" noenhanced\n";
  b << "plot '" << ctx.plotter.data(base + "-yoyo-samples.dat", samples.str()) << "' u 1:2:3 w points pt 7 ps 0.4 lc palette notitle";
  for (size_t k = 0; k < shown.size(); ++k) {
    std::ostringstream t;
    json pts = json::array();
    for (const auto& v : shown[k].t->vertices_m) {
      t << v[0] << " " << v[1] << "\n";
      pts.push_back({v[0], v[1]});
    }
    const std::string f = ctx.plotter.data(base + "-yoyo-track" + std::to_string(k) + ".dat", t.str());
    b << ", '" << f << "' u 1:2 w lines lw " << (shown[k].t->label == "gamma=inf" ? 1 : 2) << " lc rgb '" << shown[k].color
      << "' title \"" << esc(shown[k].title) << "\"";
    series.push_back({{"name", shown[k].title}, {"type", "line"}, {"color", shown[k].color}, {"width", 2}, {"points", pts}});
  }
  b << "\n";
  const std::string title = "Yoyo tracks over one truth";
  const std::string cap =
      "The tracks the thermocline-oriented yoyo controller flew in truth " + std::to_string(shown.front().t->truth) +
      " of the stream the problem reports on (thesis Fig. 6-1 / 9-18 style), as the " + src->solver +
      " run recorded them: the grid optimum, the empirical pair and γ = ∞ (the non-adaptive UB-LB yoyo); the points are "
      "their CTD samples (at most " + std::to_string(kMaxTrackSamples) +
      " per track) coloured by the measured sound speed (m/s). The controller reacts to the noisy samples of this truth, so "
      "other truths give other tracks.";
  sec.charts.push_back({{"kind", "plane"}, {"title", inst.name + ": " + title}, {"caption", cap}, {"height", 420},
                        {"x", {{"name", "range r (m)"}, {"min", 0}, {"max", rmax}}},
                        {"y", {{"name", "depth z (m)"}, {"inverse", true}, {"min", 0}, {"max", zmax}}},
                        {"value", {{"name", "measured c"}, {"unit", "m/s"}}}, {"cells", cells}, {"series", series}});
  ctx.plotter.render(base + "-yoyo-tracks", 1300, 560, b.str());
  sec.figures.push_back({base + "-yoyo-tracks", title, cap});
}

}  // namespace

std::vector<ReportSection> yoyo_sections(ReportContext& ctx) {
  std::map<std::pair<std::string, std::string>, std::vector<const StoredRun*>> groups;  // (instance hash, problem)
  for (const auto& r : ctx.runs)
    if (r.problem.rfind("yoyo_params", 0) == 0 && ctx.is_drawn(r.instance_hash, r.problem))
      groups[{r.instance_hash, r.problem}].push_back(&r);
  std::vector<ReportSection> out;
  for (const auto& [key, runs] : groups) {
    const YoyoGroup Y(runs);
    const Instance* inst = runs.front()->parsed.get();
    ReportSection sec;
    const std::string base = file_slug(runs.front()->instance + "-" + key.second, '_');
    sec.id = "yoyo-" + file_slug(runs.front()->instance + "-" + key.second, '-');
    sec.title = "Yoyo parameters: " + runs.front()->instance + ", " + key.second;
    if (Y.optimum) grid_chart_and_figure(Y, inst, base, ctx, sec);
    if (inst) tracks_chart_and_figure(Y, *inst, base, ctx, sec);
    if (sec.charts.empty()) continue;
    sec.html = "<p class=\"summary\">" + html_escape(fmt::format("{} runs of {} solver(s) on {}.", runs.size(), Y.best.size(), runs.front()->instance)) +
               (Y.optimum ? html_escape(fmt::format(" Grid optimum f = {:.6g} {} at p = {:g}, γ = {:g} ({} points).", Y.optimum->f,
                                                    Y.grid->unit, Y.optimum->x[0], Y.optimum->x[1], Y.points.size()))
                          : std::string()) +
               "</p>\n";
    out.push_back(std::move(sec));
  }
  return out;
}

}  // namespace areabench::runner
