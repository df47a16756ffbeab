#include "report_yoyo.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <map>
#include <sstream>

#include "areabench/oa/oa.hpp"
#include "areabench/params.hpp"
#include "areabench/sim/track.hpp"
#include "areabench/sim/truth.hpp"
#include "areabench/sim/vehicle.hpp"

namespace areabench::runner {

namespace {

// "f(p=20,gamma=0.5)" -> (20, 0.5).
bool parse_key(const std::string& k, const std::string& prefix, double& p, double& g) {
  if (k.rfind(prefix + "(p=", 0) != 0 || k.back() != ')') return false;
  const auto comma = k.find(",gamma=");
  if (comma == std::string::npos) return false;
  const size_t p0 = prefix.size() + 3;
  p = std::strtod(k.substr(p0, comma - p0).c_str(), nullptr);
  g = std::strtod(k.substr(comma + 7, k.size() - 1 - comma - 7).c_str(), nullptr);
  return std::isfinite(p) && std::isfinite(g);
}

std::string esc(const std::string& s) {  // inside a gnuplot double-quoted string, noenhanced
  std::string o;
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    o += c;
  }
  return o;
}

// Half widths of cells centred on the sorted axis values (to the neighbours' midpoints).
double half(const std::vector<double>& a, size_t i, bool lower) {
  if (a.size() < 2) return 0.5 * std::max(1e-3, std::abs(a[0]) * 0.2);
  if (lower) return i > 0 ? 0.5 * (a[i] - a[i - 1]) : 0.5 * (a[1] - a[0]);
  return i + 1 < a.size() ? 0.5 * (a[i + 1] - a[i]) : 0.5 * (a[i] - a[i - 1]);
}

}  // namespace

std::map<std::pair<double, double>, double> yoyo_grid_stat(const StoredRun& run, const std::string& prefix) {
  std::map<std::pair<double, double>, double> m;
  for (const auto& [k, v] : run.stats) {
    double p, g;
    if (parse_key(k, prefix, p, g)) m[{p, g}] = v;
  }
  return m;
}

std::map<std::pair<double, double>, std::pair<double, double>> yoyo_grid_values(const StoredRun& run) {
  std::map<std::pair<double, double>, std::pair<double, double>> f;
  const auto se = yoyo_grid_stat(run, "se");
  for (const auto& [x, v] : yoyo_grid_stat(run, "f")) {
    if (!std::isfinite(v)) continue;
    const auto it = se.find(x);
    f[x] = {v, it == se.end() ? std::nan("") : it->second};
  }
  return f;
}

