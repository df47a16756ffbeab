#pragma once
// `areabench compare`: statistics over the runs of a results database (COCO / Dolan-Moré style).
//
// Definitions (also in bench/runner/README.md):
// - group: (instance, problem); its primary objective, unit and sense come from the runs.
// - reference value of a group: the instance's best_known for the objective; else the best run
//   with status optimal; else the best run. A run better than that becomes the reference (e.g. a
//   continuous-depth solution beating the graph optimum), so every gap is >= 0.
// - gap of a value v (fraction): (ref - v)/|ref| when maximizing, (v - ref)/|ref| when minimizing
//   (|ref| replaced by 1 when ref = 0); 0 is the reference, larger is worse.
// - a run "has a value" when problem->report() accepted its solution; other runs only count in
//   the status columns.
// - win rate of A over B: over every pair (run of A, run of B) in the same group, wins + ties/2
//   over pairs (a valued run beats one without value, e.g. an error; pairs with an unsupported
//   run are skipped; ties within 1e-9 relative).
// - quality profile: per group and solver the mean value m_s; ratio r = 1 + |m_best - m_s|/|m_best|;
//   time profile: mean wall time t_s of a solver whose mean gap <= solved_gap, else infinite;
//   ratio r = t_s / min t. rho_s(tau) = share of groups with r <= tau.
// - ECDF: over each run of a solver (unsupported runs excluded) and each target gap g, the first time (progress table) at
//   which the best-so-far gap <= g; ECDF(t) = share of (run, target) pairs reached by t.
// - ECDF over evaluations (COCO's runtime to target): the same with the evaluation count of the
//   progress event instead of its time, over evaluation_targets (default ecdf_gap_targets():
//   gaps 10^(-k/10), k = 0..80, i.e. 100 % down to 1e-8, plus 0: 82 targets). A run without
//   progress events that has a value hits a target it meets at its final evaluation count.
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "areabench/runner/database.hpp"

namespace areabench::runner {

// 10^(-k/10) for k = 0..80 and 0 (fractions), in decreasing order.
std::vector<double> ecdf_gap_targets();

struct CompareOptions {
  std::vector<double> target_gaps{0.1, 0.01, 0.001, 0.0};  // fractions, for the ECDF over time
  std::vector<double> evaluation_targets = ecdf_gap_targets();  // fractions, for the ECDF over evaluations
  double solved_gap = 0.01;  // time profile: a solver solves a group when its mean gap <= this
};

struct ObjectiveStat {
  std::string name, unit;
  int n = 0;
  double mean = 0, sd = 0;  // sample standard deviation (n - 1); 0 for n = 1
};

struct CompareCell {
  std::string instance, problem, solver;
  int runs = 0, with_value = 0;
  std::map<std::string, int> statuses;
  // Runs whose path leaves the path graph (a continuous-depth solution: a depth between levels or
  // a segment that is no arc); it may beat the graph optimum, and the reference with it.
  int off_graph = 0;
  std::vector<ObjectiveStat> objectives;  // primary first, then the others by name
  double gap_mean = std::numeric_limits<double>::quiet_NaN(), gap_sd = 0, gap_best = std::numeric_limits<double>::quiet_NaN();
  double wall_mean = 0, wall_sd = 0, cpu_mean = 0, evals_mean = 0;
  std::vector<double> best_params;  // IntegerReal problems: the params of the cell's best run
};

// Names of the IntegerReal variables of a problem spec ("yoyo_params[:...]": p, gamma), else empty.
std::vector<std::string> param_names(const std::string& problem_spec);
// "p=40, gamma=0.5" (or "[40, 0.5]" for unnamed parameters).
std::string format_params(const std::string& problem_spec, const std::vector<double>& params);

struct CompareGroup {
  std::string instance, problem, objective, unit;
  Sense sense = Sense::Maximize;
  std::string instance_hash;     // the group key with problem (names may repeat)
  bool has_reference = false;
  double reference = 0;
  std::string reference_source;  // "best_known", "optimal run", "best run"
  // The tightest proven bound on the optimum of the primary objective over graph paths (an upper
  // bound when maximising), from runs that certify one (stats "bound", e.g. bnb on timeout);
  // continuous-depth solutions may pass it. reference_gap_to_bound: the reference's relative gap
  // to it, i.e. how far from optimal the reference can at most be.
  bool has_bound = false;
  double bound = 0, reference_gap_to_bound = std::numeric_limits<double>::quiet_NaN();
  std::string bound_source;      // "SOLVER (run ID)"
  long long nodes = 0, stages = 0, levels = 0;
  std::string paths;
  std::vector<int> cells;        // indices into Comparison::cells
};

struct WinRate {
  std::string a, b;
  long long wins = 0, losses = 0, ties = 0;
  double rate() const { const double n = wins + losses + ties; return n > 0 ? (wins + 0.5 * ties) / n : std::numeric_limits<double>::quiet_NaN(); }
};

// Step function: rho(x) = fraction for x >= each point's x (points sorted by x).
struct Curve1D {
  std::string solver;
  std::vector<std::pair<double, double>> points;
  double at(double x) const;
};

struct Comparison {
  std::vector<CompareGroup> groups;
  std::vector<CompareCell> cells;
  std::vector<std::string> solvers;  // in database order
  std::vector<WinRate> win_rates;    // every ordered pair a != b
  std::vector<Curve1D> quality_profile, time_profile, ecdf;
  std::vector<Curve1D> ecdf_evaluations;  // x: evaluations; y: share of (run, evaluation target) pairs
  CompareOptions options;
  int runs = 0;
};

Comparison compare(const std::vector<StoredRun>& runs, const CompareOptions& o = {});

// Gap (fraction) of v against ref for the sense.
double relative_gap(double v, double ref, Sense sense);

std::string format_markdown(const Comparison& c);
std::string format_csv(const Comparison& c);   // one row per (instance, problem, solver, objective), full precision
std::string format_json(const Comparison& c);

}  // namespace areabench::runner
