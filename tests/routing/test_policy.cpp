// The on-board routing policy (problems/routing): the 2-stage example of thesis Fig. 7-14 with
// closed-form answers, the training recursion on a hand-made simulation, the policy file and
// the on-board route() from CTD samples.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "areabench/errors.hpp"
#include "areabench/routing/policy.hpp"
#include "json_reader.hpp"
#include <nlohmann/json.hpp>

using namespace areabench;
using namespace areabench::routing;

namespace {

// Fig. 7-14: a 2-stage problem. Segment 1 (0 -> 1 km) is common; at waypoint 1 the vehicle
// chooses red (z2 = 20 m) or blue (z2 = 40 m). Features: g = 2 group means of segment 1 (the
// "1st and 2nd in-situ measurement"). Candidate 0 (base) = red.
Policy fig714_policy(Rule rule, const std::vector<std::array<double, 2>>& x, const std::vector<std::array<double, 2>>& q,
                     double L, int k, double h) {
  Policy p;
  p.rule = rule;
  p.groups = 2;
  p.h = h;
  p.stage_spacing_m = 1000;
  p.sample_spacing_m = 1.54;
  p.depth_tolerance_m = 0.5;
  p.candidates = {{5, 10, 20}, {5, 10, 40}};
  p.nodes = tree_nodes(p.candidates, 0);
  auto& n = p.nodes.at(0);
  n.feature_mean = {0, 0};
  n.feature_sd = {1, 1};
  n.train_count = static_cast<int>(x.size());
  for (size_t i = 0; i < x.size(); ++i) {
    n.train_x.insert(n.train_x.end(), x[i].begin(), x[i].end());
    n.train_q.insert(n.train_q.end(), q[i].begin(), q[i].end());
  }
  n.L = L;
  n.k = k;
  double s = 0;
  for (auto& qi : q) s += qi[0];
  n.q_scale = s / q.size();
  return p;
}

Choice decide_at(const Policy& p, double f1, double f2) {
  const double raw[2] = {f1, f2};
  std::vector<double> scratch(2 + p.nodes[0].train_count + 1);
  return decide(p, p.nodes[0], raw, scratch.data());
}

}  // namespace

TEST(RoutingTree, NodesOfFig714) {
  const auto nodes = tree_nodes({{5, 10, 20}, {5, 10, 40}}, 0);
  ASSERT_EQ(nodes.size(), 1u);
  EXPECT_EQ(nodes[0].stage, 1);
  EXPECT_EQ(nodes[0].children_m, (std::vector<double>{20, 40}));
  EXPECT_EQ(nodes[0].reference, 0);
  EXPECT_EQ(nodes[0].child_candidates, (std::vector<std::vector<int>>{{0}, {1}}));
}

TEST(RoutingTree, BranchThatRejoinsGivesOneNodeAndReferenceIsBase) {
  // Base 5,10,20,30; branch off at waypoint 1 (z2 = 40) rejoining at waypoint 3.
  const auto nodes = tree_nodes({{5, 10, 20, 30}, {5, 10, 40, 30}, {5, 15, 20, 30}}, 0);
  ASSERT_EQ(nodes.size(), 2u);
  EXPECT_EQ(nodes[0].stage, 0);
  EXPECT_EQ(nodes[0].children_m, (std::vector<double>{10, 15}));
  EXPECT_EQ(nodes[1].stage, 1);
  EXPECT_EQ(nodes[1].prefix_m, (std::vector<double>{5, 10}));
  EXPECT_EQ(nodes[1].reference, 0);
  EXPECT_THROW(tree_nodes({{5, 10, 20}, {5, 10, 20}}, 0), std::invalid_argument);
  EXPECT_THROW(tree_nodes({{5, 10, 20}, {6, 10, 20}}, 0), std::invalid_argument);
}

TEST(RoutingFeatures, GroupMeansOfConsecutiveSamples) {
  std::vector<CtdSample> s;
  for (int i = 0; i < 7; ++i) s.push_back({i * 1.0, 5, 1500.0 + i});
  double f[3];
  segment_features(s.data(), 7, 3, f);  // groups of 3, 2, 2 samples
  EXPECT_DOUBLE_EQ(f[0], 1501.0);
  EXPECT_DOUBLE_EQ(f[1], 1503.5);
  EXPECT_DOUBLE_EQ(f[2], 1505.5);
}

