#include "report_assets.hpp"

#include <cstddef>
#include <filesystem>

namespace areabench::runner {

namespace assets {
extern const unsigned char echarts_js[];
extern const std::size_t echarts_js_size;
extern const unsigned char report_js[];
extern const std::size_t report_js_size;
extern const unsigned char report_css[];
extern const std::size_t report_css_size;
}  // namespace assets

namespace {
std::string bytes(const unsigned char* p, std::size_t n) { return std::string(reinterpret_cast<const char*>(p), n); }
}  // namespace

void write_report_assets(const std::string& dir) {
  namespace fs = std::filesystem;
  const fs::path a = fs::path(dir) / "assets";
  fs::create_directories(a);
  write_text_file((a / "echarts.min.js").string(), bytes(assets::echarts_js, assets::echarts_js_size));
  write_text_file((a / "report.js").string(), bytes(assets::report_js, assets::report_js_size));
  write_text_file((a / "report.css").string(), bytes(assets::report_css, assets::report_css_size));
  write_text_file((a / "README.txt").string(),
                  "Front-end of this areabench report (works offline from file://).\n"
                  "echarts.min.js: Apache ECharts (Apache License 2.0, https://echarts.apache.org), copied from the npm\n"
                  "package pinned in areabench's bench/runner/web/package-lock.json.\n"
                  "report.js, report.css: areabench (BSD-3-Clause).\n");
}

}  // namespace areabench::runner
