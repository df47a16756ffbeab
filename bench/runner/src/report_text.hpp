#pragma once
// Text helpers shared by the report's sections (private to the runner; html_escape is public, in
// areabench/runner/report.hpp).
#include <cctype>
#include <string>

namespace areabench::runner {

// A file-name part: letters, digits and '-' kept, every other character replaced by `with`.
inline std::string file_slug(const std::string& s, char with) {
  std::string o;
  for (char c : s) o += std::isalnum(static_cast<unsigned char>(c)) || c == '-' ? c : with;
  return o;
}

}  // namespace areabench::runner
