#pragma once
// Solver interface (Ceres-style Options / Summary value types).
#include <chrono>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "areabench/problem.hpp"
#include "areabench/solution.hpp"

namespace areabench {

enum class SolveStatus {
  Optimal,      // proven optimal for the problem's objective (exhaustive, n >= N look-back)
  Feasible,     // a feasible solution, optimality not proven
  Timeout,      // budget ran out; solution is the best feasible found (may be empty)
  Unsupported,  // this solver cannot handle this problem's decision space; no solution
  Invalid,      // the solver produced or was given something infeasible
  Error,        // an exception or a numerical failure; message says which
};
const char* to_string(SolveStatus s);
SolveStatus status_from_string(const std::string& s);  // throws std::invalid_argument

struct Budget {
  double time_limit_s = std::numeric_limits<double>::infinity();
  long long max_evaluations = -1;  // -1: unlimited; counts Objective::evaluations()
};

// One improvement of the incumbent: what the benchmark runner records as an anytime curve.
struct ProgressEvent {
  double elapsed_s = 0;
  long long evaluations = 0;
  double best_value = 0;  // primary objective, its unit
};
using ProgressHook = std::function<void(const ProgressEvent&)>;

struct SolveOptions {
  Budget budget;
  std::uint64_t seed = 1;
  ProgressHook progress;  // may be empty
  Solution initial;       // optional warm start (--init)
};

struct SolveSummary {
  SolveStatus status = SolveStatus::Error;
  std::string message;
  Solution solution;
  double wall_s = 0;
  long long evaluations = 0;            // Objective::evaluations() during the solve
  long long segment_evaluations = 0;    // incremental pushes during the solve
  std::map<std::string, double> stats;  // solver-specific figures, units in the key ("arc_cost_s")
};

// Tracks time, evaluation budget and the incumbent; reports improvements through the hook.
// Solvers create one at the start of solve().
class SolveContext {
 public:
  SolveContext(Problem& p, const SolveOptions& o);
  double elapsed_s() const;
  long long evaluations() const;
  bool out_of_budget() const;  // time or evaluations exhausted
  // Offer a candidate with its primary value; returns true if it became the incumbent.
  bool offer(const Solution& s, double value);
  bool has_incumbent() const { return has_best_; }
  const Solution& best() const { return best_; }
  double best_value() const { return best_value_; }
  bool better(double a, double b) const;  // a strictly better than b for the objective's sense
  // Fills wall time, evaluation counts and the incumbent; status as given.
  SolveSummary finish(SolveStatus status, std::string message = {}) const;
  Problem& problem() { return problem_; }
  const SolveOptions& options() const { return options_; }

 private:
  Problem& problem_;
  const SolveOptions& options_;
  std::chrono::steady_clock::time_point t0_;       // the budget's clock (under MPI distribution: lockstep)
  std::chrono::steady_clock::time_point wall_t0_;  // this process's clock (SolveSummary::wall_s)
  long long evals0_ = 0, segs0_ = 0;
  bool has_best_ = false;
  Solution best_;
  double best_value_ = 0;
};

class Solver {
 public:
  virtual ~Solver() = default;
  virtual std::string name() const = 0;
  // Whether this solver handles the problem (decision space, size limits known up front).
  virtual bool supports(const Problem& p) const = 0;
  // Never throws for a problem it does not support: returns status Unsupported.
  virtual SolveSummary solve(Problem& p, const SolveOptions& o) = 0;
};

}  // namespace areabench
