#pragma once
// `areabench compare` statistics that decide (issue 14), on top of compare(): per cell the median
// and a bootstrap 95 % CI of the objective and of the gap; per group (instance, problem) pairwise
// rank tests between solvers with Holm correction; per family (generated family point, or the
// bundled instances as one family) a Friedman test with Nemenyi critical difference and Holm
// post-hoc, pairwise Wilcoxon signed-rank tests paired by instance; and the robustness of the
// thesis's orderings (Fig. 9-13 / 9-16) as the fraction of a family's instances on which each
// holds, with a Wilson interval.
//
// Tests per group: both solvers with >= 2 valued runs: Mann-Whitney U (runs are independent:
// each solver has its own seeds); one solver deterministic (1 run) and the other >= 2 runs:
// one-sample Wilcoxon signed-rank of the other's values against the deterministic value; both
// with one run: no test (the comparison is exact; "deterministic" in the output).
// A family's value of a solver on an instance is the median over its repetitions; a solver
// enters a family's Friedman test only when it has a value on every instance of the family.
#include <string>
#include <vector>

#include "areabench/runner/compare.hpp"
#include "areabench/runner/database.hpp"

namespace areabench::runner {

struct SignificanceOptions {
  double alpha = 0.05;
  int bootstrap = 2000;
  std::uint64_t seed = 1;
};

struct CellSignificance {
  std::string instance, problem, solver;
  int n = 0;  // valued runs
  bool deterministic = false;  // the solver ignores the seed (deterministic_solver): n runs agree
  double median = 0, ci_lo = 0, ci_hi = 0;              // primary objective, its unit
  double gap_median = 0, gap_lo = 0, gap_hi = 0;        // fraction; NaN without a reference
};

struct PairTest {
  std::string scope;       // instance name (group tests) or family name (family tests)
  std::string problem, a, b;
  std::string test;        // "mann-whitney", "wilcoxon-one-sample", "wilcoxon-paired", "deterministic"
  int n = 0;               // values entering the test (pairs for paired tests)
  double statistic = 0, p = 1, p_holm = 1;
  bool significant = false;
  std::string better;      // a, b, or "" (tie or no decision)
};

struct FamilyRanking {
  std::string family, problem;
  std::vector<std::string> solvers;
  std::vector<double> mean_ranks;  // 1 = best
  int instances = 0;
  double chi2 = 0, p = 1, f = 0, p_f = 1;
  double nemenyi_cd = 0;           // at alpha
};

struct ClaimResult {
  std::string family, problem, claim, a, b;  // claim: "a >= b", "a > b" or "a >> b" (>= 10 % better)
  std::string figure;                         // the thesis figure(s) showing it, e.g. "9-15, 9-17"
  int instances = 0, holds = 0;
  double lo = 0, hi = 0;           // Wilson interval of holds / instances
};

struct Significance {
  SignificanceOptions options;
  std::vector<CellSignificance> cells;
  std::vector<PairTest> group_tests, family_tests;
  std::vector<FamilyRanking> families;
  std::vector<ClaimResult> claims;
};

// Family of a run's instance: FAMILY of a generated member ("generate:FAMILY/SEED/INDEX"); the
// file stem of an instance file SERIES-N.json in a directory named "families" (a bundled length
// family such as instances/families/northsea-10 .. -200: point N of series SERIES, so the report's
// scaling section fits it); else "bundled".
std::string instance_family(const StoredRun& r);

Significance significance(const Comparison& c, const std::vector<StoredRun>& runs, const SignificanceOptions& o = {});

std::string format_significance_markdown(const Significance& s);
std::string format_significance_json(const Significance& s);  // a JSON object (see bench/runner/README.md)

}  // namespace areabench::runner
