#include "json_reader.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

namespace areabench::detail {

std::string type_name(const json& j) {
  switch (j.type()) {
    case json::value_t::null: return "null";
    case json::value_t::boolean: return "a boolean";
    case json::value_t::string: return "a string";
    case json::value_t::array: return "an array";
    case json::value_t::object: return "an object";
    default: return j.is_number() ? "a number" : "a value";
  }
}

JNode JNode::at(const std::string& key) const {
  if (!j_->is_object()) fail("expected an object, got " + type_name(*j_));
  auto it = j_->find(key);
  if (it == j_->end()) throw InputError(*file_, child(key), "required field is missing");
  return JNode(*it, child(key), *file_);
}

std::optional<JNode> JNode::opt(const std::string& key) const {
  if (!j_->is_object()) fail("expected an object, got " + type_name(*j_));
  auto it = j_->find(key);
  if (it == j_->end() || it->is_null()) return std::nullopt;
  return JNode(*it, child(key), *file_);
}

JNode JNode::operator[](size_t i) const {
  return JNode((*j_)[i], path_ + "[" + std::to_string(i) + "]", *file_);
}

size_t JNode::size() const {
  if (!j_->is_array()) fail("expected an array, got " + type_name(*j_));
  return j_->size();
}

void JNode::only(const std::set<std::string>& known) const {
  if (!j_->is_object()) fail("expected an object, got " + type_name(*j_));
  for (auto it = j_->begin(); it != j_->end(); ++it) {
    if (known.count(it.key())) continue;
    std::string list;
    for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
    throw InputError(*file_, child(it.key()), "unknown field; expected one of: " + list);
  }
}

double JNode::number() const {
  if (j_->is_string()) {
    const std::string s = j_->get<std::string>();
    if (s == "NaN" || s == "nan" || s == "inf" || s == "-inf" || s == "Infinity")
      fail("expected a finite number, got \"" + s + "\"");
  }
  if (!j_->is_number()) fail("expected a number, got " + type_name(*j_));
  const double v = j_->get<double>();
  if (!std::isfinite(v)) fail("expected a finite number");
  return v;
}

double JNode::positive() const {
  const double v = number();
  if (!(v > 0)) fail("expected a positive number, got " + j_->dump());
  return v;
}

double JNode::nonnegative() const {
  const double v = number();
  if (!(v >= 0)) fail("expected a non-negative number, got " + j_->dump());
  return v;
}

long long JNode::integer() const {
  const double v = number();
  if (std::floor(v) != v) fail("expected an integer, got " + j_->dump());
  return static_cast<long long>(v);
}

std::string JNode::string() const {
  if (!j_->is_string()) fail("expected a string, got " + type_name(*j_));
  return j_->get<std::string>();
}

std::vector<double> JNode::numbers() const {
  const size_t n = size();
  std::vector<double> v(n);
  for (size_t i = 0; i < n; ++i) v[i] = (*this)[i].number();
  return v;
}

double JNode::number_or(const std::string& key, double def) const {
  auto n = opt(key);
  return n ? n->number() : def;
}
double JNode::positive_or(const std::string& key, double def) const {
  auto n = opt(key);
  return n ? n->positive() : def;
}
double JNode::nonnegative_or(const std::string& key, double def) const {
  auto n = opt(key);
  return n ? n->nonnegative() : def;
}
std::string JNode::string_or(const std::string& key, const std::string& def) const {
  auto n = opt(key);
  return n ? n->string() : def;
}

json parse_json_text(const std::string& text, const std::string& file) {
  try {
    return json::parse(text, nullptr, true, /*ignore_comments=*/true);
  } catch (const json::parse_error& e) {
    throw InputError(file, "(document)", std::string("expected valid JSON (// comments allowed): ") + e.what());
  }
}

std::string read_text_file(const std::string& path, const std::string& label) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(label, "(file)", "cannot open '" + path + "' for reading");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::uint64_t fnv1a64(const std::string& s, std::uint64_t h) {
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace areabench::detail
