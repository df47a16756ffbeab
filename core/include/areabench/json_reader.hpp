#pragma once
// Path-tracking JSON access for input files: every error names the file, the field and what was
// expected (InputError). Used by core's instance parser and bench/runner's suite parser; it brings
// in nlohmann/json (a heavy header: include it only in the .cpp files that parse).
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "areabench/errors.hpp"

namespace areabench::detail {

using json = nlohmann::json;

std::string type_name(const json& j);

class JNode {
 public:
  JNode(const json& j, std::string path, const std::string& file) : j_(&j), path_(std::move(path)), file_(&file) {}
  const json& raw() const { return *j_; }
  const std::string& path() const { return path_; }
  const std::string& file() const { return *file_; }
  [[noreturn]] void fail(const std::string& expected) const { throw InputError(*file_, path_, expected); }

  bool is_object() const { return j_->is_object(); }
  bool is_array() const { return j_->is_array(); }
  bool is_string() const { return j_->is_string(); }
  bool is_number() const { return j_->is_number(); }
  bool has(const std::string& key) const { return j_->is_object() && j_->contains(key); }
  JNode at(const std::string& key) const;                  // required member
  std::optional<JNode> opt(const std::string& key) const;  // optional member
  JNode operator[](size_t i) const;
  size_t size() const;
  // Rejects members not in `known` (a typo must not silently become a default).
  void only(const std::set<std::string>& known) const;

  double number() const;       // finite number
  double positive() const;     // > 0
  double nonnegative() const;  // >= 0
  // A finite number in [lo, hi] (lo_open: in (lo, hi]); `unit` goes into the message.
  double in_range(double lo, double hi, const std::string& unit, bool lo_open = false) const;
  double range_or(const std::string& key, double def, double lo, double hi, const std::string& unit, bool lo_open = false) const;
  long long integer() const;
  std::string string() const;
  std::vector<double> numbers() const;  // array of finite numbers
  // Convenience: optional member with a default.
  double number_or(const std::string& key, double def) const;
  double positive_or(const std::string& key, double def) const;
  double nonnegative_or(const std::string& key, double def) const;
  std::string string_or(const std::string& key, const std::string& def) const;

 private:
  std::string child(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  const json* j_;
  std::string path_;
  const std::string* file_;
};

// Parses JSON allowing // and /* */ comments; a syntax error is an InputError naming the position.
json parse_json_text(const std::string& text, const std::string& file);
std::string read_text_file(const std::string& path, const std::string& label_for_errors);
std::uint64_t fnv1a64(const std::string& s, std::uint64_t h = 1469598103934665603ull);

}  // namespace areabench::detail
