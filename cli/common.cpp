#include "common.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>

namespace areabench::cli {

void write_file_atomic(const std::string& path, const std::string& text, const std::string& option) {
  std::random_device rd;
  const std::string tmp = path + ".tmp." + std::to_string(rd());
  {
    std::ofstream out(tmp, std::ios::trunc | std::ios::binary);
    out << text;
    out.flush();
    if (!out) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw Exit{kExitBadInput, option + " " + path + ": cannot write the file"};
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw Exit{kExitBadInput, option + " " + path + ": cannot rename the temporary file into place"};
  }
}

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

std::string format_value(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

void print_json(const json& j) { std::cout << j.dump(2) << "\n"; }

}  // namespace areabench::cli
