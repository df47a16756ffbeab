#include "json_reader.hpp"

#include <charconv>
#include <cstdint>
#include <cstring>
#include <string>
#include <system_error>

namespace areabench::routing::detail {

namespace {

using json = nlohmann::json;

class Reader {
 public:
  Reader(const char* b, const char* e) : p_(b), end_(e) {}

  bool document(json& out) {
    ws();
    if (!value(out)) return false;
    ws();
    return p_ == end_;
  }

 private:
  static constexpr int kMaxDepth = 256;
  const char* p_;
  const char* end_;
  int depth_ = 0;

  void ws() {
    while (p_ < end_ && (*p_ == ' ' || *p_ == '\n' || *p_ == '\r' || *p_ == '\t')) ++p_;
  }

  bool literal(const char* word, std::size_t n) {
    if (static_cast<std::size_t>(end_ - p_) < n || std::memcmp(p_, word, n) != 0) return false;
    p_ += n;
    return true;
  }

  bool value(json& out) {
    if (p_ >= end_) return false;
    switch (*p_) {
      case '{': return object(out);
      case '[': return array(out);
      case '"': {
        std::string s;
        if (!string(s)) return false;
        out = std::move(s);
        return true;
      }
      case 't':
        out = true;
        return literal("true", 4);
      case 'f':
        out = false;
        return literal("false", 5);
      case 'n':
        out = nullptr;
        return literal("null", 4);
      default: return number(out);
    }
  }

  bool object(json& out) {
    if (++depth_ > kMaxDepth) return false;
    ++p_;  // '{'
    out = json::object();
    ws();
    if (p_ < end_ && *p_ == '}') {
      ++p_;
      --depth_;
      return true;
    }
    std::string key;
    for (;;) {
      ws();
      if (p_ >= end_ || *p_ != '"' || !string(key)) return false;
      ws();
      if (p_ >= end_ || *p_ != ':') return false;
      ++p_;
      ws();
      json& slot = out[key];  // a repeated key: the last value wins, as in nlohmann's DOM parser
      slot = nullptr;
      if (!value(slot)) return false;
      ws();
      if (p_ >= end_) return false;
      if (*p_ == ',') {
        ++p_;
        continue;
      }
      if (*p_ != '}') return false;
      ++p_;
      --depth_;
      return true;
    }
  }

  bool array(json& out) {
    if (++depth_ > kMaxDepth) return false;
    ++p_;  // '['
    out = json::array();
    ws();
    if (p_ < end_ && *p_ == ']') {
      ++p_;
      --depth_;
      return true;
    }
    auto& a = out.get_ref<json::array_t&>();
    for (;;) {
      ws();
      a.emplace_back();
      if (!value(a.back())) return false;
      ws();
      if (p_ >= end_) return false;
      if (*p_ == ',') {
        ++p_;
        continue;
      }
      if (*p_ != ']') return false;
      ++p_;
      --depth_;
      return true;
    }
  }

  // Plain ASCII without escapes here; otherwise the token goes to nlohmann (escapes, \u
  // surrogates, UTF-8 validation).
  bool string(std::string& s) {
    const char* q = p_ + 1;
    while (q < end_) {
      const auto c = static_cast<unsigned char>(*q);
      if (c == '"' || c == '\\' || c < 0x20 || c >= 0x80) break;
      ++q;
    }
    if (q >= end_) return false;
    if (*q == '"') {
      s.assign(p_ + 1, q);
      p_ = q + 1;
      return true;
    }
    for (; q < end_ && *q != '"'; ++q)
      if (*q == '\\') ++q;
    if (q >= end_) return false;
    const json t = json::parse(p_, q + 1, nullptr, false);
    if (!t.is_string()) return false;
    s = t.get<std::string>();
    p_ = q + 1;
    return true;
  }

  static bool digit(char c) { return c >= '0' && c <= '9'; }

  // RFC 8259 number grammar; integers as nlohmann types them (unsigned when >= 0, signed when
  // negative), anything with a fraction or exponent a double.
  bool number(json& out) {
    const char* b = p_;
    const char* q = p_;
    const bool neg = q < end_ && *q == '-';
    if (neg) ++q;
    if (q >= end_ || !digit(*q)) return false;
    if (*q == '0') {
      ++q;
    } else {
      while (q < end_ && digit(*q)) ++q;
    }
    bool real = false;
    if (q < end_ && *q == '.') {
      real = true;
      ++q;
      if (q >= end_ || !digit(*q)) return false;
      while (q < end_ && digit(*q)) ++q;
    }
    if (q < end_ && (*q == 'e' || *q == 'E')) {
      real = true;
      ++q;
      if (q < end_ && (*q == '+' || *q == '-')) ++q;
      if (q >= end_ || !digit(*q)) return false;
      while (q < end_ && digit(*q)) ++q;
    }
    p_ = q;
    if (!real) {
      if (neg) {
        std::int64_t v = 0;
        const auto r = std::from_chars(b, q, v);
        if (r.ec != std::errc() || r.ptr != q) return false;
        out = v;
      } else {
        std::uint64_t v = 0;
        const auto r = std::from_chars(b, q, v);
        if (r.ec != std::errc() || r.ptr != q) return false;
        out = v;
      }
      return true;
    }
    double v = 0;
    const auto r = std::from_chars(b, q, v);
    if (r.ec != std::errc() || r.ptr != q) return false;  // out of the double range: nlohmann decides
    out = v;
    return true;
  }
};

}  // namespace

bool fast_json_parse(std::string_view text, nlohmann::json& out) {
  Reader r(text.data(), text.data() + text.size());
  return r.document(out);
}

}  // namespace areabench::routing::detail
