#pragma once
// The typed figures of a parameter run (issue 23 item 2; yoyo_params): every point scored with
// its objective f, standard error and paired standard error of the difference to the default
// point, and tracks flown in one truth. Recorded by the run's process from the problem after the
// solve (execute.cpp), stored as runs.study_json (bench/runner/README.md), read by the report:
// nothing travels as result keys, and the report never re-runs the simulator.
#include <array>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "areabench/problem.hpp"
#include "areabench/solution.hpp"

namespace areabench::runner {

struct ScoredPoint {
  std::vector<double> x;  // one value per study variable (yoyo: p, gamma; gamma = inf allowed)
  double f = std::numeric_limits<double>::quiet_NaN();    // objective, its unit (mean over truths)
  double se = std::numeric_limits<double>::quiet_NaN();   // standard error of f over the truths
  double dse = std::numeric_limits<double>::quiet_NaN();  // SE of f(x) - f(default), paired over the truths
};

struct FlownTrack {
  std::string label;            // "solution", "default", "gamma=inf"
  std::vector<double> params;   // the controller's parameters (p, gamma)
  int truth = 0;                // truth index in the problem's reported stream
  std::vector<std::array<double, 2>> vertices_m;  // (r, z), m
  std::vector<std::array<double, 3>> samples;     // (r m, z m, measured c m/s), at most kMaxTrackSamples, evenly thinned
};
inline constexpr int kMaxTrackSamples = 400;

struct ParamStudy {
  std::vector<std::string> variables;  // "p", "gamma"
  std::vector<ScoredPoint> points;     // by increasing x
  std::vector<FlownTrack> tracks;
  bool empty() const { return points.empty() && tracks.empty(); }
};

// JSON text of runs.study_json ("" for an empty study); a non-finite x or figure is null, read back
// as +inf for x and NaN for f, se, dse. study_from_json throws std::runtime_error on malformed text.
std::string study_to_json(const ParamStudy& s);
ParamStudy study_from_json(const std::string& text);

// Databases written before runs.study_json: the grid from the result keys "f(p=..,gamma=..)",
// "se(..)" and "dse(..)" that the parameter solvers still write into their stats (no tracks).
ParamStudy study_from_legacy_stats(const std::map<std::string, double>& stats);

// The study of a yoyo_params run after its solve: the points in the problem's score memo (those
// the solver scored; an evicted point is missing) and the tracks of the solution, the default
// point and gamma = inf flown in truth 0 of the stream the problem reports on. Empty for other
// problems.
ParamStudy param_study(Problem& problem, const Solution& solution);

// The point of a study at x (each coordinate equal, or within 1e-9 · max(1, |x_i|)), or null.
const ScoredPoint* find_point(const ParamStudy& s, const std::vector<double>& x);

}  // namespace areabench::runner
