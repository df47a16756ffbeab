#pragma once
// The report's front-end files, embedded at build time (bench/runner/CMakeLists.txt,
// cmake/EmbedFiles.cmake). Private to the runner library.
#include <string>

namespace areabench::runner {

// Writes DIR/assets/echarts.min.js (and its licence notice), report.js and report.css.
void write_report_assets(const std::string& dir);

// Writes PATH atomically (temporary file, then rename); std::runtime_error naming the file.
void write_text_file(const std::string& path, const std::string& content);

}  // namespace areabench::runner
