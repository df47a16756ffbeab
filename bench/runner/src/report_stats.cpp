#include "report_stats.hpp"

#include "areabench/runner/report.hpp"
#include "gnuplot_run.hpp"
#include "report_text.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <sstream>
#include <stdexcept>

namespace areabench::runner {

namespace {

std::string show(double v, fmt::format_string<double> f) {
  if (!std::isfinite(v)) return "-";
  return fmt::vformat(fmt::string_view(f), fmt::make_format_args(v));  // f checked at compile time
}

std::string pct(double v) { return std::isfinite(v) ? show(100 * v, "{:.3g}") + " %" : "-"; }

std::string esc(const std::string& s) { return html_escape(s); }

std::string gq(const std::string& s) { return gnuplot_plain_quote(s); }

std::string slug(const std::string& s) { return file_slug(s, '_'); }


}  // namespace

std::vector<std::pair<int, int>> cd_cliques(const std::vector<double>& r, double cd) {
  std::vector<std::pair<int, int>> out;
  int last_end = -1;
  for (int i = 0; i < static_cast<int>(r.size()); ++i) {
    int j = i;
    while (j + 1 < static_cast<int>(r.size()) && r[j + 1] - r[i] <= cd) ++j;
    if (j > i && j > last_end) {
      out.emplace_back(i, j);
      last_end = j;
    }
  }
  return out;
}

std::string significance_summary(const Significance& S) {
  std::string out;
  const std::string a = show(S.options.alpha, "{:g}");
  for (const auto& f : S.families) {
    if (f.solvers.size() < 2) continue;
    std::vector<size_t> idx(f.solvers.size());
    for (size_t i = 0; i < idx.size(); ++i) idx[i] = i;
    std::stable_sort(idx.begin(), idx.end(), [&](size_t x, size_t y) { return f.mean_ranks[x] < f.mean_ranks[y]; });
    std::vector<std::string> sig, not_sig;
    for (size_t x = 0; x < idx.size(); ++x)
      for (size_t y = x + 1; y < idx.size(); ++y) {
        const double d = f.mean_ranks[idx[y]] - f.mean_ranks[idx[x]];
        const std::string pair = f.solvers[idx[x]] + (d > f.nemenyi_cd && f.p < S.options.alpha ? " > " : " ~ ") + f.solvers[idx[y]];
        (d > f.nemenyi_cd && f.p < S.options.alpha ? sig : not_sig).push_back(pair);
      }
    auto join = [](const std::vector<std::string>& v) {
      std::string s;
      for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
      return s;
    };
    out += "Family " + f.family + " (" + f.problem + ", " + std::to_string(f.instances) + " instances, " +
           std::to_string(f.solvers.size()) + " solvers): ";
    if (f.p >= S.options.alpha) {
      out += "the Friedman test does not reject equal performance (p = " + show(f.p, "{:.3g}") + " >= " + a +
             "), so no solver difference is significant; best mean rank " + f.solvers[idx[0]] + " (" +
             show(f.mean_ranks[idx[0]], "{:.2f}") + ").";
    } else {
      out += "Friedman p = " + show(f.p, "{:.3g}") + "; by the Nemenyi test (CD = " + show(f.nemenyi_cd, "{:.3g}") + ") " +
             (sig.empty() ? std::string("no pair differs significantly") : "significant: " + join(sig)) + "; " +
             (not_sig.empty() ? std::string("every pair differs") : "not significant: " + join(not_sig)) + ".";
    }
    int fs_sig = 0, fs_n = 0;
    for (const auto& t : S.family_tests)
      if (t.scope == f.family && t.problem == f.problem) {
        ++fs_n;
        fs_sig += t.significant;
      }
    out += " Pairwise Wilcoxon signed-rank over instances (Holm): " + std::to_string(fs_sig) + " of " + std::to_string(fs_n) +
           " pairs significant.\n";
  }
  int sig = 0, total = 0;
  for (const auto& t : S.group_tests)
    if (t.test != "deterministic") {
      ++total;
      sig += t.significant;
    }
  out += "Per instance: " + std::to_string(sig) + " of " + std::to_string(total) +
         " solver pairs involving a stochastic solver differ significantly after Holm correction (alpha " + a +
         "); pairs of deterministic solvers compare exactly.\n";
  return out;
}

namespace {

// The family's solvers by mean rank (1 = best): their indices into f.solvers and their ranks.
void rank_order(const FamilyRanking& f, std::vector<size_t>& idx, std::vector<double>& r) {
  idx.resize(f.solvers.size());
  for (size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  std::stable_sort(idx.begin(), idx.end(), [&](size_t x, size_t y) { return f.mean_ranks[x] < f.mean_ranks[y]; });
  r.clear();
  for (size_t i : idx) r.push_back(f.mean_ranks[i]);
}

// The print CD diagram (gnuplot). Layout (data coordinates): rank axis at y = 0 from 1 to k, CD
// bar above it, clique bars below it, then one row per solver, left half labelled on the left,
// right half on the right.
void cd_print_figure(const FamilyRanking& f, const std::vector<size_t>& idx, const std::vector<double>& r,
                     const std::vector<std::pair<int, int>>& cliques, const std::string& name, ReportPlotter& plotter) {
  const int k = static_cast<int>(r.size());
  const int half = (k + 1) / 2;
  const double w = 0.35 * k + 1.5;  // room for the labels on each side
  const double y0 = -0.6 - 0.25 * static_cast<double>(cliques.size());
  std::ostringstream b;
  b << "unset key\nunset border\nunset xtics\nunset ytics\nset lmargin 1\nset rmargin 1\nset tmargin 1\nset bmargin 1\n";
  b << "set xrange [" << 1 - w << ":" << k + w << "]\nset yrange [" << y0 - half - 0.6 << ":2.2]\n";
  b << "set title \"" << gq(f.family + " (" + f.problem + ", " + std::to_string(f.instances) + " instances): mean rank, 1 = best")
    << "\" noenhanced\n";
  int a = 0;
  auto line = [&](double x1, double y1, double x2, double y2, double lw) {
    b << "set arrow " << ++a << " from " << x1 << "," << y1 << " to " << x2 << "," << y2 << " nohead lw " << lw << " lc rgb '#222222'\n";
  };
  int l = 0;
  auto label = [&](const std::string& text, double x, double y, const char* align) {
    b << "set label " << ++l << " \"" << gq(text) << "\" at " << x << "," << y << " " << align << " noenhanced font ',11'\n";
  };
  line(1, 0, k, 0, 1.5);
  for (int t = 1; t <= k; ++t) {
    line(t, 0, t, 0.18, 1);
    label(std::to_string(t), t, 0.45, "center");
  }
  if (f.nemenyi_cd > 0 && std::isfinite(f.nemenyi_cd)) {
    const double cd = std::min(f.nemenyi_cd, static_cast<double>(k - 1));
    line(1, 1.3, 1 + cd, 1.3, 2);
    line(1, 1.2, 1, 1.4, 1);
    line(1 + cd, 1.2, 1 + cd, 1.4, 1);
    label("CD = " + show(f.nemenyi_cd, "{:.3g}"), 1 + cd / 2, 1.7, "center");
  }
  for (size_t c = 0; c < cliques.size(); ++c) {
    const double y = -0.35 - 0.25 * static_cast<double>(c);
    line(r[cliques[c].first] - 0.03, y, r[cliques[c].second] + 0.03, y, 4);
  }
  for (int i = 0; i < k; ++i) {
    const bool left = i < half;
    const double y = y0 - (left ? i : k - 1 - i);
    const std::string text = f.solvers[idx[i]] + " (" + show(r[i], "{:.2f}") + ")";
    line(r[i], 0, r[i], y, 1);
    if (left) {
      line(r[i], y, 0.8, y, 1);
      label(text, 0.7, y, "right");
    } else {
      line(r[i], y, k + 0.2, y, 1);
      label(text, k + 0.3, y, "left");
    }
  }
  b << "plot NaN notitle\n";
  plotter.render(name, 900, 170 + 34 * half + 18 * static_cast<int>(cliques.size()), b.str());
}

// The page's CD chart (web/report.js kind "cd"): the same ranks, CD and cliques as data.
nlohmann::json cd_chart(const FamilyRanking& f, const std::vector<size_t>& idx, const std::vector<double>& r,
                        const std::vector<std::pair<int, int>>& cliques, double alpha, const std::string& title,
                        const std::string& caption) {
  nlohmann::json ranks = nlohmann::json::array(), cl = nlohmann::json::array();
  for (size_t i = 0; i < idx.size(); ++i) ranks.push_back({{"solver", f.solvers[idx[i]]}, {"rank", r[i]}});
  for (const auto& [a, b] : cliques) cl.push_back({a, b});
  const int half = (static_cast<int>(r.size()) + 1) / 2;
  return {{"kind", "cd"}, {"title", title}, {"caption", caption}, {"family", f.family}, {"problem", f.problem},
          {"instances", f.instances}, {"ranks", ranks}, {"cliques", cl},
          {"cd", std::isfinite(f.nemenyi_cd) ? nlohmann::json(f.nemenyi_cd) : nlohmann::json(nullptr)},
          {"friedman_p", std::isfinite(f.p) ? nlohmann::json(f.p) : nlohmann::json(nullptr)}, {"alpha", alpha},
          {"height", 120 + 30 * half + 16 * static_cast<int>(cliques.size())}};
}

// The robustness of the thesis's orderings: HTML and Markdown tables.
void claims_table(const Significance& S, std::ostringstream& h, std::ostringstream& md) {
  if (S.claims.empty()) return;
  h << "<h3>Robustness of the thesis's orderings (Fig. 9-13, 9-15 to 9-19)</h3>\n<p>Fraction of a family's instances on which each "
       "ordering holds, with its Wilson " << show(100 * (1 - S.options.alpha), "{:g}") << " % interval; <code>&gt;&gt;</code>: at least 10 % better.</p>\n"
    << "<table><tr><th>family</th><th>problem</th><th>ordering</th><th>thesis figure</th><th>holds</th><th>fraction [CI]</th></tr>\n";
  md << "### Robustness of the thesis's orderings (Fig. 9-13, 9-15 to 9-19)\n\n| family | problem | ordering | thesis figure | holds | fraction [CI] |\n|---|---|---|---|---:|---|\n";
  for (const auto& c : S.claims) {
    const std::string frac = pct(c.instances ? static_cast<double>(c.holds) / c.instances : NAN) + " [" + pct(c.lo) + ", " + pct(c.hi) + "]";
    const std::string holds = std::to_string(c.holds) + "/" + std::to_string(c.instances);
    h << "<tr><td>" << esc(c.family) << "</td><td>" << esc(c.problem) << "</td><td>" << esc(c.claim) << "</td><td>"
      << esc(c.figure) << "</td><td>" << holds << "</td><td>" << frac << "</td></tr>\n";
    md << "| " << c.family << " | " << c.problem << " | " << c.claim << " | " << c.figure << " | " << holds << " | " << frac << " |\n";
  }
  h << "</table>\n";
  md << "\n";
}

}  // namespace

std::vector<ReportSection> significance_sections(ReportContext& ctx) {
  if (!ctx.significance) return {};
  const Significance& S = *ctx.significance;
  ReportSection sec;
  sec.id = "significance";
  sec.title = "Significance";
  std::ostringstream h, md;
  std::istringstream lines(significance_summary(S));
  for (std::string line; std::getline(lines, line);) {
    h << "<p>" << esc(line) << "</p>\n";
    md << line << "\n\n";
  }
  claims_table(S, h, md);
  for (const auto& f : S.families) {
    if (f.solvers.size() < 2) continue;
    std::vector<size_t> idx;
    std::vector<double> r;
    rank_order(f, idx, r);
    const auto cliques = cd_cliques(r, f.nemenyi_cd);
    const std::string name = "cd-" + slug(f.family) + "-" + slug(f.problem);
    cd_print_figure(f, idx, r, cliques, name, ctx.plotter);
    const std::string title = "Critical-difference diagram: " + f.family + " (" + f.problem + ")";
    const std::string caption = "Mean Friedman ranks over " + std::to_string(f.instances) +
                                " instances (1 = best; a solver's value on an instance is its median over repetitions). "
                                "Bars join solvers whose mean ranks differ by at most the Nemenyi critical difference CD = " +
                                show(f.nemenyi_cd, "{:.3g}") + " (alpha " + show(S.options.alpha, "{:g}") +
                                "): they are not significantly different. Friedman chi2 = " + show(f.chi2, "{:.4g}") +
                                ", p = " + show(f.p, "{:.3g}") + ".";
    sec.figures.push_back({name, title, caption});
    sec.charts.push_back(cd_chart(f, idx, r, cliques, S.options.alpha, title, caption));
  }
  sec.html = h.str();
  sec.markdown = md.str();
  return {sec};
}

}  // namespace areabench::runner
