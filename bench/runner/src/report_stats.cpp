#include "report_stats.hpp"

#include "areabench/runner/report.hpp"
#include "gnuplot_run.hpp"
#include "areabench/fileio.hpp"
#include "report_text.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace areabench::runner {

namespace {

namespace fs = std::filesystem;

std::string show(double v, fmt::format_string<double> f) {
  if (!std::isfinite(v)) return "-";
  return fmt::vformat(fmt::string_view(f), fmt::make_format_args(v));  // f checked at compile time
}

std::string pct(double v) { return std::isfinite(v) ? show(100 * v, "{:.3g}") + " %" : "-"; }

std::string esc(const std::string& s) { return html_escape(s); }

std::string gq(const std::string& s) { return gnuplot_plain_quote(s); }

std::string slug(const std::string& s) { return file_slug(s, '_'); }

// Pairs (i < j in rank order) whose mean ranks differ by more than the CD.
struct Decision {
  std::string better, worse;
  double diff;
};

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

StatsSection significance_section(const Comparison& C, const Significance& S, const std::vector<StoredRun>& runs,
                                  const std::string& gnuplot, const std::string& dir) {
  (void)C;
  (void)runs;
  StatsSection out;
  fs::create_directories(fs::path(dir) / "data");
  std::ostringstream h, md;
  const std::string summary = significance_summary(S);
  h << "<h2>Significance</h2>\n";
  md << "## Significance\n\n";
  {
    std::istringstream lines(summary);
    std::string line;
    while (std::getline(lines, line)) {
      h << "<p>" << esc(line) << "</p>\n";
      md << line << "\n\n";
    }
  }
  for (const auto& f : S.families) {
    const int k = static_cast<int>(f.solvers.size());
    if (k < 2) continue;
    std::vector<size_t> idx(f.solvers.size());
    for (size_t i = 0; i < idx.size(); ++i) idx[i] = i;
    std::stable_sort(idx.begin(), idx.end(), [&](size_t x, size_t y) { return f.mean_ranks[x] < f.mean_ranks[y]; });
    std::vector<double> r;
    for (size_t i : idx) r.push_back(f.mean_ranks[i]);
    const auto cliques = cd_cliques(r, f.nemenyi_cd);
    // Layout (data coordinates): rank axis at y = 0 from 1 to k, CD bar above it, clique bars
    // below it, then one row per solver, left half labelled on the left, right half on the right.
    const int half = (k + 1) / 2;
    const double w = 0.35 * k + 1.5;  // room for the labels on each side
    const double y0 = -0.6 - 0.25 * static_cast<double>(cliques.size());
    std::ostringstream b;
    b << "unset key\nunset border\nunset xtics\nunset ytics\nset lmargin 1\nset rmargin 1\nset tmargin 1\nset bmargin 1\n";
    b << "set xrange [" << 1 - w << ":" << k + w << "]\nset yrange [" << y0 - half - 0.6 << ":2.2]\n";
    b << "set title \"" << gq(f.family + " (" + f.problem + ", " + std::to_string(f.instances) + " instances): mean rank, 1 = best") << "\" noenhanced\n";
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
      const std::string name = f.solvers[idx[i]] + " (" + show(r[i], "{:.2f}") + ")";
      line(r[i], 0, r[i], y, 1);
      if (left) {
        line(r[i], y, 0.8, y, 1);
        label(name, 0.7, y, "right");
      } else {
        line(r[i], y, k + 0.2, y, 1);
        label(name, k + 0.3, y, "left");
      }
    }
    b << "plot NaN notitle\n";
    const std::string name = "cd-" + slug(f.family) + "-" + slug(f.problem);
    const int height = 170 + 34 * half + 18 * static_cast<int>(cliques.size());
    const std::string d = fs::absolute(dir).string();
    std::ostringstream head;
    head << "set encoding utf8\nset terminal svg size 900," << height
         << " dynamic enhanced font 'Helvetica,12' background '#ffffff'\n";
    const std::string tail = b.str() + "set output\n";
    const std::string script = d + "/data/" + name + ".gp";  // kept for re-plotting by hand
    write_file_atomic(script, head.str() + "set output '" + name + ".svg'\n" + tail, "report --out");
    const std::string log = d + "/data/" + name + ".log";
    const std::string svg_path = d + "/" + name + ".svg";
    check_output_path(svg_path, "report --out");  // before gnuplot's work
    std::string svg;
    const int rc = run_gnuplot_svg(gnuplot, d, head.str(), tail, log, &svg);
    if (rc != 0)
      throw std::runtime_error("gnuplot failed on figure '" + name + "' (exit status " + std::to_string(rc) + "; script " +
                               script + ", log " + log + ")");
    write_file_atomic(svg_path, svg, "report --out");
    out.figures.push_back(name);
    const std::string title = "Critical-difference diagram: " + f.family + " (" + f.problem + ")";
    const std::string caption = "Mean Friedman ranks over " + std::to_string(f.instances) +
                                " instances (1 = best; a solver's value on an instance is its median over repetitions). "
                                "Bars join solvers whose mean ranks differ by at most the Nemenyi critical difference CD = " +
                                show(f.nemenyi_cd, "{:.3g}") + " (alpha " + show(S.options.alpha, "{:g}") +
                                "): they are not significantly different. Friedman chi2 = " + show(f.chi2, "{:.4g}") +
                                ", p = " + show(f.p, "{:.3g}") + ".";
    h << "<figure><img src=\"" << name << ".svg\" alt=\"" << esc(title) << "\"><figcaption><b>" << esc(title) << ".</b> "
      << esc(caption) << " (<a href=\"" << name << ".svg\">SVG</a>)</figcaption></figure>\n";
    md << "![" << title << "](" << name << ".svg)\n\n*" << title << ".* " << caption << "\n\n";
  }
  if (!S.claims.empty()) {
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
  out.html = h.str();
  out.markdown = md.str();
  return out;
}

}  // namespace areabench::runner
