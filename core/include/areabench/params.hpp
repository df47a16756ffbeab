#pragma once
// Typed "name:key=value,key=value" specs for solvers, problems and objectives, and the one place a
// parameter is declared (name, type, default, range or choices, help).
//
// Declaring parameters (the default is the member's value in a default-constructed Options):
//
//   struct GaOptions { int pop = 40; double cr = 0.9; std::string crossover = "single"; };
//   const ParamSet<GaOptions>& ga_params() {
//     static const ParamSet<GaOptions> ps = [] {
//       ParamSet<GaOptions> s("ga");
//       s.add("pop", &GaOptions::pop, "population size").range(2, 100000).limit_env("AREABENCH_GA_MAX_POP");
//       s.add("cr", &GaOptions::cr, "crossover probability").range(0, 1);
//       s.add("crossover", &GaOptions::crossover, "sga crossover").choices({"single", "sbx"});
//       s.check([](const GaOptions& o) { return o.pop % 2 ? "pop must be even" : std::string(); });
//       return s;
//     }();
//     return ps;
//   }
//   SolverInfo{"ga", "...", spaces, ga_params().specs(),
//              [](const Params& p) { return std::make_unique<Ga>(ga_params().read(p)); }};
//
// specs() feeds `list --json` and the registry; Params (built by make_solver & co.) parses every
// value strictly (decimal integers only, finite decimal reals, true/false/1/0), checks the range
// and the choices and names the owner, the key and the expectation when it refuses; read() fills
// the Options struct and runs the cross-parameter checks. Nothing else parses a parameter.
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace areabench {

enum class ParamType { Int, Real, Bool, String };
const char* to_string(ParamType t);  // "int" | "real" | "bool" | "string" (the list --json "type")

struct ParamSpec {
  std::string name;
  ParamType type = ParamType::Real;
  std::string default_value;
  std::string help;
  // Int and Real: bounds, inclusive unless *_exclusive; absent: unbounded (Int: the member's type).
  std::optional<double> min, max;
  bool min_exclusive = false, max_exclusive = false;
  // String: the allowed values (empty: any string).
  std::vector<std::string> choices;
  // Non-empty: max is a resource limit (memory or time), and this environment variable, when set to
  // a number, replaces it.
  std::string limit_env;

  // max after the limit_env override (throws std::invalid_argument if the variable is not a number).
  std::optional<double> effective_max() const;
  // "[0, 1000]", "(0, inf)", "dag | dijkstra", "true | false", "" for an unbounded string.
  std::string range_text() const;
};

struct Spec {
  std::string name;
  std::map<std::string, std::string> values;  // as written
  std::string str() const;                    // canonical "name:k=v,..." (keys sorted)
};
// Parses "name" or "name:k=v,k2=v2". Throws std::invalid_argument on a malformed spec, an empty
// key or a key given twice.
Spec parse_spec(const std::string& text);

// Strict number parsing shared by parameters and CLI options. Integers: optional '-', decimal
// digits, nothing else (no '+', spaces, hex, exponent), within long long. Reals: decimal or
// scientific notation (std::from_chars general format), finite.
std::optional<long long> parse_integer(std::string_view text);
std::optional<double> parse_number(std::string_view text);
// Shortest text that parses back to the same double ("0.9", "1e+08").
std::string format_number(double v);

// Throws std::invalid_argument unless text is a valid value of p (type, range, choices); the
// message is "owner:name = text ..." and states the expectation.
void check_param_value(const std::string& owner, const ParamSpec& p, const std::string& text);

// Values checked against their specs: unknown keys, ill-typed values, values out of range and
// strings outside the choices are std::invalid_argument naming the owner, the key and the
// expectation (unknown keys list the known parameters). Missing keys take their defaults.
class Params {
 public:
  Params() = default;
  Params(const std::string& owner, const std::vector<ParamSpec>& specs, const std::map<std::string, std::string>& values);
  long long get_int(const std::string& key) const;
  double get_real(const std::string& key) const;
  bool get_bool(const std::string& key) const;
  const std::string& get_string(const std::string& key) const;
  bool given(const std::string& key) const { return given_.count(key) > 0; }  // written in the spec
  const std::string& owner() const { return owner_; }
  const std::map<std::string, std::string>& all() const { return values_; }

 private:
  std::string owner_;
  std::map<std::string, std::string> values_;
  std::map<std::string, ParamType> types_;
  std::map<std::string, char> given_;
};

namespace params_detail {
template <class F>
constexpr ParamType type_of() {
  if constexpr (std::is_same_v<F, bool>)
    return ParamType::Bool;
  else if constexpr (std::is_integral_v<F>)
    return ParamType::Int;
  else if constexpr (std::is_floating_point_v<F>)
    return ParamType::Real;
  else {
    static_assert(std::is_same_v<F, std::string>, "parameters are bool, integers, floating point or std::string");
    return ParamType::String;
  }
}
template <class F>
std::string default_text(const F& v) {
  if constexpr (std::is_same_v<F, bool>)
    return v ? "true" : "false";
  else if constexpr (std::is_integral_v<F>)
    return std::to_string(v);
  else if constexpr (std::is_floating_point_v<F>)
    return format_number(static_cast<double>(v));
  else
    return v;
}
template <class F>
F value_of(const Params& p, const std::string& key) {
  if constexpr (std::is_same_v<F, bool>)
    return p.get_bool(key);
  else if constexpr (std::is_integral_v<F>)
    return static_cast<F>(p.get_int(key));  // range checked by Params
  else if constexpr (std::is_floating_point_v<F>)
    return static_cast<F>(p.get_real(key));
  else
    return p.get_string(key);
}
}  // namespace params_detail

// The declarations of one owner's parameters, bound to the members of an Options struct T.
template <class T>
class ParamSet {
 public:
  explicit ParamSet(std::string owner) : owner_(std::move(owner)) {}

  // Fluent refinement of the parameter just declared.
  class Decl {
   public:
    Decl(ParamSet* s, size_t i) : s_(s), i_(i) {}
    Decl& range(double lo, double hi) { return min(lo).max(hi); }
    Decl& min(double lo) {
      spec().min = lo;
      spec().min_exclusive = false;
      return *this;
    }
    Decl& max(double hi) {
      spec().max = hi;
      spec().max_exclusive = false;
      return *this;
    }
    Decl& above(double lo) {
      spec().min = lo;
      spec().min_exclusive = true;
      return *this;
    }  // > lo
    Decl& below(double hi) {
      spec().max = hi;
      spec().max_exclusive = true;
      return *this;
    }  // < hi
    Decl& choices(const std::vector<std::string>& c) {
      spec().choices = c;
      return *this;
    }
    Decl& limit_env(const std::string& var) {
      spec().limit_env = var;
      return *this;
    }

   private:
    ParamSpec& spec() { return s_->specs_[i_]; }
    ParamSet* s_;
    size_t i_;
  };

  // A parameter bound to a data member of T (or of a base class of T).
  template <class F, class C>
  Decl add(std::string name, F C::*member, std::string help) {
    static_assert(std::is_base_of_v<C, T>, "member of T or of a base of T");
    return add_via(
        std::move(name), [member](T& t) -> F& { return static_cast<C&>(t).*member; }, std::move(help));
  }
  // A string parameter with fixed choices bound to an enum (or any comparable) member.
  template <class F, class C>
  Decl add_enum(const std::string& name, F C::*member, std::vector<std::pair<std::string, F>> names, std::string help) {
    static_assert(std::is_base_of_v<C, T>, "member of T or of a base of T");
    auto get = [member](T& t) -> F& { return static_cast<C&>(t).*member; };
    for (const auto& s : specs_)
      if (s.name == name) throw std::logic_error(owner_ + ": parameter '" + name + "' declared twice");
    T defaults{};
    ParamSpec s;
    s.name = name;
    s.type = ParamType::String;
    s.help = std::move(help);
    for (const auto& [text, value] : names) {
      s.choices.push_back(text);
      if (value == get(defaults)) s.default_value = text;
    }
    specs_.push_back(std::move(s));
    readers_.push_back([get, name, names](T& t, const Params& p) {
      for (const auto& [text, value] : names)
        if (text == p.get_string(name)) get(t) = value;
    });
    const size_t i = specs_.size() - 1;
    validators_.push_back([get, i, names](const ParamSet& self, const T& t) {
      T copy = t;
      for (const auto& [text, value] : names)
        if (value == get(copy)) return;
      throw std::invalid_argument(self.owner_ + ":" + self.specs_[i].name + ": a value outside " + self.specs_[i].range_text());
    });
    return Decl(this, specs_.size() - 1);
  }
  // A parameter bound through an accessor T& -> F& (nested members).
  template <class Get>
  Decl add_via(std::string name, Get get, std::string help) {
    using F = std::remove_reference_t<decltype(get(std::declval<T&>()))>;
    for (const auto& s : specs_)
      if (s.name == name) throw std::logic_error(owner_ + ": parameter '" + name + "' declared twice");
    T defaults{};
    ParamSpec s;
    s.name = name;
    s.type = params_detail::type_of<F>();
    s.default_value = params_detail::default_text(get(defaults));
    s.help = std::move(help);
    if constexpr (std::is_integral_v<F> && !std::is_same_v<F, bool>) {
      // The member's own range; a narrower declared range replaces it.
      s.min = static_cast<double>(std::max<long double>(std::numeric_limits<F>::min(), std::numeric_limits<long long>::min()));
      s.max = static_cast<double>(std::min<long double>(std::numeric_limits<F>::max(), std::numeric_limits<long long>::max()));
    }
    specs_.push_back(std::move(s));
    readers_.push_back([get, name](T& t, const Params& p) { get(t) = params_detail::value_of<F>(p, name); });
    const size_t i = specs_.size() - 1;
    validators_.push_back([get, i](const ParamSet& self, const T& t) {
      T copy = t;
      check_param_value(self.owner_, self.specs_[i], params_detail::default_text(get(copy)));
    });
    return Decl(this, specs_.size() - 1);
  }
  // Every parameter of another set, bound to a part of T (e.g. shared Jacobian options), with an
  // optional name prefix.
  template <class U, class Get>
  void include(const ParamSet<U>& other, Get get, const std::string& prefix = "") {
    for (const auto& s : other.specs()) {
      ParamSpec c = s;
      c.name = prefix + s.name;
      specs_.push_back(std::move(c));
    }
    readers_.push_back([other, get, prefix](T& t, const Params& p) { get(t) = other.read(p, prefix); });
    validators_.push_back([other, get](const ParamSet&, const T& t) {
      T copy = t;
      other.validate(get(copy));
    });
  }
  // A rule across parameters (Ceres Options::IsValid): returns "" when fine, else what is wrong
  // ("tournament = 50 exceeds pop = 40"); read() throws it as std::invalid_argument.
  void check(std::function<std::string(const T&)> rule) { checks_.push_back(std::move(rule)); }

  const std::string& owner() const { return owner_; }
  const std::vector<ParamSpec>& specs() const { return specs_; }

  // Options from validated values (Params built from specs()); runs the checks.
  T read(const Params& p, const std::string& prefix = "") const {
    T t{};
    if (prefix.empty()) {
      for (const auto& r : readers_) r(t, p);
    } else {
      const Params sub = strip(p, prefix);
      for (const auto& r : readers_) r(t, sub);
    }
    for (const auto& c : checks_) {
      const std::string why = c(t);
      if (!why.empty()) throw std::invalid_argument(owner_ + ": " + why);
    }
    return t;
  }
  // Parses and validates raw key=value pairs (a Spec's values), then read().
  T parse(const std::map<std::string, std::string>& values) const { return read(Params(owner_, specs_, values)); }
  T defaults() const { return parse({}); }
  // For Options built in C++ rather than from a spec: every member within its declared range and
  // choices, and the checks; throws std::invalid_argument as Params and read() do.
  void validate(const T& t) const {
    for (const auto& v : validators_) v(*this, t);
    for (const auto& c : checks_) {
      const std::string why = c(t);
      if (!why.empty()) throw std::invalid_argument(owner_ + ": " + why);
    }
  }

 private:
  Params strip(const Params& p, const std::string& prefix) const {
    std::map<std::string, std::string> v;
    for (const auto& s : specs_) v[s.name] = p.get_string(prefix + s.name);
    return Params(p.owner(), specs_, v);
  }
  std::string owner_;
  std::vector<ParamSpec> specs_;
  std::vector<std::function<void(T&, const Params&)>> readers_;
  std::vector<std::function<void(const ParamSet&, const T&)>> validators_;
  std::vector<std::function<std::string(const T&)>> checks_;
};

}  // namespace areabench
