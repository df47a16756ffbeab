#include "areabench/solver.hpp"

#include "areabench/budget.hpp"
#include "areabench/distribute.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace areabench {

const char* to_string(DecisionSpace s) {
  switch (s) {
    case DecisionSpace::GraphPath:
      return "graph_path";
    case DecisionSpace::ContinuousDepths:
      return "continuous_depths";
    case DecisionSpace::IntegerReal:
      return "integer_real";
    case DecisionSpace::Policy:
      return "policy";
    case DecisionSpace::FleetPaths:
      return "fleet_paths";
  }
  return "?";
}

const char* to_string(SolveStatus s) {
  switch (s) {
    case SolveStatus::Optimal:
      return "optimal";
    case SolveStatus::Feasible:
      return "feasible";
    case SolveStatus::Timeout:
      return "timeout";
    case SolveStatus::Unsupported:
      return "unsupported";
    case SolveStatus::Invalid:
      return "invalid";
    case SolveStatus::Error:
      return "error";
  }
  return "?";
}

SolveStatus status_from_string(const std::string& s) {
  for (auto st : {SolveStatus::Optimal, SolveStatus::Feasible, SolveStatus::Timeout, SolveStatus::Unsupported,
                  SolveStatus::Invalid, SolveStatus::Error})
    if (s == to_string(st)) return st;
  throw std::invalid_argument("unknown solve status '" + s + "'");
}

const char* to_string(Sense s) { return s == Sense::Maximize ? "max" : "min"; }

Sense sense_from_string(const std::string& s) {
  if (s == "max") return Sense::Maximize;
  if (s == "min") return Sense::Minimize;
  throw std::invalid_argument("unknown objective sense '" + s + "': expected max or min");
}

bool Problem::has_space(DecisionSpace s) const {
  for (auto x : spaces())
    if (x == s) return true;
  return false;
}

namespace {
// Under MPI Monte-Carlo distribution (areabench/distribute.hpp) the budget reads rank 0's clock
// as of the last exchange, the same on every rank, so that every rank stops at the same point.
std::chrono::steady_clock::time_point context_now() {
  if (dist::size() <= 1) return std::chrono::steady_clock::now();
  return std::chrono::steady_clock::time_point(
      std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(dist::lockstep_seconds())));
}
}  // namespace

SolveContext::SolveContext(Problem& p, const SolveOptions& o)
    : problem_(p), options_(o), t0_(context_now()), wall_t0_(std::chrono::steady_clock::now()) {
  evals0_ = p.objective().evaluations();
  segs0_ = p.objective().segment_evaluations();
}

double SolveContext::elapsed_s() const { return std::chrono::duration<double>(context_now() - t0_).count(); }

long long SolveContext::evaluations() const { return problem_.objective().evaluations() - evals0_; }

bool SolveContext::out_of_budget() const {
  const auto& b = options_.budget;
  if (b.max_evaluations >= 0 && evaluations() >= b.max_evaluations) return true;
  // Under MPI distribution the lockstep clock moves only at exchanges: a solver looping on
  // memoised points would never see its time pass. Every rank checks at the same points, so a
  // check refreshes it (one small all-gather) whenever the limit is finite.
  if (std::isfinite(b.time_limit_s) && dist::can_split()) dist::sync();
  return elapsed_s() >= b.time_limit_s;
}

bool SolveContext::better(double a, double b) const { return problem_.objective().sense() == Sense::Maximize ? a > b : a < b; }

bool SolveContext::offer(const Solution& s, double value) {
  if (has_best_ && !better(value, best_value_)) return false;
  has_best_ = true;
  best_ = s;
  best_value_ = value;
  if (options_.progress) options_.progress({elapsed_s(), evaluations(), value});
  return true;
}

SolveSummary SolveContext::finish(SolveStatus status, std::string message) const {
  SolveSummary s;
  s.status = status;
  s.message = std::move(message);
  if (status != SolveStatus::Unsupported) s.solution = best_;
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_t0_).count();
  s.evaluations = evaluations();
  s.segment_evaluations = problem_.objective().segment_evaluations() - segs0_;
  return s;
}

void note_time_limit_overrun(SolveSummary& s, const Budget& b) {
  if (!std::isfinite(b.time_limit_s) || s.stats.count("time_limit_overrun_s")) return;
  if (!(s.wall_s > b.time_limit_s * (1 + kTimeLimitTolerance))) return;
  const double over = s.wall_s - b.time_limit_s;
  s.stats["time_limit_overrun_s"] = over;
  char buf[160];
  std::snprintf(buf, sizeof buf, "time limit %g s overrun by %.3g s (%.0f %%)", b.time_limit_s, over,
                b.time_limit_s > 0 ? 100 * over / b.time_limit_s : 100.0);
  s.message += s.message.empty() ? buf : std::string("; ") + buf;
}

}  // namespace areabench
