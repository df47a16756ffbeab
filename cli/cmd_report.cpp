// areabench report --out DIR: static HTML + Markdown report with gnuplot figures (SVG and PNG).
#include <iostream>

#include "areabench/runner/database.hpp"
#include "areabench/runner/report.hpp"
#include "common.hpp"

namespace areabench::cli {

void add_report(CLI::App& app) {
  auto* c = app.add_subcommand("report", "Write an offline HTML report with gnuplot figures from the results database");
  struct Opts {
    std::string db = "results/areabench.sqlite", out;
    double solved_gap = 0.01;
    int family_figures = 1;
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
  add_run_filter_options(*c, o->filter);
  c->callback([=] {
    runner::Database db(o->db, true);
    runner::ReportOptions ro;
    ro.out_dir = o->out;
    ro.compare.solved_gap = o->solved_gap;
    ro.family_figures = o->family_figures;
    ro.experiments = runner::load_experiments(db);
    ro.database = o->db;
    const auto files = runner::write_report(runner::load_runs(db, o->filter), ro);
    std::cout << files.html << "\n" << files.markdown << "\n" << files.figures.size() << " figures (SVG + PNG)\n";
  });
}

}  // namespace areabench::cli
