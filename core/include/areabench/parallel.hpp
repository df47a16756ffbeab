#pragma once
// Dynamic job distribution over a few threads, each with its own state (a PE solver, scratch
// buffers). Used wherever independent PE runs or columns are spread over the cores.
#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace areabench {

// Threads to use for `requested` (0: all hardware threads, at least 1).
inline int resolve_thread_count(int requested) {
  if (requested > 0) return requested;
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

// Runs body(state, job) for every job in [0, jobs) on min(threads, jobs) threads, the caller's
// included; each thread first builds its own state with make_state(). Jobs are handed out one at
// a time. The first exception (from make_state or body) stops the hand-out and is rethrown once
// every thread has joined.
template <class MakeState, class Body>
void parallel_jobs(int jobs, int threads, MakeState&& make_state, Body&& body) {
  if (jobs <= 0) return;
  const int nt = std::max(1, std::min(threads, jobs));
  std::atomic<int> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto work = [&] {
    try {
      auto state = make_state();
      for (int job = next++; job < jobs; job = next++) body(state, job);
    } catch (...) {
      std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      next = jobs;
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < nt; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace areabench
