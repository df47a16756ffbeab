#pragma once
// Adaptive-routing figures of `areabench report` (report_routing.cpp); report.cpp adds them as
// sections. data(name, content) writes a data file and returns its path relative to the report;
// render(name, width, height, gnuplot body) draws NAME.svg / NAME.png.
#include <functional>
#include <string>
#include <vector>

#include "areabench/runner/database.hpp"

namespace areabench::runner {

struct RoutingFigure {
  std::string name, title, caption;
};
struct RoutingSection {
  std::string title;
  std::vector<RoutingFigure> figures;
};
using DataFn = std::function<std::string(const std::string&, const std::string&)>;
using RenderFn = std::function<void(const std::string&, int, int, const std::string&)>;

std::vector<RoutingSection> routing_sections(const std::vector<StoredRun>& runs, const DataFn& data, const RenderFn& render);

}  // namespace areabench::runner
