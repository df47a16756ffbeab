// areabench export runs: per-run traces out of the results database as CSV, IOHanalyzer CSV or an
// OMPL benchmark database (formats in bench/runner/include/areabench/runner/export.hpp).
#include <iostream>

#include "areabench/fileio.hpp"
#include "areabench/runner/database.hpp"
#include "areabench/runner/export.hpp"
#include "common.hpp"

namespace areabench::cli {

void add_export_runs(CLI::App& app) {
  auto* c = export_group(app).add_subcommand("runs", "Per-run traces from the results database: csv, iohanalyzer or ompl");
  struct Opts {
    std::string db = "results/areabench.sqlite", format = "csv", out;
    runner::RunFilter filter;
  };
  auto o = std::make_shared<Opts>();
  c->add_option("--db", o->db, "results database (default results/areabench.sqlite)");
  c->add_option("--format", o->format,
                "csv (one row per run), iohanalyzer (IOHanalyzer custom CSV, one row per improvement) or "
                "ompl (SQLite in OMPL's benchmark-database schema, for Planner Arena; needs --out)")
      ->required()
      ->check(CLI::IsMember({"csv", "iohanalyzer", "ompl"}));
  c->add_option("--out,-o", o->out, "output file (written atomically); csv and iohanalyzer default to stdout");
  add_run_filter_options(*c, o->filter);
  c->callback([=] {
    if (o->format == "ompl" && o->out.empty()) throw Exit{kExitBadInput, "export runs --format ompl: --out FILE is required (an SQLite file)"};
    if (!o->out.empty()) check_output_path(o->out, "--out");
    runner::Database db(o->db, true);
    const auto runs = runner::load_runs(db, o->filter);
    if (runs.empty()) throw Exit{kExitBadInput, "results database '" + o->db + "' holds no matching runs"};
    if (o->format == "ompl") {
      runner::write_ompl_benchmark_db(runs, runner::load_experiments(db), o->out);
      std::cerr << "areabench: " << runs.size() << " runs written to " << o->out << " (OMPL benchmark database)\n";
      return;
    }
    const std::string text = o->format == "csv" ? runner::format_runs_csv(runs, nullptr) : runner::format_iohanalyzer_csv(runs);
    if (o->out.empty()) std::cout << text;
    else write_file_atomic(o->out, text);
  });
}

}  // namespace areabench::cli