std::vector<YoyoFigure> yoyo_figures(const std::vector<const StoredRun*>& runs, const Instance* inst,
                                     const std::string& base, const ReportDataWriter& data, const ReportRenderer& render) {
  std::vector<YoyoFigure> figs;
  if (runs.empty() || runs.front()->problem.rfind("yoyo_params", 0) != 0) return figs;
  const std::string problem = runs.front()->problem;
  // The grid run with the most grid values (first repetition on ties).
  const StoredRun* grid = nullptr;
  size_t grid_n = 0;
  for (const auto* r : runs) {
    size_t n = 0;
    double p, g;
    for (const auto& [k, v] : r->stats) n += parse_key(k, "f", p, g) && std::isfinite(v);
    if (r->solver.rfind("grid", 0) == 0 && n > grid_n) grid = r, grid_n = n;
  }
  // Best run of each solver (its chosen (p, gamma)).
  std::map<std::string, const StoredRun*> best;
  for (const auto* r : runs) {
    if (!r->has_value || r->params.size() != 2) continue;
    auto& b = best[r->solver];
    if (!b || r->value < b->value) b = r;
  }
  double opt_p = std::nan(""), opt_g = std::nan("");
  const std::string objective = runs.front()->objective, unit = runs.front()->unit;
  if (grid) {
    const auto f = yoyo_grid_values(*grid);  // (p, gamma) -> (value, se)
    std::vector<double> ps, gs;
    for (const auto& [x, v] : f) {
      ps.push_back(x.first);
      gs.push_back(x.second);
    }
    std::sort(ps.begin(), ps.end());
    ps.erase(std::unique(ps.begin(), ps.end()), ps.end());
    std::sort(gs.begin(), gs.end());
    gs.erase(std::unique(gs.begin(), gs.end()), gs.end());
    double fmin = HUGE_VAL;
    for (const auto& [x, v] : f)
      if (v.first < fmin) fmin = v.first, opt_p = x.first, opt_g = x.second;
    std::ostringstream d, lab;
    for (size_t i = 0; i < ps.size(); ++i)
      for (size_t j = 0; j < gs.size(); ++j) {
        auto it = f.find({ps[i], gs[j]});
        if (it == f.end()) continue;
        d << ps[i] << " " << gs[j] << " " << ps[i] - half(ps, i, true) << " " << ps[i] + half(ps, i, false) << " "
          << gs[j] - half(gs, j, true) << " " << gs[j] + half(gs, j, false) << " " << it->second.first << "\n";
        if (ps.size() * gs.size() <= 64) {
          const std::string t = std::isfinite(it->second.second)
                                    ? fmt::format("{:.4g}\\n±{:.2g}", it->second.first, it->second.second)
                                    : fmt::format("{:.4g}", it->second.first);
          lab << "set label \"" << t << "\" at " << ps[i] << "," << gs[j] << " center front font ',8' textcolor rgb '#ffffff'\n";
        }
      }
    const std::string fgrid = data(base + "-yoyo-grid.dat", d.str());
    std::ostringstream m;
    m << opt_p << " " << opt_g << "\n";
    const std::string fopt = data(base + "-yoyo-opt.dat", m.str());
    std::ostringstream sv;
    for (const auto& [s, r] : best) sv << r->params[0] << " " << r->params[1] << " \"" << s << "\"\n";
    const std::string fsolv = data(base + "-yoyo-solvers.dat", sv.str());
    std::ostringstream b;
    b << "set palette defined (0 '#30123b', 1 '#4686fb', 2 '#1be5b5', 3 '#a4fc3c', 4 '#fbb938', 5 '#e4460a', 6 '#7a0403')\n";
    b << "set style fill solid 1.0 noborder\nset xlabel 'p (CTD samples in the |dc/dz| fit)'\nset ylabel 'γ (s^{-1})'\n";
    b << "set cblabel \"" << esc(objective + " (" + unit + ")") << "\" noenhanced\n";
    b << "set title \"" << esc(grid->instance + ": f(p, γ) = " + objective + " over truths, " + grid->solver + " run, " +
                             std::to_string(grid_n) + " points (lower is better)") << "\" noenhanced\n";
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
    const std::string name = base + "-yoyo-grid";
    render(name, 900, 620, b.str());
    const std::string cap =
        fmt::format("f(p, γ) over the grid (thesis Fig. 9-18/9-19 style), as recorded by the {} run with the shared yoyo "
                    "objective ({}, {}; mean over the truths ± standard error in each cell). Star: the grid optimum "
                    "(p = {:g}, γ = {:g}); circles: each solver's best choice; white cross: the empirical pair.",
                    grid->solver, objective, unit, opt_p, opt_g);
    figs.push_back({name, "Yoyo parameters: f over the (p, γ) grid", cap});
  }
  // Flown tracks over truth 0's sound-speed field.
  if (inst) {
    const Spec ps = parse_spec(problem);
    std::uint64_t seed = inst->yoyo.seed;
    if (auto it = ps.values.find("seed"); it != ps.values.end() && std::stoll(it->second) >= 0)
      seed = static_cast<std::uint64_t>(std::stoll(it->second));
    const oa::OaModel model(*inst);
    sim::TruthOptions to;
    to.seed = seed;
    const sim::TruthSet truths(model, to);
    const sim::TruthField truth = truths.truth(0);
    const double rmax = inst->section.max_range_m;
    const double zmax = std::max(inst->auv.depth_max_m + 10, 1.2 * inst->auv.depth_max_m);
    std::ostringstream cf;
    double cmin = HUGE_VAL, cmax = -HUGE_VAL;
    const int nr = 200, nz = 120;
    for (int i = 0; i < nr; ++i) {
      const double r = rmax * i / (nr - 1);
      for (int j = 0; j < nz; ++j) {
        const double z = zmax * j / (nz - 1);
        if (z > inst->section.seabed_depth(r)) continue;
        const double c = truth.c(r, z);
        cmin = std::min(cmin, c);
        cmax = std::max(cmax, c);
        cf << r << " " << z << " " << c << "\n";
      }
      cf << "\n";
    }
    const std::string ffield = data(base + "-yoyo-truth0.dat", cf.str());
    std::vector<std::pair<std::string, std::pair<int, double>>> cands;
    if (std::isfinite(opt_p)) cands.push_back({"grid optimum", {static_cast<int>(opt_p), opt_g}});
    cands.push_back({"empirical", {inst->yoyo.empirical_p, inst->yoyo.empirical_gamma_per_s}});
    cands.push_back({"γ = ∞ (UB-LB yoyo)", {inst->yoyo.empirical_p, HUGE_VAL}});
    const char* colors[] = {"#000000", "#ff00ff", "#808080"};
    std::ostringstream b;
    b << "set palette defined (0 '#30123b', 1 '#4686fb', 2 '#1be5b5', 3 '#a4fc3c', 4 '#fbb938', 5 '#e4460a', 6 '#7a0403')\n";
    b << "set xrange [0:" << rmax << "]\nset yrange [" << zmax << ":0]\nset xlabel 'range r (m)'\nset ylabel 'depth z (m)'\n";
    b << "set cblabel 'c (m/s)'\nset cbrange [" << cmin << ":" << cmax << "]\nset key below noenhanced\nset pm3d map\n";
    b << "set title \"" << esc(inst->name + ": truth 0 (c̄ + c1), tracks flown in it") << "\" noenhanced\n";
    b << "splot '" << ffield << "' u 1:2:3 w pm3d notitle";
    for (size_t k = 0; k < cands.size(); ++k) {
      sim::YoyoController ctl(cands[k].second.first, cands[k].second.second);
      const sim::Track tr = sim::fly(*inst, ctl, truth, truths, 0);
      std::ostringstream t;
      for (const auto& v : tr.vertices) t << v.x() << " " << v.y() << " 0\n";
      const std::string f = data(base + "-yoyo-track" + std::to_string(k) + ".dat", t.str());
      const std::string title = std::isfinite(cands[k].second.second)
                                    ? fmt::format("{} (p={}, γ={:g})", cands[k].first, cands[k].second.first,
                                                  cands[k].second.second)
                                    : cands[k].first;
      b << ", '" << f << "' u 1:2:3 w lines lw " << (k == 2 ? 1 : 2) << " lc rgb '" << colors[k % 3] << "' title \"" << esc(title) << "\"";
    }
    b << "\n";
    const std::string name = base + "-yoyo-tracks";
    render(name, 1300, 560, b.str());
    figs.push_back({name, "Yoyo tracks over one truth",
                    "Sound speed c = c̄ + c1 of truth 0 (the first truth of the problem's seed, m/s) with the tracks the "
                    "thermocline-oriented yoyo controller flies in it (thesis Fig. 6-1 / 9-18 style): the grid optimum, the "
                    "empirical pair and γ = ∞ (the non-adaptive UB-LB yoyo). The controller reacts to the noisy CTD samples "
                    "of this truth, so other truths give other tracks."});
  }
  return figs;
}

}  // namespace areabench::runner
