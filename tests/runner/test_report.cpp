// report: files exist, the HTML references every figure (SVG and PNG), missing gnuplot is named.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <set>

#include "report_stats.hpp"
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
  // Per instance: σ maps, gap bars, anytime; plus 2 profiles, ECDF over evaluations and time, timing,
  // and the bundled family's critical-difference diagram.
  EXPECT_EQ(svg.size(), 2u * 3 + 5 + 1);
  EXPECT_TRUE(svg.count("cd-bundled-svp_path.svg"));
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

TEST(Report, SignificanceSectionWithCriticalDifferenceDiagramAndClaims) {
  const std::string dir = test::temp_dir("report-stats");
  const std::string suite = dir + "/suite.json";
  test::write_file(suite, R"({"instances": [")" + test::instance_path("fig7-10.json") + R"(", ")" + test::instance_path("small.json") +
                              R"("], "solvers": ["lookback:n=2", "lookback", "yoyo", "predetermined"]})");
  ASSERT_EQ(test::cli("run '" + suite + "' --db '" + dir + "/db.sqlite'").code, 0);
  const auto r = test::cli("report --db '" + dir + "/db.sqlite' --out '" + dir + "/out'");
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string html = test::read_file(dir + "/out/index.html");
  const std::string md = test::read_file(dir + "/out/summary.md");
  EXPECT_NE(html.find("<h2>Significance</h2>"), std::string::npos);
  EXPECT_NE(md.find("## Significance"), std::string::npos);
  // Two instances cannot make four solvers differ: the summary says so.
  EXPECT_NE(html.find("Family bundled (svp_path, 2 instances, 4 solvers)"), std::string::npos) << html;
  EXPECT_NE(html.find("no solver difference is significant"), std::string::npos) << html;
  // The CD diagram: every solver labelled with its mean rank, the CD bar drawn.
  const std::string cd = test::read_file(dir + "/out/cd-bundled-svp_path.svg");
  ASSERT_FALSE(cd.empty());
  EXPECT_NE(cd.find("</svg>"), std::string::npos);
  EXPECT_NE(cd.find("CD = "), std::string::npos);
  for (const char* s : {"lookback:n=2 (", "lookback (", "yoyo (", "predetermined ("}) EXPECT_NE(cd.find(s), std::string::npos) << s;
  EXPECT_TRUE(fs::exists(dir + "/out/cd-bundled-svp_path.png"));
  EXPECT_NE(html.find("src=\"cd-bundled-svp_path.svg\""), std::string::npos);
  // Claims table: the four orderings with their fraction over the 2 instances and a Wilson interval.
  EXPECT_NE(html.find("Robustness of the thesis"), std::string::npos);
  EXPECT_NE(html.find("<td>lookback:n=2 &gt;= yoyo</td><td>9-13</td><td>2/2</td>"), std::string::npos) << html;
}

TEST(Report, CriticalDifferenceCliques) {
  // Ranks 1, 1.5, 2.9, 3 with CD 1.5: {0,1} (2.9 - 1 > CD) and {1,2,3}; {2,3} lies inside it.
  EXPECT_EQ(cd_cliques({1.0, 1.5, 2.9, 3.0}, 1.5), (std::vector<std::pair<int, int>>{{0, 1}, {1, 3}}));
  EXPECT_EQ(cd_cliques({1.0, 2.0, 3.0}, 0.5), (std::vector<std::pair<int, int>>{}));
  EXPECT_EQ(cd_cliques({1.0, 2.0, 3.0}, 5.0), (std::vector<std::pair<int, int>>{{0, 2}}));
}

// Generated family members: only the first --family-figures N of each (family, problem) get a
// section with figures, the first of them says how many are left out; -1 draws all.
TEST(Report, FamilyFiguresDrawsTheFirstNOfEachFamily) {
  const std::string dir = test::temp_dir("report-family");
  const std::string suite = dir + "/suite.json";
  test::write_file(suite, R"({"instances": [")" + test::instance_path("fig7-10.json") +
                              R"(", {"generate": "size-1", "count": 3, "seed": 2}], "solvers": ["yoyo", "predetermined"]})");
  ASSERT_EQ(test::cli("run '" + suite + "' --db '" + dir + "/db.sqlite'").code, 0);
  auto sections = [&](const std::string& extra) {
    const auto r = test::cli("report --db '" + dir + "/db.sqlite' --out '" + dir + "/out" + extra + "' " + extra);
    EXPECT_EQ(r.code, 0) << r.output;
    const std::string html = test::read_file(dir + "/out" + extra + "/index.html");
    int n = 0;
    for (size_t p = html.find("<h2 id=\"g-size-1-2-"); p != std::string::npos; p = html.find("<h2 id=\"g-size-1-2-", p + 1)) ++n;
    EXPECT_NE(html.find("<h2 id=\"g-fig7-10"), std::string::npos);  // bundled: always drawn
    return std::make_pair(n, html.find("Family <code>size-1</code>: 3 instances") != std::string::npos);
  };
  EXPECT_EQ(sections(""), std::make_pair(1, true));
  EXPECT_EQ(sections("--family-figures 2"), std::make_pair(2, true));
  EXPECT_EQ(sections("--family-figures -1"), std::make_pair(3, false));
  EXPECT_EQ(sections("--family-figures 0"), std::make_pair(0, false));
}

}  // namespace
}  // namespace areabench::runner
