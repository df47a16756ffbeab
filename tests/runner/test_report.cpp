// report: files exist, the HTML references every figure (SVG and PNG), missing gnuplot is named.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <set>

#include "test_helpers.hpp"

namespace areabench::runner {
namespace {

namespace fs = std::filesystem;

TEST(Report, WritesHtmlReferencingEveryFigure) {
  const std::string dir = test::temp_dir("report");
  const std::string suite = dir + "/suite.json";
  test::write_file(suite, R"({"repetitions": 2, "instances": [")" + test::instance_path("fig7-10.json") + R"(", ")" +
                              test::instance_path("small.json") + R"("], "solvers": ["exhaustive", "yoyo", "predetermined"]})");
  ASSERT_EQ(test::cli("run '" + suite + "' --db '" + dir + "/db.sqlite'").code, 0);
  const auto r = test::cli("report --db '" + dir + "/db.sqlite' --out '" + dir + "/out'");
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string html = test::read_file(dir + "/out/index.html");
  const std::string md = test::read_file(dir + "/out/summary.md");
  ASSERT_FALSE(html.empty());
  ASSERT_FALSE(md.empty());
  std::set<std::string> svg, png;
  for (const auto& e : fs::directory_iterator(dir + "/out")) {
    if (e.path().extension() == ".svg") svg.insert(e.path().filename().string());
    if (e.path().extension() == ".png") png.insert(e.path().filename().string());
  }
  // Per instance: σ maps, gap bars, anytime; plus 2 profiles, ECDF over evaluations and time, timing.
  EXPECT_EQ(svg.size(), 2u * 3 + 5);
  EXPECT_EQ(png.size(), svg.size());
  for (const auto& f : svg) {
    EXPECT_NE(html.find("src=\"" + f + "\""), std::string::npos) << f;
    EXPECT_GT(fs::file_size(dir + "/out/" + f), 2000u) << f;
    EXPECT_NE(test::read_file(dir + "/out/" + f).find("</svg>"), std::string::npos) << f;
  }
  for (const auto& f : png) {
    EXPECT_NE(html.find("href=\"" + f + "\""), std::string::npos) << f;
    EXPECT_NE(md.find("(" + f + ")"), std::string::npos) << f;
  }
  // Axis labels with units reach the figures.
  const std::string sigma = test::read_file(dir + "/out/small-svp_path-sigma.svg");
  EXPECT_NE(sigma.find("depth z (m)"), std::string::npos);
  EXPECT_NE(sigma.find("σ (m/s)"), std::string::npos);
  EXPECT_NE(html.find("Pairwise win rates"), std::string::npos);

  const std::string cmd = "AREABENCH_GNUPLOT=/nonexistent/gnuplot '" + std::string(AREABENCH_CLI) + "' report --db '" + dir +
                          "/db.sqlite' --out '" + dir + "/out3' > '" + dir + "/nognuplot.log' 2>&1";
  EXPECT_NE(std::system(cmd.c_str()), 0);
  EXPECT_NE(test::read_file(dir + "/nognuplot.log").find("apt-get install gnuplot-nox"), std::string::npos);
}

}  // namespace
}  // namespace areabench::runner
