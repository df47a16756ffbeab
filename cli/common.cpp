#include "common.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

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

std::string format_value(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

void print_json(const json& j) { std::cout << j.dump(2) << "\n"; }

}  // namespace areabench::cli
