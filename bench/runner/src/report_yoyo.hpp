#pragma once
// Report figures of the yoyo_params problem (thesis Fig. 9-18/9-19 style): f over the (p, gamma)
// grid as a heat map from the grid solver's run (its stats "f(p=..,gamma=..)"), the optimum and
// every solver's choice marked; and flown tracks (grid optimum, empirical pair, gamma = inf) over
// the sound-speed field of truth 0. Called by report.cpp once per (instance, problem) group.
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "areabench/instance.hpp"
#include "areabench/runner/database.hpp"

namespace areabench::runner {

struct YoyoFigure {
  std::string name, title, caption;
};
// Writes data/NAME with the content and returns its path relative to the report folder.
using ReportDataWriter = std::function<std::string(const std::string& name, const std::string& content)>;
// Renders gnuplot commands to NAME.svg and NAME.png.
using ReportRenderer = std::function<void(const std::string& name, int w, int h, const std::string& body)>;

// The grid values a param solver recorded in a run's stats: (p, gamma) -> (f, se) from the keys
// "f(p=..,gamma=..)" and "se(p=..,gamma=..)" (se NaN when absent). Empty for runs without them.
std::map<std::pair<double, double>, std::pair<double, double>> yoyo_grid_values(const StoredRun& run);
// One recorded figure per grid point, e.g. prefix "dse": (p, gamma) -> the value of "dse(p=..,gamma=..)".
std::map<std::pair<double, double>, double> yoyo_grid_stat(const StoredRun& run, const std::string& prefix);

// Empty unless the runs are of problem yoyo_params. inst may be null (then no tracks figure).
std::vector<YoyoFigure> yoyo_figures(const std::vector<const StoredRun*>& runs, const Instance* inst,
                                     const std::string& base, const ReportDataWriter& data, const ReportRenderer& render);

}  // namespace areabench::runner
