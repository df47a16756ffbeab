#pragma once
// The report's page (report_page.cpp; private to the runner library): index.html around the data
// file, summary.md, and the page's static parts (sections, print figures, compare's tables,
// provenance).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "areabench/runner/compare.hpp"
#include "areabench/runner/report.hpp"

namespace areabench::runner {

struct ReportPage {
  std::string dir;                        // the report folder (absolute)
  std::string database;                   // shown in the header ("" : "the results database")
  size_t runs = 0;
  const Comparison* comparison = nullptr;
  const nlohmann::json* data = nullptr;   // the data file's document (report_data)
  std::vector<ReportSection> sections;    // figure names as written (Plotter::file)
  std::vector<ReportFigure> print_figures;  // per problem, then those of the charted sections
};

// Writes index.html and summary.md; returns their paths.
void write_page(const ReportPage& page, std::string& html_path, std::string& markdown_path);

}  // namespace areabench::runner
