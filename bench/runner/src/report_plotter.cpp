#include "report_plotter.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "areabench/fileio.hpp"
#include "gnuplot_run.hpp"

namespace areabench::runner {

namespace fs = std::filesystem;

void write_text_file(const std::string& path, const std::string& content) {
  write_file_atomic(path, content, "report --out");  // the output-path policy of areabench/fileio.hpp
}

Plotter::Plotter(std::string gnuplot, std::string dir, std::function<void(const std::string&)> on_figure)
    : gnuplot_(std::move(gnuplot)), dir_(std::move(dir)), on_figure_(std::move(on_figure)) {
  fs::create_directories(fs::path(dir_) / "data");
}

std::string Plotter::short_name(const std::string& name) {
  if (name.size() <= 120) return name;
  return name.substr(0, 100) + "-" + fmt::format("{:016x}", std::hash<std::string>{}(name));
}

std::string Plotter::data(const std::string& name, const std::string& content) {
  const std::string rel = "data/" + short_name(name);
  write_text_file((fs::path(dir_) / rel).string(), content);
  return rel;
}

void Plotter::render(const std::string& full_name, int w, int h, const std::string& body) {
  const std::string name = short_name(full_name);
  if (name != full_name) alias_[full_name] = name;
  if (on_figure_) on_figure_(name);
  std::ostringstream head;
  head << "set encoding utf8\n";
  head << "set terminal svg size " << w << "," << h << " dynamic enhanced font 'Helvetica,12' background '#ffffff'\n";
  const std::string tail = body + "\nunset multiplot\nset output\n";
  const std::string script = data(name + ".gp", head.str() + "set output '" + name + ".svg'\n" + tail);  // for re-plotting by hand
  const std::string log = (fs::path(dir_) / "data" / (name + ".log")).string();
  const fs::path svg = fs::path(dir_) / (name + ".svg");
  check_output_path(svg.string(), "report --out");  // before gnuplot's work
  std::string content;
  const int rc = run_gnuplot_svg(gnuplot_, dir_, head.str(), tail, log, &content);
  if (rc != 0)
    throw std::runtime_error("gnuplot failed on figure '" + name + "' (exit status " + std::to_string(rc) + "; script " + dir_ +
                             "/" + script + ", log " + log + ")");
  const auto [it, fresh] = by_content_.emplace(content, name);
  if (fresh) {
    write_text_file(svg.string(), content);
  } else {
    alias_[name] = it->second;
    alias_[full_name] = it->second;
  }
}

std::string Plotter::file(const std::string& name) const {
  auto it = alias_.find(name);
  if (it == alias_.end()) return name;
  const auto again = alias_.find(it->second);  // a shortened name that duplicates an earlier figure
  return again == alias_.end() ? it->second : again->second;
}

}  // namespace areabench::runner
