#pragma once
// The report's gnuplot print figures drawn from the comparison (report_figures.cpp; private to
// the runner library): per problem the profiles and ECDFs of the page, per drawn group (report
// --figures all) the σ / var(TLr) maps, gap bars and anytime curves.
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "areabench/runner/compare.hpp"
#include "areabench/runner/report.hpp"
#include "report_data.hpp"
#include "report_plotter.hpp"

namespace areabench::runner {

// The print versions of one problem's curves (`problems[]` of the data file: its first curve set).
std::vector<ReportFigure> problem_print_figures(const nlohmann::json& problem, Plotter& P,
                                                const std::map<std::string, SolverStyle>& styles);

// Group id (GroupKeys::id) -> the print figures of each drawn group; names as Plotter::file gives them.
std::map<std::string, std::vector<ReportFigure>> group_print_figures(const std::vector<StoredRun>& runs, const Comparison& C,
                                                                     const GroupKeys& keys,
                                                                     const std::map<std::string, SolverStyle>& styles,
                                                                     Plotter& P);

}  // namespace areabench::runner
