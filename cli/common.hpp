#pragma once
// Shared pieces of the areabench subcommands.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "areabench/objective.hpp"
#include "areabench/runner/database.hpp"
#include "areabench/runner/solve_json.hpp"
#include "areabench/solver.hpp"

namespace areabench::cli {

using json = nlohmann::json;

// Exit codes: 0 success, 1 internal failure, 2 bad input (file, field, path, spec, option),
// 3: `solve` ran but the solver does not handle the problem (status unsupported, no solution).
constexpr int kExitOk = 0, kExitFailure = 1, kExitBadInput = 2, kExitUnsupported = 3;
// The footer of every --help (and of the man page).
inline constexpr const char* kExitCodesHelp =
    "Exit codes: 0 success (solve: also status timeout, with the best solution found); 1 internal failure "
    "(solve: status error or invalid); 2 bad input (the message names the file, the field or option, and what "
    "was expected); 3 solve ran but the solver does not handle the problem (status unsupported).";

// Thrown by a subcommand to end with an exit code after printing `what()` to stderr.
struct Exit {
  int code;
  std::string message;
};

// Each subcommand registers itself with the app and sets the callback that runs it.
using CommandAdder = void (*)(CLI::App& app);

// "z0,z1,..." metres, decimal numbers only (no hex, no empty item, no trailing comma); throws
// Exit{2} naming the option and the waypoint.
std::vector<double> parse_depths(const std::string& text, const std::string& option = "--path");
// Strict option values; each throws Exit{2} "OPTION = 'text': expected ...".
double parse_seconds_option(const std::string& option, const std::string& text);  // finite, >= 0
long long parse_int_option(const std::string& option, const std::string& text, long long lo, long long hi,
                           const std::string& meaning = "");
std::uint64_t parse_seed_option(const std::string& option, const std::string& text);  // [0, 2^63-1]
// The `solve --json` pieces live in the runner library (shared with the Python module).
using runner::objectives_json;
using runner::summary_json;
// 6 significant digits; a NaN or infinite value is never printed as a result: NumericalError
// (exit 1).
std::string format_value(double v);
// Prints JSON to stdout with a trailing newline. guard: a NaN or infinite number anywhere is a
// NumericalError naming its JSON path (exit 1), never printed as null; off only for the report
// of a run that already failed (exit 1 follows).
void print_json(const json& j, bool guard = true);
// NumericalError naming the first non-finite number of j (its JSON path).
void require_finite_json(const json& j, const std::string& what);
// Text output: how the totals of `v` add up ("posterior_total = prior_total - reduction +
// unresolved_total, ...") when it holds an .unresolved_total figure, else "".
std::string totals_note(const std::vector<ObjectiveValue>& v);

// areabench::write_file_atomic (areabench/fileio.hpp: the output-path policy): `option` names the
// CLI option in errors (exit 2).
void write_file_atomic(const std::string& path, const std::string& text, const std::string& option = "--out");

// `mpirun -np K areabench evaluate|solve ...`: while alive, the command's Monte-Carlo loops are
// split over the ranks (areabench/distribute.hpp, figures identical to one process) and only rank
// 0 prints to stdout and writes files (write_file_atomic above). Without a launcher: nothing.
class McRanks {
 public:
  McRanks();
  ~McRanks();
  McRanks(const McRanks&) = delete;
  McRanks& operator=(const McRanks&) = delete;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The `export` subcommand group, created on first use: every `export <what>` adds itself here
// (cmd_export_*.cpp), so the adders stay independent of each other.
CLI::App& export_group(CLI::App& app);

// --instance / --solver / --problem / --experiment filters of the database readers (compare,
// report, export runs); `into` receives the values.
void add_run_filter_options(CLI::App& c, runner::RunFilter& into);

}  // namespace areabench::cli
