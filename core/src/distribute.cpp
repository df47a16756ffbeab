#include "areabench/distribute.hpp"

#include <atomic>
#include <chrono>
#include <cstring>
#include <new>
#include <stdexcept>

#include "areabench/errors.hpp"

namespace areabench::dist {

namespace {

std::atomic<Backend*> g_backend{nullptr};
thread_local bool t_lockstep = false;  // the thread that installed the back end
thread_local bool t_inside = false;    // inside a split loop (nested loops run locally)
std::atomic<double> g_synced{0};       // rank 0's clock at the last exchange, s (read by any thread)
thread_local long long g_seq = 0;      // exchanges so far on the lockstep thread (divergence check)
std::atomic<long long> g_loops{0}, g_jobs{0}, g_local{0};

double steady_now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

// Failure kinds carried to the other ranks (the CLI maps the first two to exit code 2).
enum Kind : int { kNone = 0, kInput, kInfeasible, kInvalidArgument, kBadAlloc, kNumerical, kNotPd, kOther };

struct Failure {
  int kind = kNone;
  std::string what, file, field, expected;
};

Failure describe(const std::exception_ptr& p) {
  Failure f;
  if (!p) return f;
  try {
    std::rethrow_exception(p);
  } catch (const InputError& e) {
    f = {kInput, e.what(), e.file(), e.field(), e.expected()};
  } catch (const InfeasibleSolution& e) {
    f = {kInfeasible, e.what(), {}, {}, {}};
  } catch (const NumericalError& e) {
    f = {kNumerical, e.what(), {}, {}, {}};
  } catch (const NotPositiveDefinite& e) {
    f = {kNotPd, e.what(), {}, {}, {}};
  } catch (const std::invalid_argument& e) {
    f = {kInvalidArgument, e.what(), {}, {}, {}};
  } catch (const std::bad_alloc& e) {
    f = {kBadAlloc, e.what(), {}, {}, {}};
  } catch (const std::exception& e) {
    f = {kOther, e.what(), {}, {}, {}};
  } catch (...) {
    f = {kOther, "unknown exception", {}, {}, {}};
  }
  return f;
}

[[noreturn]] void throw_remote(const Failure& f, int from) {
  const std::string where = " (on MPI rank " + std::to_string(from) + ")";
  switch (f.kind) {
    case kInput:
      throw InputError(f.file, f.field, f.expected + where);
    case kInfeasible:
      throw InfeasibleSolution(f.what + where);
    case kInvalidArgument:
      throw std::invalid_argument(f.what + where);
    case kBadAlloc:
      throw std::bad_alloc();
    case kNotPd:
      throw NotPositiveDefinite(f.what + where);
    case kNumerical: {
      // NumericalError prefixes its own text: pass the part after the prefix.
      const std::string prefix = NumericalError("").what();
      throw NumericalError(f.what.substr(f.what.rfind(prefix, 0) == 0 ? prefix.size() : 0) + where);
    }
    default:
      throw std::runtime_error(f.what + where);
  }
}

// Little-endian-agnostic blob: values are copied byte for byte (all ranks run one build).
class Writer {
 public:
  template <class T>
  void put(const T& v) {
    const auto* p = reinterpret_cast<const char*>(&v);
    s_.append(p, sizeof(T));
  }
  void put_string(const std::string& v) {
    put(static_cast<std::uint64_t>(v.size()));
    s_ += v;
  }
  void put_doubles(const std::vector<double>& v) {
    put(static_cast<std::uint64_t>(v.size()));
    s_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(double));
  }
  std::string& str() { return s_; }

 private:
  std::string s_;
};

class Reader {
 public:
  explicit Reader(const std::string& s) : s_(s) {}
  template <class T>
  T get() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, s_.data() + off_, sizeof(T));
    off_ += sizeof(T);
    return v;
  }
  std::string get_string() {
    const auto n = get<std::uint64_t>();
    need(n);
    std::string v = s_.substr(off_, n);
    off_ += n;
    return v;
  }
  std::vector<double> get_doubles() {
    const auto n = get<std::uint64_t>();
    need(n * sizeof(double));
    std::vector<double> v(n);
    std::memcpy(v.data(), s_.data() + off_, n * sizeof(double));
    off_ += n * sizeof(double);
    return v;
  }

 private:
  void need(std::uint64_t n) const {
    if (off_ + n > s_.size()) throw std::logic_error("MPI split loop: truncated message from another rank");
  }
  const std::string& s_;
  std::size_t off_ = 0;
};

}  // namespace

void install(Backend* b) {
  g_backend = b;
  t_lockstep = b != nullptr;
  t_inside = false;
  g_synced = steady_now();
}

