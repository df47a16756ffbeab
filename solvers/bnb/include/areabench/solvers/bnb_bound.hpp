#pragma once
// The window bound of the branch-and-bound solver (solvers/bnb/bnb.cpp; the proof is in the header
// comment there): an upper bound on the SVP-variance reduction (Eq. 5.19) of every path that is a
// sum of per-column terms, each depending only on the waypoints of a short window of stages, so
// that its maximum over the completions of any prefix is a dynamic programme over the last few
// waypoints.
#include <functional>
#include <vector>

#include "areabench/graph.hpp"
#include "areabench/oa/oa.hpp"

namespace areabench::solvers {

struct WindowBoundOptions {
  int before = 2;  // segments of the window before a column's stage (see bnb.cpp)
  int after = 2;   // segments of the window from a column's stage on
  int threads = 1;  // threads for the tables (one column per job)
  // Upper limit on the window tuples of all columns together (table entries); wider windows are
  // narrowed, the longer side first, until they fit (down to one segment).
  long long max_tuples = 4'000'000;
  // Polled while the tables are built (from the table threads): when it returns true, the
  // columns not finished yet get the constant term R_c(all dominating data) instead of a table —
  // still a valid bound, only weaker (complete() is then false).
  std::function<bool()> stop;
  // Seconds left of the solver's budget (empty: no time limit). Read once, at the start of the
  // tables: the columns' conditionings (one Cholesky of the dominating data outside the window,
  // cubic in its count, which grows with the section) and tuples may take table_time_fraction of
  // it; a column whose predicted time no longer fits, or whose conditioning would exceed
  // AREABENCH_MAX_MEMORY_MB with `threads` columns at once, gets R_c(all dominating data) as its
  // term instead (valid by monotonicity, only weaker; computed by the banded OA, linear in the
  // section; monotone_columns() counts them). When even that cannot be computed (no time left,
  // or it fails), the prior variance Σ w_i σ_i² (valid: UR_ii <= σ_i²; prior_columns()).
  std::function<double()> seconds_left;
  // Share of the time left (seconds_left) that the tables may take (see above): the rest is the
  // search's.
  double table_time_fraction = 0.5;
};

// Elementary operations per second assumed by the solvers' set-up estimates (a conservative
// single-thread dense Cholesky rate on the 2-core reference machine, without AVX).
constexpr double kSetupFlopsPerSecond = 1e9;

class WindowBound {
 public:
  // Builds the tables for the SVP-variance objective of `model` on graph g. Cost: per column one
  // Cholesky of the dominating data outside its window plus one small incremental factorization
  // per window of waypoints (about levels^(before+after+1) of them).
  WindowBound(const PathGraph& g, const oa::OaModel& model, const WindowBoundOptions& o);

  int columns() const { return static_cast<int>(cols_.size()); }
  long long windows() const { return windows_; }  // window tuples evaluated in the tables
  bool complete() const { return incomplete_ == 0; }
  int incomplete_columns() const { return incomplete_; }
  int prior_columns() const { return prior_; }    // columns bounded by their prior variance (see options)
  int monotone_columns() const { return monotone_; }  // columns bounded by R_c(U): conditioning unaffordable
  // Largest working set of one column's conditioning (bytes, tabled or not: the estimate the
  // affordability test used) and the bytes of the tables and the DP values.
  double column_bytes() const { return column_bytes_; }
  double table_bytes() const;
  int before() const { return before_; }          // the window actually used (after max_tuples)
  int after() const { return after_; }
  // Upper bound on the reduction of the path with graph nodes nodes[0..N], (m/s)²·m².
  double path_bound(const std::vector<int>& nodes) const;
  // Sum of the terms whose window ends at waypoint k (k >= 1), given nodes[0..k].
  double step(const std::vector<int>& nodes, int k) const;
  // The best sum of the terms still open after nodes[0..k] over every completion (the DP value;
  // -infinity when the prefix has no completion). closed + completion bounds every completion.
  double completion(const std::vector<int>& nodes, int k) const;
  // max over all paths of path_bound: the root bound.
  double root() const;

 private:
  struct Column {
    int lo = 0, hi = 0;              // window waypoints lo..hi (segments lo..hi-1)
    std::vector<long long> stride;   // per waypoint lo..hi, into the table
    std::vector<double> table;       // term per window tuple, -infinity when infeasible
  };
  std::vector<std::vector<int>> plan_columns(const oa::OaModel& model, const WindowBoundOptions& o);
  void solve_dp(const std::vector<char>& reaches);
  long long tuple_index(const Column& c, const std::vector<int>& nodes) const;
  long long state_index(int k, const std::vector<int>& nodes) const;
  const PathGraph& g_;
  int N_ = 0, L_ = 1;
  std::vector<int> pos_;                       // node -> index within its stage
  std::vector<int> width_;                     // nodes per stage
  std::vector<Column> cols_;
  std::vector<std::vector<int>> ending_;       // columns whose window ends at waypoint k
  std::vector<std::vector<double>> V_;         // DP value per state of waypoint k
  std::vector<std::vector<long long>> sstride_;  // state strides per waypoint k (last L waypoints)
  long long windows_ = 0;
  int before_ = 0, after_ = 0, incomplete_ = 0, prior_ = 0, monotone_ = 0;
  double column_bytes_ = 0;
};

}  // namespace areabench::solvers
