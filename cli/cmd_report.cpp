// areabench report --out DIR: an interactive offline HTML report (leaderboards, per-problem
// profiles and ECDFs, an explorer; ECharts embedded), summary.md, leaderboard.json, and gnuplot
// print figures (SVG).
#include <fmt/format.h>
#include <iostream>

#include "areabench/runner/database.hpp"
#include "areabench/runner/report.hpp"
#include "areabench/status_line.hpp"
#include "common.hpp"

namespace areabench::cli {

void add_report(CLI::App& app) {
  auto* c = app.add_subcommand("report", "Write an interactive offline HTML report (leaderboards, profiles, ECDFs, explorer) from the results database");
  struct Opts {
    std::string db = "results/areabench.sqlite", out;
    double solved_gap = 0.01;
    int family_figures = 1;
    std::string figures = "summary";
    runner::RunFilter filter;
  };
  auto o = std::make_shared<Opts>();
  c->add_option("--db", o->db, "results database (default results/areabench.sqlite)");
  c->add_option("--out,-o", o->out, "output folder (index.html, summary.md, figures)")->required();
  c->add_option("--solved-gap", o->solved_gap, "time profile: gap (fraction) that counts as solved (default 0.01)")
      ->check(CLI::NonNegativeNumber);
  c->add_option("--family-figures", o->family_figures,
                "per-instance figures for the first N instances of each generated family and problem (default 1; -1: all)")
      ->check(CLI::Range(-1, 1000000));
  c->add_option("--figures", o->figures,
                "gnuplot print figures (SVG): summary (per problem, default) or all (also every drawn group's maps, gaps, anytime)")
      ->check(CLI::IsMember({"summary", "all"}));
  add_run_filter_options(*c, o->filter);
  c->callback([=] {
    runner::Database db(o->db, true);
    runner::ReportOptions ro;
    ro.out_dir = o->out;
    ro.compare.solved_gap = o->solved_gap;
    ro.family_figures = o->family_figures;
    ro.figures = o->figures;
    ro.experiments = runner::load_experiments(db);
    ro.database = o->db;
    StatusLine status("report " + o->out);  // stderr, on a terminal only
    status.update("reading " + o->db);
    int figures = 0;
    ro.on_figure = [&](const std::string& name) { status.update(fmt::format("figure {} {}", ++figures, name)); };
    const auto files = runner::write_report(runner::load_runs(db, o->filter), ro);
    status.close();
    std::cout << files.html << "\n" << files.markdown << "\n" << files.figures.size() << " print figures (SVG)\n";
  });
}

}  // namespace areabench::cli