int rank() {
  Backend* b = g_backend;
  return b ? b->rank() : 0;
}
int size() {
  Backend* b = g_backend;
  return b ? b->size() : 1;
}

bool can_split() { return t_lockstep && !t_inside && size() > 1; }

double lockstep_seconds() { return size() > 1 ? g_synced.load() : steady_now(); }

void sync() {
  Split s("sync", 0, 0);
  s.run([] {}, [](int, double*) {}, [](int, const double*) {});
}

Counters counters() { return {g_loops.load(), g_jobs.load(), g_local.load()}; }
void reset_counters() {
  g_loops = 0;
  g_jobs = 0;
  g_local = 0;
}

Split::Split(const char* what, int jobs, int width) : what_(what), jobs_(std::max(0, jobs)), width_(std::max(0, width)) {
  active_ = can_split();
  if (active_) {
    rank_ = rank();
    size_ = size();
  }
  for (int j = 0; j < jobs_; ++j)
    if (mine(j)) local_.push_back(j);
}

Split::~Split() {
  if (entered_) t_inside = false;
}

void Split::enter() {
  t_inside = true;
  entered_ = true;
}

std::vector<double> Split::exchange(const std::vector<double>& rows, const std::exception_ptr& failure) {
  t_inside = false;
  entered_ = false;
  const long long seq = ++g_seq;
  const Failure mine_f = describe(failure);
  Writer w;
  w.put(seq);
  w.put_string(what_);
  w.put(jobs_);
  w.put(width_);
  w.put(mine_f.kind);
  w.put_string(mine_f.what);
  w.put_string(mine_f.file);
  w.put_string(mine_f.field);
  w.put_string(mine_f.expected);
  w.put_doubles(mine_f.kind == kNone ? rows : std::vector<double>{});
  std::vector<double> totals;
  for (double* v : totals_) totals.push_back(*v);
  w.put_doubles(totals);
  w.put(steady_now());
  const std::vector<std::string> blobs = g_backend.load()->allgather(w.str());
  if (static_cast<int>(blobs.size()) != size_) throw std::logic_error("MPI split loop: all-gather returned a wrong rank count");

  // Every rank reads every blob in rank order, so every rank takes the same branch below.
  std::vector<double> table(static_cast<std::size_t>(jobs_) * width_, 0.0);
  std::vector<double> sum(totals_.size(), 0.0);
  int failed = -1;
  Failure first;
  std::string diverged;
  for (int r = 0; r < size_; ++r) {
    Reader in(blobs[r]);
    const auto s = in.get<long long>();
    const std::string what = in.get_string();
    const int jobs = in.get<int>(), width = in.get<int>();
    Failure f;
    f.kind = in.get<int>();
    f.what = in.get_string();
    f.file = in.get_string();
    f.field = in.get_string();
    f.expected = in.get_string();
    const std::vector<double> got = in.get_doubles();
    const std::vector<double> tot = in.get_doubles();
    const double clock = in.get<double>();
    if (s != seq || what != what_ || jobs != jobs_ || width != width_ || tot.size() != totals_.size()) {
      if (diverged.empty())
        diverged = "rank " + std::to_string(r) + " is at exchange #" + std::to_string(s) + " '" + what + "' (" +
                   std::to_string(jobs) + " jobs), this rank at #" + std::to_string(seq) + " '" + what_ + "' (" +
                   std::to_string(jobs_) + " jobs)";
      continue;
    }
    if (r == 0) g_synced = clock;
    if (f.kind != kNone) {
      if (failed < 0) {
        failed = r;
        first = f;
      }
      continue;
    }
    std::size_t i = 0;
    for (int job = r; job < jobs_; job += size_, ++i) {
      if ((i + 1) * width_ > got.size())
        throw std::logic_error("MPI split loop '" + what_ + "': rank " + std::to_string(r) + " sent too few rows");
      std::memcpy(table.data() + static_cast<std::size_t>(job) * width_, got.data() + i * width_, width_ * sizeof(double));
    }
    for (std::size_t k = 0; k < sum.size(); ++k) sum[k] += tot[k];
  }
  if (!diverged.empty())
    throw std::logic_error(
        "MPI ranks diverged (a decision of the solve differed between ranks, e.g. one read the "
        "clock): " +
        diverged);
  if (failed >= 0) {
    if (failed == rank_) std::rethrow_exception(failure);
    throw_remote(first, failed);
  }
  for (std::size_t k = 0; k < sum.size(); ++k) *totals_[k] = sum[k];
  if (jobs_ > 0) {
    ++g_loops;
    g_jobs += jobs_;
    g_local += static_cast<long long>(local_.size());
  }
  return table;
}

}  // namespace areabench::dist
