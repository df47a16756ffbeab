#pragma once
// Text helpers shared by the report's sections (private to the runner; html_escape is public, in
// areabench/runner/report.hpp).
#include <algorithm>
#include <cctype>
#include <string>
#include <utility>

namespace areabench::runner {

// A file-name part: letters, digits and '-' kept, every other character replaced by `with`.
inline std::string file_slug(const std::string& s, char with) {
  std::string o;
  for (char c : s) o += std::isalnum(static_cast<unsigned char>(c)) || c == '-' ? c : with;
  return o;
}

// Text from the user (instance names and families, solver specs) in Markdown (compare's markdown,
// the report's summary.md): HTML's characters as entities, so that a name "<script>" stays text in
// every renderer, '|' and the backslash backslash-escaped (a '|' cannot split a table cell).
// md_unescape() undoes both (the report's own Markdown-to-HTML conversion, report.cpp).
inline std::string md_text(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '&': o += "&amp;"; break;
      case '|': o += "\\|"; break;
      case '*': case '_': case '`': case '[': case ']': case '\\': o += '\\'; o += c; break;
      default: o += (static_cast<unsigned char>(c) < 0x20 ? ' ' : c);
    }
  }
  return o;
}
// A code span `s` (inside which _ * [ ] and backslash are literal) unless s holds a backtick, a table pipe,
// an HTML-significant character or a control character; then md_text(s).
inline std::string md_code(const std::string& s) {
  const bool plain = s.find_first_of("&<>`|") == std::string::npos &&
                     std::none_of(s.begin(), s.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20; });
  return plain ? "`" + s + "`" : md_text(s);
}
inline std::string md_unescape(const std::string& s) {
  std::string o;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '\\' && i + 1 < s.size() && std::ispunct(static_cast<unsigned char>(s[i + 1]))) {
      o += s[++i];
      continue;
    }
    if (s[i] == '&') {
      bool done = false;
      for (const auto& [e, c] : {std::pair<const char*, char>{"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&#96;", '`'}}) {
        const std::string ent(e);
        if (s.compare(i, ent.size(), ent) == 0) {
          o += c;
          i += ent.size() - 1;
          done = true;
          break;
        }
      }
      if (done) continue;
    }
    o += s[i];
  }
  return o;
}

}  // namespace areabench::runner
