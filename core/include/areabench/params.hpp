#pragma once
// Typed "name:key=value,key=value" specs for solvers, problems and objectives.
#include <map>
#include <string>
#include <vector>

namespace areabench {

enum class ParamType { Int, Real, Bool, String };

struct ParamSpec {
  std::string name;
  ParamType type = ParamType::Real;
  std::string default_value;
  std::string help;
};

struct Spec {
  std::string name;
  std::map<std::string, std::string> values;  // as written
  std::string str() const;  // canonical "name:k=v,..." (keys sorted)
};
// Parses "name" or "name:k=v,k2=v2". Throws std::invalid_argument on a malformed spec.
Spec parse_spec(const std::string& text);

// Values checked against their specs: unknown keys and ill-typed values are errors that list the
// known parameters. Missing keys take their defaults.
class Params {
 public:
  Params() = default;
  Params(const std::string& owner, const std::vector<ParamSpec>& specs,
         const std::map<std::string, std::string>& values);
  long long get_int(const std::string& key) const;
  double get_real(const std::string& key) const;
  bool get_bool(const std::string& key) const;
  const std::string& get_string(const std::string& key) const;
  const std::map<std::string, std::string>& all() const { return values_; }

 private:
  std::string owner_;
  std::map<std::string, std::string> values_;
  std::map<std::string, ParamType> types_;
};

}  // namespace areabench
