#pragma once
// `areabench run`: executes every pending run of a suite and records it in the database.
//
// Isolation: by default every run is a forked child process (a crash, an abort or a solver that
// ignores its time budget cannot take the sweep down; the child is SIGKILLed at the run's hard
// limit and recorded as "timeout"). --jobs N keeps N children running at once. In-process mode
// (isolate = false) runs on threads, guarded by try/catch and the Budget only.
//
// Resume: runs whose key is already in the database are skipped, so re-running the same command
// after a crash or kill finishes the sweep; a recorded env-error (and, with RetryPolicy::errors,
// an error or a set-up kill) is run again and its row replaced. MPI (mpirun -np K): rank 0 owns the database and
// hands out runs; every rank parses the same suite (shared filesystem), so run k is the same
// (instance, problem, solver, repetition, seed) on every rank and the results equal a serial run.
// With distribute_truths every rank runs every run in lockstep (in process, one at a time) and
// only the Monte-Carlo loops are split; rank 0 records, the figures equal a one-rank run's.
#include <iosfwd>
#include <map>
#include <string>

#include "areabench/runner/database.hpp"
#include "areabench/runner/suite.hpp"

namespace areabench::runner {

struct SweepOptions {
  std::string db_path = "results/areabench.sqlite";
  int jobs = 1;           // concurrent runs on this process (rank 0 under MPI)
  bool isolate = true;    // fork a child per run
  int progress = -1;      // -1: a bar when the log stream is a terminal, else log lines; 0: lines; 1: bar
  std::ostream* log = nullptr;  // null: std::cerr
  RetryPolicy retry;            // which recorded runs are run again
  // Under MPI: false hands whole runs to the ranks; true runs every run on all ranks at once, its
  // Monte-Carlo truths and realizations split between them (areabench/distribute.hpp), in process.
  bool distribute_truths = false;
};

struct SweepSummary {
  bool root = true;       // false on MPI ranks > 0 (they record nothing)
  int ranks = 1;
  int total = 0, skipped = 0, executed = 0;
  std::map<std::string, int> statuses;  // of the runs executed now
  std::map<std::string, int> retried;   // recorded runs run again, by their recorded status
  double wall_s = 0;
  long long experiment_id = 0;
};

SweepSummary run_suite(const Suite& suite, const SweepOptions& o);

}  // namespace areabench::runner