// Two training points, one per cluster: the normalised kernel average has a closed form.
TEST(RoutingFig714, KernelQClosedForm) {
  const double L = 2.0;
  // Cluster "1st > 2nd" at (1, -1): red is better (Q 1 vs 2); cluster "2nd > 1st" at (-1, 1): blue.
  Policy p = fig714_policy(Rule::KernelQ, {{1, -1}, {-1, 1}}, {{1, 2}, {2, 1}}, L, 1, 0.0);
  for (const auto& [f1, f2] : std::vector<std::pair<double, double>>{{1, -1}, {0.3, 0.1}, {-2, 0.5}, {0.9, -1.4}}) {
    const double dA = (f1 - 1) * (f1 - 1) + (f2 + 1) * (f2 + 1), dB = (f1 + 1) * (f1 + 1) + (f2 - 1) * (f2 - 1);
    const double wA = std::exp(-dA / L), wB = std::exp(-dB / L);
    const double red = (wA * 1 + wB * 2) / (wA + wB), blue = (wA * 2 + wB * 1) / (wA + wB);
    const Choice c = decide_at(p, f1, f2);
    ASSERT_EQ(c.score.size(), 2u);
    EXPECT_NEAR(c.score[0], red, 1e-12);
    EXPECT_NEAR(c.score[1], blue, 1e-12);
    // Closed form: red iff closer to cluster A, i.e. iff f1 > f2 (the thesis's linear rule).
    EXPECT_EQ(c.child, f1 > f2 ? 0 : 1) << f1 << "," << f2;
  }
}

// Conservatism: h moves the boundary toward the non-base branch by a computable amount.
TEST(RoutingFig714, ConservatismShiftsTheBoundary) {
  const double L = 2.0, h = 0.1;
  Policy p = fig714_policy(Rule::KernelQ, {{1, -1}, {-1, 1}}, {{1, 2}, {2, 1}}, L, 1, h);
  // q_scale = mean Q(red) = 1.5, penalty 0.15. blue - red = (wA - wB)/(wA + wB) = tanh((dB - dA)/(2L))
  // with dB - dA = 4 (f1 - f2); blue wins iff tanh(2 (f1 - f2) / L) < -0.15.
  const double t = std::atanh(0.15) * L / 2;  // boundary in f1 - f2
  EXPECT_EQ(decide_at(p, -t / 2 + 0.01, t / 2 - 0.01).child, 0);  // just inside: stays on the base
  EXPECT_EQ(decide_at(p, -t / 2 - 0.01, t / 2 + 0.01).child, 1);
}

// Many noisy points per cluster (Fig. 7-14b): kernel_q and knn pick red for the first cluster
// and blue for the second.
TEST(RoutingFig714, KernelAndKnnClassifyNoisyClusters) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0, 0.3);
  std::vector<std::array<double, 2>> x, q;
  for (int i = 0; i < 40; ++i) {
    const bool a = i % 2 == 0;
    x.push_back({(a ? 1 : -1) + n(rng), (a ? -1 : 1) + n(rng)});
    q.push_back({a ? 1.0 + 0.2 * n(rng) : 2.0 + 0.2 * n(rng), a ? 2.0 + 0.2 * n(rng) : 1.0 + 0.2 * n(rng)});
  }
  for (Rule r : {Rule::KernelQ, Rule::Knn}) {
    Policy p = fig714_policy(r, x, q, 0.5, 5, 0.0);
    EXPECT_EQ(decide_at(p, 1.1, -0.8).child, 0) << to_string(r);
    EXPECT_EQ(decide_at(p, -0.9, 1.2).child, 1) << to_string(r);
    Policy s = fig714_policy(Rule::Static, x, q, 0.5, 5, 0.0);
    EXPECT_EQ(decide_at(s, -0.9, 1.2).child, 0);
  }
}

namespace {

// CTD samples of segment 1 (0..1000 m, 5 -> 10 m) whose first half reads 1500 + c1 and second
// half 1500 + c2 m/s.
std::vector<CtdSample> segment1(double c1, double c2) {
  std::vector<CtdSample> s;
  const int n = 650;  // 1000 m / 1.54 m
  for (int i = 0; i < n; ++i) {
    const double r = i * 1000.0 / n;
    s.push_back({r, 5 + 5 * r / 1000.0, 1500 + (i < n / 2 ? c1 : c2)});
  }
  return s;
}

// The Fig. 7-14 policy with physical training statistics: features standardised around 1500 m/s.
Policy fig714_route_policy() {
  Policy p = fig714_policy(Rule::KernelQ, {{1, -1}, {-1, 1}}, {{1, 2}, {2, 1}}, 2.0, 1, 0.0);
  p.nodes[0].feature_mean = {1500, 1500};
  return p;
}

}  // namespace

