#pragma once
// Adaptive-routing section of `areabench report` (report_routing.cpp), one per (instance,
// adaptive_routing problem): the Fig. 9-15 / 9-17 bar chart, the candidate tree over the prior σ
// and the per-test-truth choices. Registered in report_sections.cpp.
#include <cmath>
#include <string>
#include <vector>

#include "areabench/runner/report.hpp"

namespace areabench::runner {

std::vector<ReportSection> routing_sections(ReportContext& ctx);

// One family point of the "where adaptivity pays" table (issue 26): an (instance, adaptive_routing
// problem spec) with at least one adaptive rule (not static, not oracle) whose run stored
// routing_mc_tl.diff_vs_best_static. Points in the order of their first run.
struct AdaptivityPoint {
  std::string instance, problem, unit;
  // The adaptive rule with the smallest validation score (routing_mc_tl.validation_policy) when
  // every adaptive rule of the point stored one; else the smallest test mean (older runs,
  // power_truths=0), and chosen_on says which.
  std::string best_rule;
  std::string chosen_on;        // "validation (N truths)" or "test (no validation score stored)"
  int adaptive_rules = 0;
  double gain = 0, gain_se = 0;  // best adaptive − best static in hindsight, paired over the test truths
  double best_static = 0;
  int best_static_candidate = 0;
  double oracle_gain = std::nan(""), oracle_gain_se = std::nan("");  // oracle − best static (when an oracle run exists)
  int test_truths = 0;
  std::string stream;           // which stream produced the figures ("test (streams, key K)")
};
std::vector<AdaptivityPoint> adaptivity_points(const std::vector<StoredRun>& runs);

}  // namespace areabench::runner
