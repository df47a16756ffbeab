#include <gtest/gtest.h>

#include <string>

#include "areabench/errors.hpp"
#include "areabench/graph.hpp"
#include "helpers.hpp"

namespace areabench {
namespace {

using test::bundled;

TEST(PathGraph, Fig710Counts) {
  const Instance inst = bundled("fig7-10.json");
  const PathGraph g(inst);
  EXPECT_EQ(g.node_count(), 17);
  EXPECT_EQ(g.arc_count(), 46);
  EXPECT_EQ(g.path_count().str(), "139");
  EXPECT_EQ(g.stages(), 4);
  EXPECT_EQ(g.levels_m().size(), 4u);
}

TEST(PathGraph, FullyConnectedCountIsLevelsToTheStages) {
  const Instance inst = bundled("mb06-b5.json");
  const PathGraph g(inst);
  EXPECT_EQ(g.levels_m().size(), 9u);
  EXPECT_EQ(g.stages(), 10);
  EXPECT_EQ(g.path_count().str(), "3486784401");  // 9^10
  EXPECT_EQ(g.node_count(), 1 + 9 * 10 + 1);
  EXPECT_EQ(g.arc_count(), 9 + 81 * 9 + 9);
}

// Decimal string multiplication, independent of BigCount.
std::string times(const std::string& a, int m) {
  std::string r;
  int carry = 0;
  for (auto it = a.rbegin(); it != a.rend(); ++it) {
    const int v = (*it - '0') * m + carry;
    r.insert(r.begin(), char('0' + v % 10));
    carry = v / 10;
  }
  while (carry) r.insert(r.begin(), char('0' + carry % 10)), carry /= 10;
  return r;
}

TEST(PathGraph, HugeCountsAreExact) {
  Instance inst = bundled("mb06-b5.json");
  inst.graph.level_spacing_m = 75.0 / 29;  // 30 levels
  inst.graph.stage_spacing_m = 200;         // 50 stages
  inst.auv.max_pitch_deg = 30;              // every level reachable in one stage
  const PathGraph g(inst);
  ASSERT_EQ(g.levels_m().size(), 30u);
  ASSERT_EQ(g.stages(), 50);
  std::string expect = "1";
  for (int i = 0; i < 50; ++i) expect = times(expect, 30);
  const BigCount c = g.path_count();
  EXPECT_EQ(c.str(), expect);  // 30^50 ~ 7e73: far beyond 128 bits
  EXPECT_FALSE(c.fits_uint64());
  EXPECT_FALSE(c.exact_in_double());
}

TEST(BigCount, Basics) {
  BigCount a(999999999);
  a += BigCount(1);
  EXPECT_EQ(a.str(), "1000000000");
  BigCount b(UINT64_MAX);
  b += BigCount(1);
  EXPECT_EQ(b.str(), "18446744073709551616");
  EXPECT_FALSE(b.fits_uint64());
  EXPECT_TRUE(BigCount(std::uint64_t{1} << 53).exact_in_double());
  BigCount c(std::uint64_t{1} << 53);
  c += BigCount(1);
  EXPECT_FALSE(c.exact_in_double());
  EXPECT_EQ(BigCount(0).str(), "0");
}

TEST(PathGraph, SeabedClearancePrunesNodes) {
  Instance inst = bundled("small.json");
  // Seabed rises to 40 m at the end: levels deeper than 40 - 5 m vanish near there.
  inst.section.bathymetry_m.pts = {{0, 90}, {3000, 90}, {6000, 40}};
  const PathGraph g(inst);
  for (int id : g.stage_nodes(6)) EXPECT_LE(g.nodes()[id].depth_m, 35 + 1e-9);
  EXPECT_FALSE(g.stage_nodes(6).empty());
}

TEST(CheckPath, NamesSegmentAndConstraint) {
  const Instance inst = bundled("small.json");
  try {
    check_path(inst, {5, 25, 65, 45, 35, 25, 15});  // 25 -> 65 is 40 m in 1 km: > 20.9 m
    FAIL() << "expected InfeasibleSolution";
  } catch (const InfeasibleSolution& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("segment 2"), std::string::npos) << m;
    EXPECT_NE(m.find("pitch"), std::string::npos) << m;
  }
  EXPECT_THROW(check_path(inst, {5, 25, 45}), InfeasibleSolution);           // wrong length
  EXPECT_THROW(check_path(inst, {6, 25, 45, 45, 35, 25, 15}), InfeasibleSolution);  // wrong start
  EXPECT_THROW(check_path(inst, {5, 25, 45, 65, 75, 65, 65}), InfeasibleSolution);  // below LB
  EXPECT_NO_THROW(check_path(inst, {5, 25, 45, 65, 55, 35, 15}));
  EXPECT_NO_THROW(check_path(inst, {5, 12.5, 30, 40.1, 40.1, 30, 20}));  // continuous depths
}

}  // namespace
}  // namespace areabench
