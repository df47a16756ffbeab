#include "areabench/params.hpp"

#include <cmath>
#include <stdexcept>

namespace areabench {

std::string Spec::str() const {
  std::string s = name;
  char sep = ':';
  for (const auto& [k, v] : values) {
    s += sep + k + "=" + v;
    sep = ',';
  }
  return s;
}

Spec parse_spec(const std::string& text) {
  Spec s;
  const auto colon = text.find(':');
  s.name = text.substr(0, colon);
  if (s.name.empty()) throw std::invalid_argument("empty name in spec '" + text + "'");
  if (colon == std::string::npos) return s;
  std::string rest = text.substr(colon + 1);
  size_t pos = 0;
  while (pos <= rest.size()) {
    size_t comma = rest.find(',', pos);
    if (comma == std::string::npos) comma = rest.size();
    const std::string kv = rest.substr(pos, comma - pos);
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0)
      throw std::invalid_argument("malformed parameter '" + kv + "' in spec '" + text + "': expected key=value");
    s.values[kv.substr(0, eq)] = kv.substr(eq + 1);
    pos = comma + 1;
  }
  return s;
}

namespace {
const char* type_name(ParamType t) {
  switch (t) {
    case ParamType::Int: return "integer";
    case ParamType::Real: return "number";
    case ParamType::Bool: return "boolean (true/false)";
    case ParamType::String: return "string";
  }
  return "?";
}

bool parse_int(const std::string& v, long long& out) {
  try {
    size_t n = 0;
    out = std::stoll(v, &n);
    return n == v.size();
  } catch (...) {
    return false;
  }
}
bool parse_real(const std::string& v, double& out) {
  try {
    size_t n = 0;
    out = std::stod(v, &n);
    return n == v.size() && std::isfinite(out);
  } catch (...) {
    return false;
  }
}
}  // namespace

Params::Params(const std::string& owner, const std::vector<ParamSpec>& specs,
               const std::map<std::string, std::string>& values)
    : owner_(owner) {
  std::string known;
  for (const auto& p : specs) {
    known += (known.empty() ? "" : ", ") + p.name + " (" + type_name(p.type) + ", default " +
             (p.default_value.empty() ? "none" : p.default_value) + ")";
    types_[p.name] = p.type;
    values_[p.name] = p.default_value;
  }
  for (const auto& [k, v] : values) {
    auto it = types_.find(k);
    if (it == types_.end())
      throw std::invalid_argument("unknown parameter '" + k + "' for '" + owner + "'; known: " +
                                  (known.empty() ? "(none)" : known));
    long long i;
    double d;
    const bool ok = it->second == ParamType::Int    ? parse_int(v, i)
                    : it->second == ParamType::Real ? parse_real(v, d)
                    : it->second == ParamType::Bool ? (v == "true" || v == "false" || v == "1" || v == "0")
                                                    : true;
    if (!ok)
      throw std::invalid_argument("parameter '" + k + "' of '" + owner + "': expected " + type_name(it->second) +
                                  ", got '" + v + "'");
    values_[k] = v;
  }
}

long long Params::get_int(const std::string& key) const {
  long long v = 0;
  if (!parse_int(get_string(key), v)) throw std::invalid_argument(owner_ + ": parameter '" + key + "' is not an integer");
  return v;
}
double Params::get_real(const std::string& key) const {
  double v = 0;
  if (!parse_real(get_string(key), v)) throw std::invalid_argument(owner_ + ": parameter '" + key + "' is not a number");
  return v;
}
bool Params::get_bool(const std::string& key) const {
  const std::string& v = get_string(key);
  return v == "true" || v == "1";
}
const std::string& Params::get_string(const std::string& key) const {
  auto it = values_.find(key);
  if (it == values_.end()) throw std::logic_error(owner_ + ": parameter '" + key + "' was never declared");
  return it->second;
}

}  // namespace areabench
