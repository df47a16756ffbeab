#pragma once
// `areabench export runs`: per-run traces out of the results database in formats other tools
// read (definitions and column lists in bench/runner/README.md, "Exports").
// - csv: one row per run (full precision, round-trip doubles), the same rows as `compare --runs`.
// - iohanalyzer: IOHanalyzer's custom-CSV format (one row per incumbent improvement: evaluation
//   counter, best-so-far value, function / algorithm / dimension / run ids), loaded with the GUI's
//   "use custom csv format" or IOHanalyzer::read_pure_csv(path, "evaluations", "raw_y",
//   "function_id", "algorithm_id", "dimension", "run_id", maximization = TRUE).
// - ompl: an SQLite file in the schema of OMPL's benchmark database (experiments, plannerConfigs,
//   enums, runs, progress; as ompl_benchmark_statistics.py writes it), which Planner Arena opens.
#include <string>
#include <vector>

#include "areabench/runner/compare.hpp"
#include "areabench/runner/database.hpp"

namespace areabench::runner {

// One row per run. With `cmp` (the comparison of the same runs), adds the gap to the group's
// reference and the reference itself.
std::string format_runs_csv(const std::vector<StoredRun>& runs, const Comparison* cmp = nullptr);

// Throws std::invalid_argument when the runs mix maximised and minimised objectives (IOHanalyzer
// takes one direction per data set: filter with --problem).
std::string format_iohanalyzer_csv(const std::vector<StoredRun>& runs);

// Writes `path` by areabench::AtomicOutput (fileio.hpp: a regular file is replaced atomically; a
// symlink, device, FIFO or folder is refused, InputError).
void write_ompl_benchmark_db(const std::vector<StoredRun>& runs, const std::vector<StoredExperiment>& experiments,
                             const std::string& path);

// A double as the shortest text that reads back to the same value ("" for NaN / infinity).
std::string full_precision(double v);

}  // namespace areabench::runner
