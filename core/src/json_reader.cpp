#include "areabench/json_reader.hpp"

#include "areabench/fileio.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "areabench/format.hpp"

namespace areabench::detail {

std::string type_name(const json& j) {
  switch (j.type()) {
    case json::value_t::null:
      return "null";
    case json::value_t::boolean:
      return "a boolean";
    case json::value_t::string:
      return "a string";
    case json::value_t::array:
      return "an array";
    case json::value_t::object:
      return "an object";
    default:
      return j.is_number() ? "a number" : "a value";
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
  if (it == j_->end()) return std::nullopt;
  // null is not "default": a generated file with a missing value must not silently become one.
  if (it->is_null()) throw InputError(*file_, child(key), "explicit null is not allowed; omit the field to use its default");
  return JNode(*it, child(key), *file_);
}

JNode JNode::operator[](size_t i) const { return JNode((*j_)[i], path_ + "[" + std::to_string(i) + "]", *file_); }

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

double JNode::in_range(double lo, double hi, const std::string& unit, bool lo_open) const {
  const double v = number();
  if (lo_open ? !(v > lo && v <= hi) : !(v >= lo && v <= hi))
    fail(std::string("expected a number in ") + (lo_open ? "(" : "[") + num(lo, 6) + ", " + num(hi, 6) + "]" +
         (unit.empty() ? "" : " " + unit) + ", got " + j_->dump());
  return v;
}

double JNode::range_or(const std::string& key, double def, double lo, double hi, const std::string& unit, bool lo_open) const {
  auto n = opt(key);
  return n ? n->in_range(lo, hi, unit, lo_open) : def;
}

long long JNode::integer() const {
  const double v = number();
  if (std::floor(v) != v) fail("expected an integer, got " + j_->dump());
  // Beyond 2^53 a double no longer holds every integer (and the cast could overflow).
  if (std::abs(v) > 9007199254740992.0) fail("expected an integer of magnitude at most 2^53, got " + j_->dump());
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

namespace {

// Field path of the value being parsed, for the parser callback: duplicate keys and number
// overflow are reported with the field they happen in.
struct PathTracker {
  struct Frame {
    bool object = true;
    std::set<std::string> keys;
    std::string key;       // current member (objects)
    long long index = -1;  // current element (arrays)
  };
  std::vector<Frame> st;
  std::string path() const {
    std::string p;
    for (const auto& f : st) {
      if (f.object) {
        if (!f.key.empty()) p += (p.empty() ? "" : ".") + f.key;
      } else if (f.index >= 0) {
        p += "[" + std::to_string(f.index) + "]";
      }
    }
    return p.empty() ? "(document)" : p;
  }
  // A new value starts inside the top frame.
  void element() {
    if (!st.empty() && !st.back().object) ++st.back().index;
  }
};

}  // namespace

json parse_json_text(const std::string& text, const std::string& file) {
  PathTracker t;
  // Depth limit: nlohmann recurses per nesting level; a hostile file must not exhaust the stack.
  constexpr std::size_t kMaxDepth = 64;
  json::parser_callback_t cb = [&](int depth, json::parse_event_t ev, json& parsed) {
    switch (ev) {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start:
        t.element();
        if (static_cast<std::size_t>(depth) >= kMaxDepth)
          throw InputError(file, t.path(), "expected JSON nested at most " + std::to_string(kMaxDepth) + " levels deep");
        t.st.push_back({ev == json::parse_event_t::object_start, {}, {}, -1});
        break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        if (!t.st.empty()) t.st.pop_back();
        break;
      case json::parse_event_t::key: {
        auto& f = t.st.back();
        const std::string k = parsed.get<std::string>();
        f.key = k;
        if (!f.keys.insert(k).second) throw InputError(file, t.path(), "duplicate key in one JSON object");
        break;
      }
      case json::parse_event_t::value:
        t.element();
        break;
    }
    return true;
  };
  try {
    return json::parse(text, cb, true, /*ignore_comments=*/true);
  } catch (const json::parse_error& e) {
    throw InputError(file, "(document)", std::string("expected valid JSON (// comments allowed): ") + e.what());
  } catch (const json::out_of_range& e) {
    // 406: a number literal outside the double range (1e400).
    t.element();
    throw InputError(file, t.path(), std::string("expected a number within the range of a double (about ±1.8e308): ") + e.what());
  } catch (const json::exception& e) {
    throw InputError(file, "(document)", std::string("expected valid JSON: ") + e.what());
  }
}

std::string read_text_file(const std::string& path, const std::string& label) { return read_input_file(path, label); }

std::uint64_t fnv1a64(const std::string& s, std::uint64_t h) {
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace areabench::detail
