#include "areabench/params.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <cstdlib>
#include <stdexcept>

#include "areabench/errors.hpp"
#include "areabench/limits.hpp"

namespace areabench {

const char* to_string(ParamType t) {
  switch (t) {
    case ParamType::Int:
      return "int";
    case ParamType::Real:
      return "real";
    case ParamType::Bool:
      return "bool";
    case ParamType::String:
      return "string";
  }
  return "?";
}

std::optional<long long> parse_integer(std::string_view text) {
  long long v = 0;
  const char* end = text.data() + text.size();
  const auto r = std::from_chars(text.data(), end, v, 10);
  if (text.empty() || r.ec != std::errc() || r.ptr != end) return std::nullopt;
  return v;
}

std::optional<double> parse_number(std::string_view text) {
  double v = 0;
  const char* end = text.data() + text.size();
  const auto r = std::from_chars(text.data(), end, v, std::chars_format::general);
  if (text.empty() || r.ec != std::errc() || r.ptr != end || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::string format_number(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

namespace {
// Integral bounds as integers ("1000000", not "1e+06"). An int parameter's bound of ±2^63 (the
// double nearest to the long long limits) is the limit itself, 2^63-1 (-2^63): 2^63 is refused.
std::string bound_text(double v, ParamType type) {
  if (type == ParamType::Int && v >= 9223372036854775807.0) return std::to_string(std::numeric_limits<long long>::max());
  if (type == ParamType::Int && v <= -9223372036854775807.0) return std::to_string(std::numeric_limits<long long>::min());
  if (v == std::floor(v) && std::fabs(v) < 1e15) return std::to_string(static_cast<long long>(v));
  return format_number(v);
}
}  // namespace

std::optional<double> ParamSpec::effective_max() const {
  if (limit_env.empty()) return max;
  std::optional<double> v;
  try {
    v = env_limit(limit_env.c_str(), type == ParamType::Int);
  } catch (const InputError& e) {
    throw std::invalid_argument("environment variable " + limit_env + " = '" + std::getenv(limit_env.c_str()) +
                                "': " + e.expected() + " (the limit of parameter '" + name + "')");
  }
  return v ? v : max;
}

std::string ParamSpec::range_text() const {
  if (type == ParamType::Bool) return "true | false";
  if (type == ParamType::String) {
    std::string s;
    for (const auto& c : choices) s += (s.empty() ? "" : " | ") + c;
    return s;
  }
  const auto hi = effective_max();
  if (!min && !hi) return "";
  return std::string(min_exclusive || !min ? "(" : "[") + (min ? bound_text(*min, type) : "-inf") + ", " +
         (hi ? bound_text(*hi, type) : "inf") + (max_exclusive || !hi ? ")" : "]");
}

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
    const std::string key = kv.substr(0, eq);
    if (!s.values.emplace(key, kv.substr(eq + 1)).second)
      throw std::invalid_argument("parameter '" + key + "' given twice in spec '" + text + "'");
    pos = comma + 1;
  }
  return s;
}

namespace {
const char* expected_type(ParamType t) {
  switch (t) {
    case ParamType::Int:
      return "an integer (decimal digits)";
    case ParamType::Real:
      return "a finite number";
    case ParamType::Bool:
      return "true, false, 1 or 0";
    case ParamType::String:
      return "a string";
  }
  return "?";
}

// Throws when v is outside the spec's range; the message states the range and, for a resource
// limit, the environment variable that raises it.
void check_range(const std::string& owner, const ParamSpec& p, const std::string& text, long double v) {
  const auto hi = p.effective_max();
  const bool low = p.min && (p.min_exclusive ? v <= *p.min : v < *p.min);
  const bool high = hi && (p.max_exclusive ? v >= *hi : v > *hi);
  if (!low && !high) return;
  const std::string what = owner + ":" + p.name + " = " + text;
  if (high && !p.limit_env.empty())
    throw std::invalid_argument(what + " is above the resource limit " + bound_text(*hi, p.type) + " (expected " +
                                p.range_text() + "; set the environment variable " + p.limit_env + " to raise the limit)");
  throw std::invalid_argument(what + " is out of range: expected " + (p.type == ParamType::Int ? "an integer" : "a number") +
                              " in " + p.range_text());
}
}  // namespace

void check_param_value(const std::string& owner, const ParamSpec& spec, const std::string& v) {
  const std::string what = owner + ":" + spec.name + " = '" + v + "'";
  const std::string r = spec.range_text();
  switch (spec.type) {
    case ParamType::Int: {
      const auto i = parse_integer(v);
      if (!i) throw std::invalid_argument(what + ": expected " + expected_type(spec.type) + (r.empty() ? "" : " in " + r));
      check_range(owner, spec, v, static_cast<long double>(*i));
      break;
    }
    case ParamType::Real: {
      const auto d = parse_number(v);
      if (!d) throw std::invalid_argument(what + ": expected " + expected_type(spec.type) + (r.empty() ? "" : " in " + r));
      check_range(owner, spec, v, static_cast<long double>(*d));
      break;
    }
    case ParamType::Bool:
      if (!(v == "true" || v == "false" || v == "1" || v == "0"))
        throw std::invalid_argument(what + ": expected " + expected_type(spec.type));
      break;
    case ParamType::String: {
      bool ok = spec.choices.empty();
      for (const auto& c : spec.choices) ok |= c == v;
      if (!ok) throw std::invalid_argument(what + ": expected one of " + r);
      break;
    }
  }
}

Params::Params(const std::string& owner, const std::vector<ParamSpec>& specs, const std::map<std::string, std::string>& values)
    : owner_(owner) {
  std::string known;
  for (const auto& p : specs) {
    const std::string r = p.range_text();
    known += (known.empty() ? "" : ", ") + p.name + " (" + to_string(p.type) + (r.empty() ? "" : " " + r) + ", default " +
             (p.default_value.empty() ? "none" : p.default_value) + ")";
    types_[p.name] = p.type;
    values_[p.name] = p.default_value;
  }
  for (const auto& [k, v] : values) {
    const ParamSpec* spec = nullptr;
    for (const auto& p : specs)
      if (p.name == k) spec = &p;
    if (!spec)
      throw std::invalid_argument("unknown parameter '" + k + "' for '" + owner +
                                  "'; known: " + (known.empty() ? "(none)" : known));
    check_param_value(owner, *spec, v);
    values_[k] = v;
    given_[k] = 1;
  }
}

long long Params::get_int(const std::string& key) const {
  const auto v = parse_integer(get_string(key));
  if (!v) throw std::invalid_argument(owner_ + ": parameter '" + key + "' is not an integer");
  return *v;
}
double Params::get_real(const std::string& key) const {
  const auto v = parse_number(get_string(key));
  if (!v) throw std::invalid_argument(owner_ + ": parameter '" + key + "' is not a number");
  return *v;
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