TEST(RoutingRoute, OnBoardDecisionFromSamplesAndFileRoundTrip) {
  Policy p = fig714_route_policy();
  const std::string text = policy_to_json(p);
  const Policy back = parse_policy(text, "mem");
  EXPECT_EQ(policy_to_json(back), text);
  // No data: at the start, the only continuation is the common segment.
  RouteResult r0 = route(back, {});
  EXPECT_EQ(r0.stage, 0);
  EXPECT_DOUBLE_EQ(r0.next_depth_m, 10);
  EXPECT_DOUBLE_EQ(r0.next_range_m, 1000);
  // After segment 1: red when the first measurement is bigger.
  RouteResult red = route(back, segment1(1.0, -1.0));
  EXPECT_EQ(red.stage, 1);
  EXPECT_DOUBLE_EQ(red.next_depth_m, 20);
  EXPECT_EQ(red.path_m, (std::vector<double>{5, 10, 20}));
  RouteResult blue = route(back, segment1(-1.0, 1.0));
  EXPECT_DOUBLE_EQ(blue.next_depth_m, 40);
  // Samples off the policy's path are rejected.
  auto off = segment1(1.0, -1.0);
  off[100].z_m += 5;
  EXPECT_THROW(route(back, off), std::invalid_argument);
  // CSV reader.
  const auto path = std::filesystem::temp_directory_path() / "areabench_route_test.csv";
  {
    std::ofstream f(path);
    f << "# test\nt_s,r_m,z_m,c_m_s\n";
    for (const auto& s : segment1(-1.0, 1.0)) f << 0 << "," << s.r_m << "," << s.z_m << "," << s.c_m_s << "\n";
  }
  EXPECT_DOUBLE_EQ(route(back, read_ctd_csv(path.string())).next_depth_m, 40);
  {
    std::ofstream f(path);
    f << "r_m,z_m\n1,2\n";
  }
  EXPECT_THROW(read_ctd_csv(path.string()), InputError);
  std::filesystem::remove(path);
}

TEST(RoutingPolicyFile, ErrorsNameTheField) {
  Policy p = fig714_route_policy();
  std::string text = policy_to_json(p);
  auto expect_field = [](const std::string& t, const std::string& field) {
    try {
      parse_policy(t, "pol.json");
      ADD_FAILURE() << "no error for " << field;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), field) << e.what();
      EXPECT_EQ(e.file(), "pol.json");
    }
  };
  auto with = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return t.replace(at, from.size(), to);
  };
  expect_field(with("\"version\":1", "\"version\":3"), "version");
  expect_field(with("\"version\":1", "\"version\":2"), "features.space");  // version 2 names its posterior feature space
  expect_field(with("\"rule\":\"kernel_q\"", "\"rule\":\"magic\""), "rule");
  expect_field(with("\"L\":2.0", "\"L\":-1.0"), "nodes[0].L");
  expect_field(with("\"h\":0.0", "\"h\":null"), "h");
  expect_field("[1,2]", "(document)");
}


