#pragma once
// Scaling curves of the Google Benchmark binaries (bench/README.md, "Scaling curves"): each
// benchmark runs a family of sizes itself, single-threaded, times every point by the thread's CPU
// time (robust to other processes sharing the cores) and reports the measured points beside the
// least-squares slope of log(cost) against log(size) and the exponent the algorithm predicts.
#include <benchmark/benchmark.h>

#include <time.h>

#include <cmath>
#include <string>
#include <vector>

namespace areabench::bench {

// CPU seconds of the calling thread.
inline double thread_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Least-squares slope of log(y) against log(x) (both positive; NaN for fewer than 2 distinct x).
inline double loglog_slope(const std::vector<double>& x, const std::vector<double>& y) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(x.size());
  for (size_t i = 0; i < x.size(); ++i) {
    const double a = std::log(x[i]), b = std::log(y[i]);
    sx += a, sy += b, sxx += a * a, sxy += a * b;
  }
  const double d = n * sxx - sx * sx;
  return d > 0 ? (n * sxy - sx * sy) / d : std::nan("");
}

// Thread CPU seconds per call of f: one warm-up call, then calls until at least min_s.
template <class F>
double cpu_per_call(F&& f, double min_s = 0.2) {
  f();
  int n = 0;
  const double t0 = thread_cpu_s();
  double t = t0;
  while (n == 0 || t - t0 < min_s) {
    f();
    ++n;
    t = thread_cpu_s();
  }
  return (t - t0) / n;
}

// One measured point of a scaling curve: the size, its CPU seconds and a count of the work done
// (arc costs, evaluations, flops of the cost model, PE runs; 0 when there is none).
struct ScalingPoint {
  double size, cpu_s, count;
};

// Counters: t_<size>_s per point (the size rounded to an integer), fitted_exponent_time,
// fitted_exponent_<count_name> (when count_name is not empty), expected_exponent and
// time_ratio_last_vs_first (the last point's CPU time over the first's, same run).
inline void report_fit(benchmark::State& state, const std::vector<ScalingPoint>& pts, double expected,
                       const std::string& count_name = "arcs") {
  std::vector<double> x, t, a;
  for (const ScalingPoint& q : pts) {
    x.push_back(q.size), t.push_back(q.cpu_s), a.push_back(q.count);
    state.counters["t_" + std::to_string(static_cast<long long>(std::llround(q.size))) + "_s"] = q.cpu_s;
  }
  state.counters["fitted_exponent_time"] = loglog_slope(x, t);
  if (!count_name.empty()) state.counters["fitted_exponent_" + count_name] = loglog_slope(x, a);
  state.counters["expected_exponent"] = expected;
  if (!pts.empty() && pts.front().cpu_s > 0) state.counters["time_ratio_last_vs_first"] = pts.back().cpu_s / pts.front().cpu_s;
}

}  // namespace areabench::bench
