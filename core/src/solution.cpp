#include "areabench/solution.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace areabench {

using json = nlohmann::json;

std::string solution_to_json(const Solution& s) {
  json j = json::object();
  auto nums = [](const std::vector<double>& v) {
    json a = json::array();
    for (double x : v) a.push_back(std::isfinite(x) ? json(x) : json(nullptr));
    return a;
  };
  if (!s.depths_m.empty()) j["depths_m"] = nums(s.depths_m);
  if (!s.return_depths_m.empty()) j["return_depths_m"] = nums(s.return_depths_m);
  if (!s.params.empty()) j["params"] = nums(s.params);
  if (!s.vehicle_depths_m.empty()) {
    json a = json::array();
    for (const auto& v : s.vehicle_depths_m) a.push_back(nums(v));
    j["vehicle_depths_m"] = a;
  }
  if (!s.policy_json.empty()) {
    // A policy the problem serialised as JSON is stored as JSON; anything else as a string.
    json p = json::parse(s.policy_json, nullptr, /*allow_exceptions=*/false);
    j["policy"] = p.is_discarded() ? json(s.policy_json) : p;
  }
  return j.dump();
}

Solution solution_from_json(const std::string& text) {
  const json j = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object()) throw std::runtime_error("malformed solution JSON: expected an object");
  Solution s;
  auto nums = [&](const char* key, std::vector<double>& out) {
    if (!j.contains(key)) return;
    const json& a = j.at(key);
    if (!a.is_array()) throw std::runtime_error(std::string("malformed solution JSON: '") + key + "' is not an array");
    for (const auto& x : a) out.push_back(x.is_number() ? x.get<double>() : std::nan(""));
  };
  nums("depths_m", s.depths_m);
  nums("return_depths_m", s.return_depths_m);
  nums("params", s.params);
  if (j.contains("vehicle_depths_m")) {
    const json& a = j.at("vehicle_depths_m");
    if (!a.is_array()) throw std::runtime_error("malformed solution JSON: 'vehicle_depths_m' is not an array");
    for (const auto& v : a) {
      if (!v.is_array()) throw std::runtime_error("malformed solution JSON: 'vehicle_depths_m' holds a non-array");
      std::vector<double> z;
      for (const auto& x : v) z.push_back(x.is_number() ? x.get<double>() : std::nan(""));
      s.vehicle_depths_m.push_back(std::move(z));
    }
  }
  if (j.contains("policy")) {
    const json& p = j.at("policy");
    s.policy_json = p.is_string() ? p.get<std::string>() : p.dump();
  }
  return s;
}

}  // namespace areabench
