// Scaling section of `areabench report` (issue 13): how each solver's CPU time and evaluation
// count grow with the graph across a generated family series (size-1..size-5). The size measure is
// the graph's node count (stages x levels, minus unreachable nodes): the structure every path
// solver walks, and the measure whose exponent the thesis's counts are written in (look-back:
// O(M·N·l^(n+1)) windows, M·N nodes); the path count is exponential in it and the stage count
// alone ignores the levels. Fits are over instances (one point each: the median over its
// repetitions), so an exponent says how the cost grows from instance to instance of the family,
// with the spread between instances of similar size in its interval.
#include "report_scaling.hpp"

#include <algorithm>
#include <boost/math/distributions/students_t.hpp>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "areabench/runner/significance.hpp"
#include "areabench/runner/statistics.hpp"
#include "gnuplot_run.hpp"
#include "report_text.hpp"

namespace areabench::runner {

LogLogFit loglog_fit(const std::vector<double>& x, const std::vector<double>& y) {
  LogLogFit f;
  f.n = static_cast<int>(std::min(x.size(), y.size()));
  if (f.n < 3) return f;
  std::vector<double> a, b;
  for (int i = 0; i < f.n; ++i) {
    if (!(x[i] > 0 && y[i] > 0 && std::isfinite(x[i]) && std::isfinite(y[i]))) return f;
    a.push_back(std::log(x[i]));
    b.push_back(std::log(y[i]));
  }
  double ma = 0, mb = 0;
  for (int i = 0; i < f.n; ++i) ma += a[i], mb += b[i];
  ma /= f.n, mb /= f.n;
  double sxx = 0, sxy = 0;
  for (int i = 0; i < f.n; ++i) sxx += (a[i] - ma) * (a[i] - ma), sxy += (a[i] - ma) * (b[i] - mb);
  if (!(sxx > 1e-12)) return f;
  f.slope = sxy / sxx;
  f.intercept = mb - f.slope * ma;
  double ssr = 0;
  for (int i = 0; i < f.n; ++i) {
    const double e = b[i] - f.intercept - f.slope * a[i];
    ssr += e * e;
  }
  f.se = std::sqrt(ssr / (f.n - 2) / sxx);
  const double t = boost::math::quantile(boost::math::students_t(f.n - 2), 0.975);
  f.lo = f.slope - t * f.se;
  f.hi = f.slope + t * f.se;
  f.valid = true;
  return f;
}

namespace {

// "size-3" -> ("size", 3); false when the family has no trailing "-<digits>" point.
bool split_family(const std::string& fam, std::string& series, int& level) {
  const auto dash = fam.rfind('-');
  if (dash == std::string::npos || dash == 0 || dash + 1 >= fam.size()) return false;
  for (size_t i = dash + 1; i < fam.size(); ++i)
    if (!std::isdigit(static_cast<unsigned char>(fam[i]))) return false;
  series = fam.substr(0, dash);
  level = std::stoi(fam.substr(dash + 1));
  return true;
}

bool completed(SolveStatus s) { return s == SolveStatus::Optimal || s == SolveStatus::Feasible || s == SolveStatus::Timeout; }

std::string slug(const std::string& s) { return file_slug(s, '-'); }

std::string num(double v, const char* f = "%.3g") {
  if (!std::isfinite(v)) return "-";
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

std::string exponent(const LogLogFit& f) {
  if (!f.valid) return "-";
  return num(f.slope, "%.2f") + " ± " + num(f.se, "%.2f") + " [" + num(f.lo, "%.2f") + ", " + num(f.hi, "%.2f") + "]";
}

// The page's chart: one point per instance (hover: its name), and the fitted power law.
nlohmann::json scaling_points(const ScalingFit& f) {
  nlohmann::json pts = nlohmann::json::array(), labels = nlohmann::json::array();
  for (const auto& p : f.points) {
    pts.push_back({p.nodes, p.cpu_s});
    labels.push_back(p.instance);
  }
  return {{"name", f.solver + " (slope " + num(f.cpu.slope, "%.2f") + ")"}, {"solver", f.solver}, {"type", "points"},
          {"points", pts}, {"labels", labels}, {"size", 7}};
}
nlohmann::json scaling_line(const ScalingFit& f, double nmin, double nmax) {
  nlohmann::json pts = nlohmann::json::array();
  for (double n : {nmin, nmax}) pts.push_back({n, std::exp(f.cpu.intercept) * std::pow(n, f.cpu.slope)});
  return {{"name", f.solver + " (slope " + num(f.cpu.slope, "%.2f") + ")"}, {"solver", f.solver}, {"type", "line"}, {"points", pts}};
}

}  // namespace

std::vector<ScalingFit> scaling_fits(const std::vector<StoredRun>& runs) {
  struct Acc {
    std::string instance;
    int level = 0;
    double nodes = 0;
    std::vector<double> cpu, evals;
  };
  // (series, problem, solver) -> instance hash -> runs
  std::map<std::tuple<std::string, std::string, std::string>, std::map<std::string, Acc>> groups;
  for (const auto& r : runs) {
    std::string series;
    int level = 0;
    if (!completed(r.status) || !(r.cpu_s > 0) || r.nodes <= 0) continue;
    const std::string fam = instance_family(r);
    if (fam == "bundled" || !split_family(fam, series, level)) continue;
    Acc& a = groups[{series, r.problem, r.solver}][r.instance_hash];
    a.instance = r.instance;
    a.level = level;
    a.nodes = static_cast<double>(r.nodes);
    a.cpu.push_back(r.cpu_s);
    a.evals.push_back(static_cast<double>(r.evaluations));
  }
  std::vector<ScalingFit> out;
  for (const auto& [key, insts] : groups) {
    ScalingFit f;
    std::tie(f.series, f.problem, f.solver) = key;
    std::map<int, std::vector<double>> nodes_by_level;
    for (const auto& [hash, a] : insts) {
      f.points.push_back({a.instance, a.level, a.nodes, stats::median(a.cpu), stats::median(a.evals), static_cast<int>(a.cpu.size())});
      nodes_by_level[a.level].push_back(a.nodes);
    }
    if (nodes_by_level.size() < 3 || f.points.size() < 3) continue;
    // The family must grade the graph: median nodes strictly rising with the point (corr-1..5,
    // which grade Lr on graphs of one distribution, do not).
    bool rising = true;
    double prev = -1;
    for (const auto& [level, v] : nodes_by_level) {
      const double m = stats::median(v);
      rising = rising && m > prev;
      prev = m;
      f.levels.push_back(level);
    }
    if (!rising) continue;
    std::sort(f.points.begin(), f.points.end(), [](const ScalingPoint& a, const ScalingPoint& b) {
      return a.level != b.level ? a.level < b.level : a.instance < b.instance;
    });
    std::vector<double> x, c, e;
    for (const auto& p : f.points) x.push_back(p.nodes), c.push_back(p.cpu_s), e.push_back(p.evaluations);
    f.cpu = loglog_fit(x, c);
    f.evaluations = loglog_fit(x, e);
    if (f.cpu.valid || f.evaluations.valid) out.push_back(std::move(f));
  }
  return out;
}

std::vector<ReportSection> scaling_sections(ReportContext& ctx) {
  const std::vector<ScalingFit> fits = scaling_fits(ctx.runs);
  std::map<std::pair<std::string, std::string>, std::vector<const ScalingFit*>> by_group;  // (series, problem)
  for (const auto& f : fits) by_group[{f.series, f.problem}].push_back(&f);
  std::vector<ReportSection> out;
  for (const auto& [key, F] : by_group) {
    const auto& [series, problem] = key;
    ReportSection sec;
    sec.id = "scaling-" + slug(series) + "-" + slug(problem);
    sec.title = "Scaling with the graph: family " + series + ", " + problem;
    const std::string intro =
        "Least-squares slope of log(CPU s) and of log(evaluations) against log(graph nodes) over the instances of the "
        "family (each instance one point: the median over its completed runs, budget-stopped ones included), ± the "
        "standard error of the slope and its 95 % Student-t interval. A solver stopped by an evaluation budget has an "
        "evaluations exponent near 0; its CPU exponent is then the growth of the cost per evaluation.";
    std::ostringstream h, md, dat;
    h << "<p>" << html_escape(intro) << "</p>\n<table>\n<tr><th>solver</th><th>family points</th><th>instances</th><th>nodes</th>"
         "<th>CPU exponent ± SE [95 % CI]</th><th>evaluations exponent ± SE [95 % CI]</th><th>median CPU s, smallest / largest point</th></tr>\n";
    md << intro << "\n\n| solver | family points | instances | nodes | CPU exponent ± SE [95 % CI] | evaluations exponent ± SE [95 % CI] | "
                   "median CPU s, smallest / largest point |\n|---|---|---|---|---|---|---|\n";
    std::ostringstream plot;
    nlohmann::json chart_series = nlohmann::json::array();
    for (size_t k = 0; k < F.size(); ++k) {
      const ScalingFit& f = *F[k];
      double nmin = f.points.front().nodes, nmax = nmin;
      std::vector<double> first, last;
      for (const auto& p : f.points) {
        nmin = std::min(nmin, p.nodes), nmax = std::max(nmax, p.nodes);
        if (p.level == f.levels.front()) first.push_back(p.cpu_s);
        if (p.level == f.levels.back()) last.push_back(p.cpu_s);
      }
      const std::string points = series + "-" + std::to_string(f.levels.front()) + ".." + std::to_string(f.levels.back());
      const std::string nodes = num(nmin, "%.0f") + "-" + num(nmax, "%.0f");
      const std::string cpu_ends = num(stats::median(first)) + " / " + num(stats::median(last));
      h << "<tr><td><code>" << html_escape(f.solver) << "</code></td><td>" << html_escape(points) << "</td><td>" << f.points.size()
        << "</td><td>" << nodes << "</td><td>" << exponent(f.cpu) << "</td><td>" << exponent(f.evaluations) << "</td><td>" << cpu_ends
        << "</td></tr>\n";
      md << "| " << md_code(f.solver) << " | " << md_text(points) << " | " << f.points.size() << " | " << nodes << " | " << exponent(f.cpu) << " | "
         << exponent(f.evaluations) << " | " << cpu_ends << " |\n";
      if (!f.cpu.valid) continue;
      std::ostringstream d;
      for (const auto& p : f.points) d << p.nodes << " " << p.cpu_s << "\n";
      const std::string file = ctx.plotter.data(sec.id + "-" + std::to_string(k) + ".dat", d.str());
      const std::string c = ctx.color(f.solver);
      const std::string q = gnuplot_plain_quote(f.solver + " (slope " + num(f.cpu.slope, "%.2f") + ")");
      plot << (plot.tellp() == 0 ? "plot " : ", ") << "'" << file << "' u 1:2 w points pt 7 ps 0.7 lc rgb '" << c << "' title \"" << q
           << "\", exp(" << num(f.cpu.intercept, "%.10g") << ") * x**" << num(f.cpu.slope, "%.10g") << " w lines lw 1.5 lc rgb '" << c
           << "' notitle";
      chart_series.push_back(scaling_points(f));
      chart_series.push_back(scaling_line(f, nmin, nmax));
    }
    h << "</table>\n";
    md << "\n";
    sec.html = h.str();
    sec.markdown = md.str();
    if (plot.tellp() > 0) {
      std::ostringstream b;
      b << "set logscale xy\nset xlabel 'graph nodes'\nset ylabel 'CPU time (s)'\nset grid\nset key outside right top noenhanced\n";
      b << "set title \"" << gnuplot_plain_quote(series + " family, " + problem) << ": CPU time per instance and the fitted power law\" noenhanced\n";
      b << plot.str() << "\n";
      ctx.plotter.render(sec.id, 1000, 520, b.str());
      const std::string title = "CPU time against graph size, " + series + " family";
      const std::string caption = "Median CPU seconds of each instance of the " + series + " family (" + problem +
                                  ") against its graph nodes, log-log, with each solver's least-squares power law (the slope in the "
                                  "key is the CPU exponent of the table).";
      sec.figures.push_back({sec.id, title, caption});
      sec.charts.push_back({{"kind", "plane"}, {"title", title}, {"caption", caption}, {"height", 420},
                            {"x", {{"name", "graph nodes"}, {"log", true}}}, {"y", {{"name", "CPU time (s)"}, {"log", true}}},
                            {"series", chart_series}});
    }
    out.push_back(std::move(sec));
  }
  return out;
}

}  // namespace areabench::runner
