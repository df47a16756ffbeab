// areabench run SUITE: the benchmark runner (bench/runner). Every pending (instance, problem,
// solver, repetition) of the suite is run in its own process and recorded in the SQLite database;
// re-running resumes. Under mpirun the runs are spread over the ranks, or (--distribute truths)
// every run is spread: its Monte-Carlo truths and realizations.
#include <iostream>
#include <stdexcept>

#include "areabench/runner/suite.hpp"
#include "areabench/runner/sweep.hpp"
#include "common.hpp"

namespace areabench::cli {

void add_run(CLI::App& app) {
  auto* c = app.add_subcommand("run", "Run a benchmark suite into the results database (resumes; MPI-aware)");
  struct Opts {
    std::string suite, db = "results/areabench.sqlite", distribute = "runs";
    int jobs = 1;
    bool in_process = false, no_bar = false, retry_errors = false;
  };
  auto o = std::make_shared<Opts>();
  c->add_option("SUITE", o->suite, "suite file (instances/suites/*.json)")->required();
  c->add_option("--db", o->db, "results database (default results/areabench.sqlite)");
  c->add_option("--jobs,-j", o->jobs, "runs executed at once on this process (default 1)")->check(CLI::Range(1, 256));
  c->add_option("--distribute", o->distribute,
                 "under mpirun: runs (default: whole runs to the ranks) or truths (every run on all ranks, its "
                 "Monte-Carlo truths and realizations split between them; same figures as one rank)")
      ->check(CLI::IsMember({"runs", "truths"}));
  c->add_flag("--in-process", o->in_process, "run solvers on threads of this process instead of forked children");
  c->add_flag("--no-progress-bar", o->no_bar, "plain log lines even on a terminal");
  c->add_flag("--retry-errors", o->retry_errors,
              "also run again the recorded runs of status error and those killed in problem set-up (env-error runs "
              "are always run again)");
  c->callback([=] {
    if (o->distribute == "truths" && o->jobs > 1)
      throw std::invalid_argument("run: --distribute truths runs one run at a time on all ranks; --jobs must be 1 (got " +
                                  std::to_string(o->jobs) + ")");
    const runner::Suite suite = runner::load_suite(o->suite);
    runner::SweepOptions so;
    so.db_path = o->db;
    so.jobs = o->jobs;
    so.isolate = !o->in_process;
    if (o->no_bar) so.progress = 0;
    so.retry.errors = o->retry_errors;
    so.distribute_truths = o->distribute == "truths";
    const runner::SweepSummary s = runner::run_suite(suite, so);
    if (!s.root) return;
    std::cout << "suite " << suite.name << ": " << s.executed << " runs executed, " << s.skipped << " skipped (already in "
              << o->db << "), " << s.total << " in total, " << format_value(s.wall_s) << " s";
    for (const auto& [status, n] : s.statuses) std::cout << (status == s.statuses.begin()->first ? "; " : ", ") << status << " " << n;
    std::cout << "\n";
    const auto env = s.statuses.find(runner::kEnvErrorStatus);
    if (env != s.statuses.end())
      std::cerr << "run: " << env->second << " run" << (env->second > 1 ? "s" : "")
                << " could not be attempted in this environment (status env-error, messages above or in the database);"
                   " fix the cause and run the same command again: they are retried\n";
  });
}

}  // namespace areabench::cli
