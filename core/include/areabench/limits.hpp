#pragma once
// Limits on what a set-up may allocate or compute, checked BEFORE allocating: every count derived
// from user numbers (samples per path, graph arcs, OA / SVP / TL / PE grid sizes, Jacobian
// columns) is computed in double (no integer overflow) and compared with these limits; above one
// the input is refused with an InputError (exit 2) that states the limit and how to raise it.
// Documented in instances/README.md ("Limits").
#include <optional>
#include <string>

namespace areabench {

struct Limits {
  double max_memory_mb = 2048;  // AREABENCH_MAX_MEMORY_MB: estimated peak memory of one set-up
  double max_work = 2e10;       // AREABENCH_MAX_WORK: elementary operations of one set-up (e.g. PE grid cells x marches)
  double max_samples = 2e6;     // AREABENCH_MAX_SAMPLES: CTD samples along one path
  double max_arcs = 5e6;        // AREABENCH_MAX_ARCS: arcs of the path graph
  // AREABENCH_MEMO_MB: default cap of a memo table that grows with the number of points scored
  // (the yoyo objective's score and per-truth tables, the parameter solvers' point memo;
  // lru_cache.hpp). Exceeding it evicts, never refuses: results are unchanged, only recomputed.
  double memo_mb = 256;
  // AREABENCH_MAX_MC_WORK: elementary operations of one Monte-Carlo evaluation set by problem or
  // objective options (PE runs x range steps x depth points x Pade terms; the reference routing
  // test evaluation, 160 truths x 7 candidates x 20 realizations on mb06-b5, is about 8e10).
  double max_mc_work = 1e12;
  // AREABENCH_MAX_INPUT_MB: size of an input file read whole (instances, suites, policies, CSV
  // logs, ram.in, solutions; fileio.hpp).
  double max_input_mb = 256;
};

// The limits in force: defaults, overridden by the environment variables above (a positive
// decimal number; anything else is an InputError naming the variable). Read once per call.
Limits limits();

// The value of a limit variable: empty when unset or set to ""; a positive decimal number
// (integer: decimal digits, at most 2^31 - 1), else an InputError("environment", name, ...).
std::optional<double> env_limit(const char* name, bool integer);

// Every AREABENCH_* variable a command may read, parsed strictly (the CLI calls it first): the
// limits above, the integer limits of parameters (AREABENCH_MAX_THREADS, ..._GA_MAX_POP,
// ..._IPOPT_MAX_GROUPS, ..._OMPL_MAX_SAMPLES, ..._MC_MAX_TRUTHS, ..._MC_MAX_REALIZATIONS) and
// AREABENCH_KERNEL (portable | avx2). Throws InputError naming the variable.
void check_environment();

// Throws InputError(file, field, ...) when `count` (a double, never overflowing) exceeds
// `limit`. `what` says what is counted ("CTD samples along the longest path"); `env` names the
// variable that raises the limit.
void check_limit(const std::string& file, const std::string& field, const std::string& what, double count, double limit,
                 const char* env);
// The same for an estimated memory need in bytes against Limits::max_memory_mb.
void check_memory(const std::string& file, const std::string& field, const std::string& what, double bytes);
// The same for an estimated number of elementary operations against Limits::max_work.
void check_work(const std::string& file, const std::string& field, const std::string& what, double ops);
// Monte-Carlo work of options (problem / objective parameters, e.g. "yoyo_params: truths=..,
// realizations=.."): `pe_runs` PE marches of `march_ops` operations each against max_mc_work and
// `doubles` numbers held at once against max_memory_mb. Throws std::invalid_argument (exit 2)
// "OPTIONS: expected ... about X operations (N PE runs), above the limit ... (set VAR to raise it)".
void check_mc_options(const std::string& options, double pe_runs, double march_ops, double doubles);
// The messages alone ("" when within the limit), for layers that throw their own error type.
std::string over_memory(const std::string& what, double bytes);
std::string over_work(const std::string& what, double ops);

}  // namespace areabench