// Issue 22: every field of a policy file in its range; the tree fields as the candidates give them.
TEST(RoutingPolicyFile, RangesAndTreeFieldsAreChecked) {
  const std::string text = policy_to_json(fig714_route_policy());
  const nlohmann::json good = nlohmann::json::parse(text);
  auto expect_field = [&](const std::string& ptr, const nlohmann::json& v, const std::string& field) {
    nlohmann::json j = good;
    j[nlohmann::json::json_pointer(ptr)] = v;
    try {
      parse_policy(j.dump(), "pol.json");
      ADD_FAILURE() << "no error for " << ptr << " = " << v.dump();
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), field) << e.what();
    }
  };
  EXPECT_NO_THROW(parse_policy(text, "pol.json"));
  expect_field("/sample_spacing_m", -1, "sample_spacing_m");
  expect_field("/depth_tolerance_m", -1, "depth_tolerance_m");
  expect_field("/stage_spacing_m", 0, "stage_spacing_m");
  expect_field("/h", -0.5, "h");
  expect_field("/nodes/0/q_scale", -1.5, "nodes[0].q_scale");
  expect_field("/nodes/0/q_scale", 3.0, "nodes[0].q_scale");  // not the mean Q of the reference child (1.5)
  expect_field("/nodes/0/reference", 1, "nodes[0].reference");
  expect_field("/nodes/0/child_candidates", nlohmann::json::parse("[[1],[0]]"), "nodes[0].child_candidates");
  expect_field("/nodes/0/prefix_m", nlohmann::json::parse("[5, 12]"), "nodes[0].prefix_m");
  expect_field("/nodes/0/first_segment", 2, "nodes[0].first_segment");
  expect_field("/nodes/0/feature_sd/0", 1e-300, "nodes[0].feature_sd[0]");
  expect_field("/nodes/0/feature_mean/1", 0, "nodes[0].feature_mean[1]");
  expect_field("/nodes/0/train_x/1/0", 1e308, "nodes[0].train_x[1][0]");
  expect_field("/nodes/0/train_q/1/0", -1, "nodes[0].train_q[1][0]");
  expect_field("/nodes/0/k", 4294967297LL, "nodes[0].k");
  expect_field("/features/groups", 0, "features.groups");
  // A static policy carries placeholder statistics (mean 0, sd 1): still readable.
  Policy s = fig714_route_policy();
  s.rule = Rule::Static;
  s.nodes[0].feature_mean = {0, 0};
  EXPECT_NO_THROW(parse_policy(policy_to_json(s), "static.json"));
}

