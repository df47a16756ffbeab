#pragma once
// Monte-Carlo work over the ranks of an MPI run (issue 25.4): the truths / realizations of one
// evaluation are split between the ranks, each rank computes its own with the same seeds a
// single process uses (seeds are per truth, never per rank), and an all-gather gives every rank
// the whole table, reduced afterwards in job order: the figures are bit-identical to one rank's.
//
// Execution model (SPMD, "lockstep"): every rank runs the same solve; only the Monte-Carlo loops
// are split. A loop is split only on the lockstep thread (the thread that installed the back
// end) and never inside another split loop, so every rank takes the same decisions. Anything
// that depends on the clock must read lockstep_seconds() (SolveContext does): rank 0's clock as
// of the last exchange, the same number on every rank (SolveContext::out_of_budget() refreshes
// it with sync() when the time limit is finite).
//
// No MPI here: the back end is provided by the MPI plugin (bench/runner, runner::mpi) and
// installed for the run; without one every Split is inactive (one rank computes everything).
#include <cstdint>
#include <exception>
#include <string>
#include <vector>

namespace areabench::dist {

// Collective byte all-gather of the MPI back end: every rank calls it in the same order and gets
// every rank's blob, in rank order.
class Backend {
 public:
  virtual ~Backend() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  virtual std::vector<std::string> allgather(const std::string& mine) = 0;
};

// Installs b (nullptr: uninstall) with the calling thread as the lockstep thread; the caller
// keeps b alive while installed.
void install(Backend* b);
// The installed back end's rank / size (0 / 1 without one).
int rank();
int size();
// True on the lockstep thread outside a split loop with a back end of >= 2 ranks installed.
bool can_split();
// Rank 0's steady clock in seconds as of the last exchange (sync() or a split loop), identical
// on every rank; without a back end the calling process's own steady clock.
double lockstep_seconds();
// Collective: an exchange with no jobs that refreshes lockstep_seconds() (the runner calls it as
// every run starts). No-op unless can_split().
void sync();

// Counters of the split loops of this process since the last reset (runner log lines, tests).
struct Counters {
  long long loops = 0;       // split loops run on >= 2 ranks
  long long jobs = 0;        // their jobs
  long long local_jobs = 0;  // of which this rank computed
};
Counters counters();
void reset_counters();

// One loop over jobs [0, jobs): job j is this rank's when j mod size == rank (all jobs when the
// split is inactive). Each rank computes its jobs' rows of `width` doubles (pack), run() exchanges
// them and every rank receives every row (unpack), in job order.
class Split {
 public:
  // `what` names the loop in the divergence check (the same text on every rank).
  Split(const char* what, int jobs, int width);
  ~Split();
  Split(const Split&) = delete;
  Split& operator=(const Split&) = delete;
  bool active() const { return active_; }
  bool mine(int job) const { return !active_ || job % size_ == rank_; }
  // This rank's jobs in increasing order (all jobs when inactive).
  const std::vector<int>& local_jobs() const { return local_; }
  // A value summed over the ranks after the exchange (rank order): pass this rank's part.
  void add_total(double* value) { totals_.push_back(value); }

  // Calls work() (computes this rank's jobs), then pack(job, row) for every local job; exchanges;
  // then unpack(job, row) for every job of the other ranks. An exception of work() or pack() on
  // any rank is thrown on every rank after the exchange (its type kept for InputError,
  // InfeasibleSolution, NotPositiveDefinite, NumericalError, std::invalid_argument and std::bad_alloc; on the rank it
  // came from, the original). Inactive: work() only.
  template <class Work, class Pack, class Unpack>
  void run(Work&& work, Pack&& pack, Unpack&& unpack) {
    if (!active_) {
      work();
      return;
    }
    std::exception_ptr failure;
    std::vector<double> rows;
    try {
      enter();
      work();
      rows.assign(local_.size() * static_cast<std::size_t>(width_), 0.0);
      for (std::size_t i = 0; i < local_.size(); ++i) pack(local_[i], rows.data() + i * width_);
    } catch (...) {
      failure = std::current_exception();
    }
    std::vector<double> all = exchange(rows, failure);
    for (int job = 0; job < jobs_; ++job)
      if (!mine(job)) unpack(job, all.data() + static_cast<std::size_t>(job) * width_);
  }

 private:
  void enter();
  // Leaves the loop, all-gathers, throws a failure of any rank; returns the jobs x width table.
  std::vector<double> exchange(const std::vector<double>& rows, const std::exception_ptr& failure);
  std::string what_;
  int jobs_, width_, rank_ = 0, size_ = 1;
  bool active_ = false, entered_ = false;
  std::vector<int> local_;
  std::vector<double*> totals_;
};

}  // namespace areabench::dist
