#include "areabench/limits.hpp"

#include <charconv>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "areabench/errors.hpp"

namespace areabench {

namespace {
// Decimal numbers only: from_chars takes no hex, no leading '+' or blank, no "inf"/"nan".
std::optional<double> decimal(const char* e, bool integer) {
  const char* end = e + std::strlen(e);
  if (integer) {
    long long v = 0;
    const auto r = std::from_chars(e, end, v, 10);
    if (r.ec != std::errc() || r.ptr != end) return std::nullopt;
    return static_cast<double>(v);
  }
  double v = 0;
  const auto r = std::from_chars(e, end, v, std::chars_format::general);
  if (r.ec != std::errc() || r.ptr != end || !std::isfinite(v)) return std::nullopt;
  return v;
}

void read_env(const char* name, double& v) {
  if (const auto x = env_limit(name, false)) v = *x;
}

// Integer limits of solver/objective parameters (ParamSpec::limit_env), read where the parameter
// is parsed and checked here for every command.
constexpr const char* kIntegerLimitVars[] = {"AREABENCH_MAX_THREADS",      "AREABENCH_GA_MAX_POP",
                                             "AREABENCH_IPOPT_MAX_GROUPS", "AREABENCH_OMPL_MAX_SAMPLES",
                                             "AREABENCH_MC_MAX_TRUTHS",    "AREABENCH_MC_MAX_REALIZATIONS"};
}  // namespace

std::optional<double> env_limit(const char* name, bool integer) {
  const char* e = std::getenv(name);
  if (!e || !*e) return std::nullopt;
  const auto x = decimal(e, integer);
  if (!x || !(*x > 0) || (integer && *x > 2147483647.0))
    throw InputError("environment", name,
                     std::string("expected ") +
                         (integer ? "a positive integer (decimal digits, 1 .. 2147483647)"
                                  : "a positive finite decimal number (e.g. 4096 or 1e10; no hex, sign or spaces)") +
                         ", got '" + e + "'");
  return x;
}

void check_environment() {
  (void)limits();
  for (const char* v : kIntegerLimitVars) (void)env_limit(v, true);
  if (const char* e = std::getenv("AREABENCH_KERNEL"); e && *e && std::strcmp(e, "portable") != 0 && std::strcmp(e, "avx2") != 0)
    throw InputError("environment", "AREABENCH_KERNEL", std::string("expected portable or avx2, got '") + e + "'");
  if (const char* e = std::getenv("AREABENCH_OA"); e && *e && std::strcmp(e, "banded") != 0 && std::strcmp(e, "dense") != 0)
    throw InputError("environment", "AREABENCH_OA", std::string("expected banded or dense, got '") + e + "'");
  if (const auto t = env_limit("AREABENCH_OA_TOL", false); t && *t > 1e-3)
    throw InputError("environment", "AREABENCH_OA_TOL",
                     "expected a relative tolerance in (0, 1e-3], got '" + std::string(std::getenv("AREABENCH_OA_TOL")) + "'");
}

namespace {
std::string g(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}
}  // namespace

Limits limits() {
  Limits L;
  read_env("AREABENCH_MAX_MEMORY_MB", L.max_memory_mb);
  read_env("AREABENCH_MAX_WORK", L.max_work);
  read_env("AREABENCH_MAX_SAMPLES", L.max_samples);
  read_env("AREABENCH_MAX_ARCS", L.max_arcs);
  read_env("AREABENCH_MEMO_MB", L.memo_mb);
  read_env("AREABENCH_MAX_MC_WORK", L.max_mc_work);
  read_env("AREABENCH_MAX_INPUT_MB", L.max_input_mb);
  return L;
}

void check_limit(const std::string& file, const std::string& field, const std::string& what, double count, double limit,
                 const char* env) {
  if (std::isfinite(count) && count <= limit) return;
  throw InputError(file, field,
                   "a set-up within the limits: " + what + " would be about " + g(count) + ", above the limit of " + g(limit) +
                       (env && *env ? std::string(" (set ") + env + " to raise it)" : std::string(" (a fixed limit)")));
}

std::string over_memory(const std::string& what, double bytes) {
  const double mb = bytes / (1024.0 * 1024.0), lim = limits().max_memory_mb;
  if (std::isfinite(mb) && mb <= lim) return "";
  return "a set-up within the memory limit: " + what + " would need about " + g(mb) + " MB, above the limit of " + g(lim) +
         " MB (set AREABENCH_MAX_MEMORY_MB to raise it)";
}

std::string over_work(const std::string& what, double ops) {
  const double lim = limits().max_work;
  if (std::isfinite(ops) && ops <= lim) return "";
  return "a set-up within the limits: " + what + " would be about " + g(ops) + " operations, above the limit of " + g(lim) +
         " (set AREABENCH_MAX_WORK to raise it)";
}

void check_mc_options(const std::string& options, double pe_runs, double march_ops, double doubles) {
  const Limits L = limits();
  const double ops = pe_runs * march_ops;
  if (!(std::isfinite(ops) && ops <= L.max_mc_work))
    throw std::invalid_argument(options + ": expected a Monte-Carlo evaluation within the limits: about " + g(pe_runs) +
                                " PE runs of " + g(march_ops) + " operations = " + g(ops) + " operations, above the limit of " +
                                g(L.max_mc_work) + " (lower these options, or set AREABENCH_MAX_MC_WORK to raise it)");
  const std::string m = over_memory("the Monte-Carlo samples held (" + g(doubles) + " values)", 8.0 * doubles);
  if (!m.empty()) throw std::invalid_argument(options + ": expected " + m);
}

void check_memory(const std::string& file, const std::string& field, const std::string& what, double bytes) {
  const std::string m = over_memory(what, bytes);
  if (!m.empty()) throw InputError(file, field, m);
}

void check_work(const std::string& file, const std::string& field, const std::string& what, double ops) {
  const std::string m = over_work(what, ops);
  if (!m.empty()) throw InputError(file, field, m);
}

}  // namespace areabench
