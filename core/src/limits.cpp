#include "areabench/limits.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "areabench/errors.hpp"

namespace areabench {

namespace {
void read_env(const char* name, double& v) {
  const char* e = std::getenv(name);
  if (!e || !*e) return;
  char* end = nullptr;
  const double x = std::strtod(e, &end);
  if (end == e || *end != '\0' || !std::isfinite(x) || !(x > 0))
    throw InputError("environment", name, std::string("expected a positive number, got '") + e + "'");
  v = x;
}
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

void check_memory(const std::string& file, const std::string& field, const std::string& what, double bytes) {
  const std::string m = over_memory(what, bytes);
  if (!m.empty()) throw InputError(file, field, m);
}

void check_work(const std::string& file, const std::string& field, const std::string& what, double ops) {
  const std::string m = over_work(what, ops);
  if (!m.empty()) throw InputError(file, field, m);
}

}  // namespace areabench
