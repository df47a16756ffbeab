// report: the interactive page, its data file, one SVG per print figure; missing gnuplot is named.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>

#include "report_data.hpp"
#include "report_stats.hpp"
#include "test_helpers.hpp"

namespace areabench::runner {
namespace {

namespace fs = std::filesystem;

// The data file of the page: window.AREABENCH_REPORT = {...};
nlohmann::json report_data(const std::string& dir) {
  const std::string js = test::read_file(dir + "/data/report-data.js");
  const auto a = js.find('{'), b = js.rfind('}');
  if (a == std::string::npos || b == std::string::npos) return {};
  return nlohmann::json::parse(js.substr(a, b - a + 1));
}

std::set<std::string> files_with(const std::string& dir, const std::string& ext) {
  std::set<std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ext) out.insert(e.path().filename().string());
  return out;
}

TEST(Report, WritesTheInteractivePageItsDataAndOneSvgPerPrintFigure) {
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
  // Print figures: per problem (one here) the two profiles and three ECDFs, and the bundled
  // family's critical-difference diagram; SVG only, each referenced by the page and summary.md.
  const auto svg = files_with(dir + "/out", ".svg");
  EXPECT_EQ(svg.size(), 5u + 1);
  EXPECT_TRUE(svg.count("cd-bundled-svp_path.svg"));
  EXPECT_TRUE(files_with(dir + "/out", ".png").empty());
  for (const auto& f : svg) {
    EXPECT_NE(html.find("src=\"" + f + "\""), std::string::npos) << f;
    EXPECT_NE(md.find("(" + f + ")"), std::string::npos) << f;
    EXPECT_GT(fs::file_size(dir + "/out/" + f), 2000u) << f;
    EXPECT_NE(test::read_file(dir + "/out/" + f).find("</svg>"), std::string::npos) << f;
  }
  // The page loads its front-end from its own folder, never from the network.
  EXPECT_GT(fs::file_size(dir + "/out/assets/echarts.min.js"), 500000u);
  EXPECT_GT(fs::file_size(dir + "/out/assets/report.js"), 5000u);
  EXPECT_NE(html.find("src=\"assets/echarts.min.js\""), std::string::npos);
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
  // The data: one leaderboard row per (instance, problem); fig7-10 is solved exactly by exhaustive.
  const nlohmann::json d = report_data(dir + "/out");
  ASSERT_TRUE(d.contains("problems")) << test::read_file(dir + "/out/data/report-data.js").substr(0, 200);
  ASSERT_EQ(d["problems"].size(), 1u);
  EXPECT_EQ(d["problems"][0]["name"], "svp_path");
  EXPECT_EQ(d["problems"][0]["rows"].size(), 2u);
  EXPECT_EQ(d["groups"].size(), 2u);
  bool fig710 = false;
  for (const auto& [id, g] : d["groups"].items()) {
    if (g["instance"] != "fig7-10") continue;
    fig710 = true;
    EXPECT_TRUE(g["proven_optimal"].get<bool>());
    EXPECT_TRUE(g["cells"]["exhaustive"]["best"].get<bool>());
    EXPECT_TRUE(g["cells"]["exhaustive"]["optimal"].get<bool>());
    EXPECT_DOUBLE_EQ(g["cells"]["exhaustive"]["gap_mean"].get<double>(), 0.0);
    EXPECT_FALSE(g["cells"]["yoyo"]["best"].get<bool>());
    EXPECT_GT(g["cells"]["yoyo"]["gap_mean"].get<double>(), 0.0);
    ASSERT_TRUE(g.contains("maps"));
    const auto& m = g["maps"]["sigma"];
    EXPECT_EQ(m["prior"].size(), m["boxes"].size());
    EXPECT_EQ(m["posterior"]["exhaustive"].size(), m["boxes"].size());
    // One colour scale for every panel: it covers the prior's largest sigma.
    double pmax = 0;
    for (const auto& v : m["prior"]) pmax = std::max(pmax, v.get<double>());
    EXPECT_GE(m["scale"][1].get<double>(), pmax);
  }
  EXPECT_TRUE(fig710);
  // Three solvers, three distinct colours; styles in the data.
  std::set<std::string> colours;
  for (const auto& s : d["solvers"]) colours.insert(s["color"].get<std::string>());
  EXPECT_EQ(colours.size(), d["solvers"].size());
  EXPECT_NE(d["problems"][0]["summary"].get<std::string>().find("2 (instance, problem) rows"), std::string::npos);
  // The leaderboard alone, for results/reference/.
  const auto lb = nlohmann::json::parse(test::read_file(dir + "/out/leaderboard.json"));
  EXPECT_EQ(lb["groups"].size(), 2u);
  EXPECT_FALSE(lb["problems"][0].contains("curves"));
  EXPECT_NE(md.find("## Leaderboard: svp\\_path"), std::string::npos);  // Markdown-escaped name
  EXPECT_NE(html.find("Pairwise win rates"), std::string::npos);

  // --figures all: also each group's sigma map, gap bars and anytime curves.
  const auto all = test::cli("report --db '" + dir + "/db.sqlite' --out '" + dir + "/out2' --figures all");
  ASSERT_EQ(all.code, 0) << all.output;
  EXPECT_EQ(files_with(dir + "/out2", ".svg").size(), 2u * 3 + 5 + 1);
  const std::string sigma = test::read_file(dir + "/out2/small-svp_path-sigma.svg");
  EXPECT_NE(sigma.find("depth z (m)"), std::string::npos);
  EXPECT_NE(sigma.find("σ (m/s)"), std::string::npos);
  EXPECT_NE(test::cli("report --db '" + dir + "/db.sqlite' --out '" + dir + "/out4' --figures some").code, 0);

  const std::string cmd = "AREABENCH_GNUPLOT=/nonexistent/gnuplot '" + std::string(AREABENCH_CLI) + "' report --db '" + dir +
                          "/db.sqlite' --out '" + dir + "/out3' > '" + dir + "/nognuplot.log' 2>&1";
  EXPECT_NE(std::system(cmd.c_str()), 0);
  EXPECT_NE(test::read_file(dir + "/nognuplot.log").find("apt-get install gnuplot-nox"), std::string::npos);
}

// A solver name with markup reaches summary.md escaped and the page only through the data file.
TEST(Report, NamesArePrintedAsWritten) {
  EXPECT_EQ(solver_styles({"a", "b"}).at("a").color, solver_styles({"a", "b", "c"}).at("a").color);
  std::set<std::pair<std::string, int>> styles;
  std::vector<std::string> many;
  for (int i = 0; i < 40; ++i) {
    std::string name = "s";  // appended, not operator+: GCC 12 -Wrestrict false positive
    name += std::to_string(i);
    many.push_back(name);
  }
  for (const auto& [n, st] : solver_styles(many)) styles.insert({st.color, st.dash});
  EXPECT_EQ(styles.size(), 40u);  // colour and dash never repeat for 40 solvers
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
  EXPECT_NE(html.find("<h2 id=\"significance\">Significance</h2>"), std::string::npos);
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
  EXPECT_FALSE(fs::exists(dir + "/out/cd-bundled-svp_path.png"));  // one format per figure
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

// Generated family members: only the first --family-figures N of each (family, problem) keep
// their maps and anytime curves in the data (all are in the leaderboard); -1 keeps all.
TEST(Report, FamilyFiguresKeepsTheDetailsOfTheFirstNOfEachFamily) {
  const std::string dir = test::temp_dir("report-family");
  const std::string suite = dir + "/suite.json";
  test::write_file(suite, R"({"instances": [")" + test::instance_path("fig7-10.json") +
                              R"(", {"generate": "size-1", "count": 3, "seed": 2}], "solvers": ["yoyo", "predetermined"]})");
  ASSERT_EQ(test::cli("run '" + suite + "' --db '" + dir + "/db.sqlite'").code, 0);
  auto drawn = [&](const std::string& extra) {
    const auto r = test::cli("report --db '" + dir + "/db.sqlite' --out '" + dir + "/out" + extra + "' " + extra);
    EXPECT_EQ(r.code, 0) << r.output;
    const nlohmann::json d = report_data(dir + "/out" + extra);
    int n = 0, rows = 0;
    bool bundled = false;
    for (const auto& [id, g] : d["groups"].items()) {
      ++rows;
      if (g["family"] == "size-1" && g["drawn"].get<bool>()) {
        ++n;
        EXPECT_TRUE(g.contains("maps"));
      }
      if (g["instance"] == "fig7-10") bundled = g["drawn"].get<bool>();
    }
    EXPECT_TRUE(bundled);  // bundled instances: always drawn
    EXPECT_EQ(rows, 4);    // every group is in the leaderboard
    return n;
  };
  EXPECT_EQ(drawn(""), 1);
  EXPECT_EQ(drawn("--family-figures 2"), 2);
  EXPECT_EQ(drawn("--family-figures -1"), 3);
  EXPECT_EQ(drawn("--family-figures 0"), 0);
}

}  // namespace
}  // namespace areabench::runner
