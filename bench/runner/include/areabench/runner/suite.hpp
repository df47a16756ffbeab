#pragma once
// Benchmark suites (instances/suites/*.json, format in instances/suites/README.md): which
// instances, problems, solver specs, repetitions and budgets make up a sweep. A suite expands
// into a deterministic list of runs; each run has a stable key (for resume) and a seed derived
// from (suite seed, instance content hash, solver spec, repetition).
#include <cstdint>
#include <string>
#include <vector>

#include "areabench/instance.hpp"
#include "areabench/solver.hpp"

namespace areabench::runner {

struct SuiteInstance {
  Instance instance;
  std::string source;  // file path, or "generate:FAMILY/seed/index" for generated instances
};

// Repetitions of a stochastic solver when a suite file sets none.
inline constexpr int kDefaultRepetitions = 10;

// A solver outside the binary: a process speaking the ask-tell protocol on its stdin/stdout
// (docs/protocol/README.md), from a suite entry {"external": {...}} or `solve --external`.
struct ExternalSolver {
  std::string name, version;
  std::vector<std::string> command;  // argv, no shell; command[0] searched on PATH when it has no '/'
  std::string cwd;                   // working directory of the process ("": the runner's)
  double grace_s = 5;                // after the time budget (or the stop message): time to answer, s
  double idle_timeout_s = 300;       // without a time budget: longest silence between messages, s
};

struct SuiteSolver {
  std::string spec;       // canonical "name:k=v" (parameters equal to their defaults dropped);
                          // external solvers: external_solver_spec(name, version)
  int repetitions = 1;
  Budget budget;
  double hard_limit_s = 0;  // wall time after which the run's process is killed; 0: none
  // From "*": runs only on the suite's problems whose decision spaces the solver takes
  // (solver_takes_problem); a solver named explicitly runs on every problem.
  bool wildcard = false;
  ExternalSolver external;  // set (name non-empty) for an {"external": ...} entry
  bool is_external() const { return !external.name.empty(); }
};

struct Suite {
  std::string name, file;
  std::uint64_t seed = 1;
  std::vector<SuiteInstance> instances;
  std::vector<std::string> problems;  // problem specs, canonical
  std::vector<SuiteSolver> solvers;
  // The suite-level defaults every solver entry starts from.
  Budget budget;
  int repetitions = kDefaultRepetitions;
  double hard_limit_s = 0;
};

struct RunSpec {
  int instance = 0;          // index into Suite::instances
  std::string problem;       // problem spec
  int solver = 0;            // index into Suite::solvers
  int repetition = 0;        // 0-based
  std::uint64_t seed = 0;    // < 2^63 (fits an SQLite integer)
  std::string key;           // unique identity of the run in a database (resume)
};

// Parses and validates a suite file: unknown fields, unknown solvers/problems/parameters,
// globs that match nothing and malformed budgets are InputError naming the file and the field.
Suite load_suite(const std::string& path);
Suite parse_suite(const std::string& text, const std::string& file);

// Every (instance, problem, solver, repetition) of the suite, in a fixed order.
std::vector<RunSpec> expand_runs(const Suite& s);

// The run key: INSTANCE_HASH|PROBLEM|SOLVER_SPEC|t=TIME,e=EVALS|seed=SUITE_SEED|rep=R.
std::string run_key(const std::string& instance_hash, const std::string& problem, const std::string& solver_spec,
                    const Budget& budget, std::uint64_t suite_seed, int repetition);

// "name:k=v" with keys sorted and values equal to the registered defaults dropped; throws
// std::invalid_argument for an unknown solver or parameter.
std::string canonical_solver_spec(const std::string& spec);
std::string canonical_problem_spec(const std::string& spec);

// A registered solver whose results do not depend on the seed (SolverInfo::stochastic false).
// Suites run it once unless its own entry sets "repetitions"; compare marks its cells. Unknown
// names (a database from another build) are not deterministic.
bool deterministic_solver(const std::string& spec);

// Run seed: FNV-1a 64 of "suite_seed|instance_hash|solver_spec|repetition", top bit cleared.
std::uint64_t run_seed(std::uint64_t suite_seed, const std::string& instance_hash, const std::string& solver_spec,
                       int repetition);

}  // namespace areabench::runner
