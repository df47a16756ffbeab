#pragma once
// Scaling section of `areabench report` (report_scaling.cpp, issue 13): for every generated
// family series whose points grade the graph size (size-1..size-5: the median node count rises
// with the point), per (problem, solver), the least-squares slope of log(CPU s) and of
// log(evaluations) against log(graph nodes) over the instances (each instance one point: the
// median over its repetitions), with the standard error and a 95 % Student-t interval, as a table
// (HTML and Markdown) and a log-log figure. Registered in report_sections.cpp.
#include <string>
#include <vector>

#include "areabench/runner/report.hpp"

namespace areabench::runner {

// Least-squares line log(y) = a + slope·log(x). se: standard error of the slope from the
// residuals (n - 2 degrees of freedom); [lo, hi]: slope ± t(0.975, n - 2)·se. valid: n >= 3 points,
// all x and y > 0 and finite, and x not all equal.
struct LogLogFit {
  bool valid = false;
  int n = 0;
  double slope = 0, intercept = 0, se = 0, lo = 0, hi = 0;
};
LogLogFit loglog_fit(const std::vector<double>& x, const std::vector<double>& y);

struct ScalingPoint {
  std::string instance;  // stored name
  int level = 0;         // family point (3 for size-3)
  double nodes = 0;      // graph nodes of the instance
  double cpu_s = 0, evaluations = 0;  // medians over the instance's completed runs
  int runs = 0;
};

struct ScalingFit {
  std::string series, problem, solver;  // series: the family without its point ("size")
  std::vector<int> levels;              // family points present, increasing
  std::vector<ScalingPoint> points;     // by level, then instance name
  LogLogFit cpu, evaluations;           // against nodes
};

// Every (series, problem, solver) with at least 3 family points whose median node counts rise
// strictly with the point, and at least 3 instances. Runs with status error or without a
// positive CPU time are left out; bundled instances never enter.
std::vector<ScalingFit> scaling_fits(const std::vector<StoredRun>& runs);

// One section per (series, problem) with fits (none when there is none).
std::vector<ReportSection> scaling_sections(ReportContext& ctx);

}  // namespace areabench::runner