// Issue 22: CTD samples are sea-water sound speeds in flight order without gaps; a log that ends
// mid-leg is compared with the depth along the leg decided at the last waypoint.
TEST(RoutingRoute, CtdLogChecksAndTheLegAfterTheLastWaypoint) {
  const Policy p = parse_policy(policy_to_json(fig714_route_policy()), "mem");
  auto error_of = [&](const std::vector<CtdSample>& s) -> std::string {
    try {
      route(p, s);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  auto s = segment1(1.0, -1.0);
  s[10].c_m_s = 9000;
  EXPECT_NE(error_of(s).find("CTD sample 11: c_m_s = 9000"), std::string::npos) << error_of(s);
  s = segment1(1.0, -1.0);
  s[10].c_m_s = 1.5;  // km/s
  EXPECT_NE(error_of(s).find("sound speed in [1300, 1800]"), std::string::npos);
  s = segment1(1.0, -1.0);
  s.insert(s.begin() + 20, s[19]);  // a repeated row
  EXPECT_NE(error_of(s).find("CTD sample 21"), std::string::npos) << error_of(s);
  s = segment1(1.0, -1.0);
  s.erase(s.begin() + 100, s.begin() + 200);  // 150 m without samples
  EXPECT_NE(error_of(s).find("gap"), std::string::npos) << error_of(s);
  s = segment1(1.0, -1.0);
  s.erase(s.begin(), s.begin() + 20);  // starts 30 m down the first leg
  EXPECT_NE(error_of(s).find("the start (r = 0)"), std::string::npos) << error_of(s);
  // Mid-leg: blue (40 m) decided at waypoint 1, then 300 m of the leg 10 -> 40 m.
  s = segment1(-1.0, 1.0);
  for (double r = 1000; r <= 1300; r += 1.5) s.push_back({r, 10 + 30 * (r - 1000) / 1000, 1500});
  RouteResult res = route(p, s);
  EXPECT_EQ(res.stage, 1);
  EXPECT_DOUBLE_EQ(res.next_depth_m, 40);
  // The same samples after features that choose red (20 m): off the leg 10 -> 20 m.
  for (int i = 0; i < 650; ++i) s[i].c_m_s = 1500 + (i < 325 ? 1.0 : -1.0);
  EXPECT_NE(error_of(s).find("leg 1 -> 2"), std::string::npos) << error_of(s);
  // CSV: decimal only, physical, not empty.
  const auto path = std::filesystem::temp_directory_path() / "areabench_route_ranges.csv";
  for (const std::string& bad : {std::string("r_m,z_m,c_m_s\n0,5,0x10\n"), std::string("r_m,z_m,c_m_s\n0,5,-1500\n"),
                                 std::string("r_m,z_m,c_m_s\n0,5,0\n"), std::string("r_m,z_m,c_m_s\n"),
                                 std::string("r_m,z_m,c_m_s\n0,5,1500\n0,5,1500\n"), std::string("r_m,z_m,c_m_s\n0,5,1500x\n")}) {
    std::ofstream(path) << bad;
    EXPECT_THROW(read_ctd_csv(path.string()), InputError) << bad;
  }
  std::filesystem::remove(path);
}

// The loader's fast JSON reader builds the DOM nlohmann's parser builds (same values, same number
// types: the dumps are equal), and declines (false: the loader then asks nlohmann) whatever it
// does not take, so every invalid file gets nlohmann's verdict as before.
TEST(RoutingPolicyFile, FastReaderIsNlohmannsDomOrDeclines) {
  const std::vector<std::string> same = {
      "{}", "[]", " [1, -1, 0, -0, 1.5, -2.25e-3, 1E5, 18446744073709551615, -9223372036854775808] ",
      R"({"a": 1, "b": [true, false, null], "c": {"d": "x y", "e": []}})",
      R"({"a": 1, "a": 2})",                                 // a repeated key: the last wins in both
      R"(["esc \" \\ \/ \b \f \n \r \t \u00e9 \ud83d\ude00", "cafÃ©"])",  // escapes, UTF-8: through nlohmann
      "\t\r\n{\"k\" :\n[ 1 ,2 ]}\n"};
  for (const std::string& text : same) {
    SCOPED_TRACE(text);
    nlohmann::json fast;
    ASSERT_TRUE(detail::fast_json_parse(text, fast));
    const nlohmann::json ref = nlohmann::json::parse(text);
    EXPECT_EQ(fast, ref);
    EXPECT_EQ(fast.dump(), ref.dump());  // 1 and 1.0 compare equal; their dumps do not
  }
  nlohmann::json v;
  ASSERT_TRUE(detail::fast_json_parse("[3, -3, 3.0]", v));
  EXPECT_TRUE(v[0].is_number_unsigned());
  EXPECT_TRUE(v[1].is_number_integer() && !v[1].is_number_unsigned());
  EXPECT_TRUE(v[2].is_number_float());
  ASSERT_TRUE(detail::fast_json_parse(R"({"a": 1, "a": 2})", v));
  EXPECT_EQ(v.at("a"), 2);
  const std::vector<std::string> declined = {
      "", "01", "1.", ".5", "+1", "-", "1e", "1e400", "-1e400", "18446744073709551616", "-9223372036854775809", "[1,]",
      R"({"a":1,})", R"({"a" 1})", "[1] x", "nul", "tru", "\"abc", R"("\x")", "\"a\x01b\"", "\"\xff\"", "[1 2]",
      "{1: 2}", "/* c */ 1", std::string(300, '[') + std::string(300, ']')};
  for (const std::string& text : declined) {
    SCOPED_TRACE(text);
    nlohmann::json out;
    EXPECT_FALSE(detail::fast_json_parse(text, out));
  }
  // Nesting to 256 levels is read; the 300-level document above goes to nlohmann, which reads it.
  const std::string deep = std::string(256, '[') + std::string(256, ']');
  ASSERT_TRUE(detail::fast_json_parse(deep, v));
  EXPECT_EQ(v.dump(), nlohmann::json::parse(deep).dump());
  EXPECT_NO_THROW(nlohmann::json::parse(std::string(300, '[') + std::string(300, ']')));
  // A policy file whose text the fast reader declines (an extra top-level integer past 64 bits)
  // loads exactly as the file without it.
  const std::string ex = std::string(AREABENCH_SOURCE_DIR) + "/problems/routing/examples/policy.json";
  std::ifstream f(ex);
  std::stringstream ss;
  ss << f.rdbuf();
  std::string text = ss.str();
  const Policy a = parse_policy(text, ex);
  const auto at = text.rfind('}');
  ASSERT_NE(at, std::string::npos);
  std::string odd = text;
  odd.insert(at, R"(,"big":18446744073709551616)");  // past 64 bits: nlohmann reads it as a double
  nlohmann::json j;
  EXPECT_FALSE(detail::fast_json_parse(odd, j));
  const Policy b = parse_policy(odd, ex);
  EXPECT_EQ(policy_to_json(a), policy_to_json(b));
  EXPECT_EQ(a.meta_json, b.meta_json);
}
