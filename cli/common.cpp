#include "common.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>

#include <fmt/format.h>

namespace areabench::cli {

std::vector<double> parse_depths(const std::string& text) {
  std::vector<double> z;
  std::stringstream ss(text);
  std::string item;
  int i = 0;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size() || !std::isfinite(v))
      throw Exit{kExitBadInput, "--path: waypoint " + std::to_string(i) + ": expected a depth in metres, got '" + item + "'"};
    z.push_back(v);
    ++i;
  }
  if (z.empty()) throw Exit{kExitBadInput, "--path: expected comma-separated depths z0,z1,...,zN in metres"};
  return z;
}

json objectives_json(const std::vector<ObjectiveValue>& v) {
  json j = json::object();
  for (const auto& o : v) j[o.name] = {{"value", o.value}, {"unit", o.unit}};
  return j;
}

json summary_json(const SolveSummary& s) {
  json j;
  j["status"] = to_string(s.status);
  j["message"] = s.message;
  j["path_m"] = s.solution.depths_m;
  if (!s.solution.return_depths_m.empty()) j["return_path_m"] = s.solution.return_depths_m;
  if (!s.solution.params.empty()) j["params"] = s.solution.params;
  j["wall_s"] = s.wall_s;
  j["evaluations"] = s.evaluations;
  j["segment_evaluations"] = s.segment_evaluations;
  j["stats"] = s.stats;
  return j;
}

std::string format_value(double v) { return fmt::format("{:.6g}", v); }

void print_json(const json& j) { std::cout << j.dump(2) << "\n"; }

void write_file_atomic(const std::string& path, const std::string& text, const std::string& option) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path p(path);
  if (p.has_parent_path()) fs::create_directories(p.parent_path(), ec);
  std::random_device rd;
  const std::string tmp = path + ".tmp." + std::to_string(rd());
  {
    std::ofstream out(tmp, std::ios::trunc | std::ios::binary);
    out << text;
    out.flush();
    if (!out) {
      fs::remove(tmp, ec);
      throw Exit{kExitBadInput, option + " " + path + ": cannot write the file"};
    }
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw Exit{kExitBadInput, option + " " + path + ": cannot move the temporary file into place (" + ec.message() + ")"};
  }
}

CLI::App& export_group(CLI::App& app) {
  auto found = app.get_subcommands([](CLI::App* a) { return a->get_name() == "export"; });
  if (!found.empty()) return *found.front();
  auto* g = app.add_subcommand("export", "Write results in the formats other tools read (see `areabench export --help`)");
  g->require_subcommand(1);
  return *g;
}

void add_run_filter_options(CLI::App& c, runner::RunFilter& f) {
  c.add_option("--instance", f.instances, "only runs on this instance (name or content-hash prefix; repeatable)");
  c.add_option("--solver", f.solvers, "only this solver: a spec as stored (lookback:n=2) or a bare name (repeatable)");
  c.add_option("--problem", f.problems, "only this problem (svp_path, linear_tl_path, ...; repeatable)");
  c.add_option("--experiment", f.experiments, "only runs of this experiment id (experiments.id; repeatable)");
}

}  // namespace areabench::cli
