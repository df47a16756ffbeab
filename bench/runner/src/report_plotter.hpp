#pragma once
// The report's print figures (private to the runner library): gnuplot to NAME.svg only (one vector
// format), scripts and data files under data/. A figure whose SVG is byte for byte one drawn before
// (e.g. the same yoyo tracks under three evaluators) is not kept twice: file(NAME) names the first.
#include <functional>
#include <map>
#include <string>

#include "areabench/runner/report.hpp"

namespace areabench::runner {

// A report file written whole or not at all (areabench/fileio.hpp: temporary beside it, fsync,
// rename). Throws InputError (exit 2) naming the file and the errno of the failing call.
void write_text_file(const std::string& path, const std::string& content);

class Plotter : public ReportPlotter {
 public:
  Plotter(std::string gnuplot, std::string dir, std::function<void(const std::string&)> on_figure);
  // Names come from instance and solver names: a long one is cut and given a hash of the whole
  // name, so that every file stays within the file-name limit (255 bytes) and stays distinct.
  static std::string short_name(const std::string& name);
  std::string data(const std::string& name, const std::string& content) override;
  // Throws std::runtime_error naming the figure, its script and gnuplot's log when gnuplot fails.
  void render(const std::string& full_name, int w, int h, const std::string& body) override;
  // The figure's file base name: NAME, or the earlier figure it duplicates.
  std::string file(const std::string& name) const;

 private:
  std::string gnuplot_, dir_;
  std::map<std::string, std::string> by_content_;  // SVG text -> first figure name
  std::map<std::string, std::string> alias_;
  std::function<void(const std::string&)> on_figure_;
};

}  // namespace areabench::runner
