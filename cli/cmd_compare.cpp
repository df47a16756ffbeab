// areabench compare: per instance and solver statistics, win rates, performance profiles and
// runtime ECDFs from the results database (definitions in bench/runner/include/.../compare.hpp).
#include <iostream>

#include "areabench/fileio.hpp"
#include "areabench/runner/compare.hpp"
#include "areabench/runner/database.hpp"
#include "areabench/runner/export.hpp"
#include "areabench/runner/significance.hpp"
#include "common.hpp"

namespace areabench::cli {

void add_compare(CLI::App& app) {
  auto* c = app.add_subcommand("compare", "Compare solvers over the runs in the results database");
  struct Opts {
    std::string db = "results/areabench.sqlite", format = "md", out;
    double solved_gap = 0.01;
    bool runs = false;
    runner::RunFilter filter;
  };
  auto o = std::make_shared<Opts>();
  c->add_option("--db", o->db, "results database (default results/areabench.sqlite)");
  c->add_option("--format", o->format, "md (default), csv or json")->check(CLI::IsMember({"md", "csv", "json"}));
  c->add_option("--solved-gap", o->solved_gap, "time profile: gap (fraction) that counts as solved (default 0.01)")
      ->check(CLI::NonNegativeNumber);
  c->add_flag("--runs", o->runs, "with --format csv: one row per run (value, reference, gap, times, path) instead of per solver");
  c->add_option("--out,-o", o->out, "write to this file (atomically) instead of stdout");
  add_run_filter_options(*c, o->filter);
  c->callback([=] {
    if (o->runs && o->format != "csv") throw Exit{kExitBadInput, "compare: --runs needs --format csv"};
    if (!o->out.empty()) check_output_path(o->out, "--out");
    runner::Database db(o->db, true);
    runner::CompareOptions co;
    co.solved_gap = o->solved_gap;
    const auto runs = runner::load_runs(db, o->filter);
    const auto cmp = runner::compare(runs, co);
    if (cmp.runs == 0)
      throw Exit{kExitBadInput, "results database '" + o->db + "' holds no runs" +
                                    (o->filter.empty() ? "" : " matching the --instance/--solver/--problem/--experiment filters")};
    std::string text;
    if (o->format == "csv") {
      text = o->runs ? runner::format_runs_csv(runs, &cmp) : runner::format_csv(cmp);
    } else {
      const auto sig = runner::significance(cmp, runs);
      if (o->format == "md") {
        text = runner::format_markdown(cmp) + runner::format_significance_markdown(sig);
      } else {
        auto j = nlohmann::ordered_json::parse(runner::format_json(cmp));
        j["significance"] = nlohmann::ordered_json::parse(runner::format_significance_json(sig));
        text = j.dump(2) + "\n";
      }
    }
    if (o->out.empty()) std::cout << text;
    else write_file_atomic(o->out, text);
  });
}

}  // namespace areabench::cli
