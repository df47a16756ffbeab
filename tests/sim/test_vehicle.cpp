// The vehicle simulator and the adaptive yoyo controller: γ = ∞ is the UB-LB triangle wave,
// pitch / UB / LB / seabed clearance always hold, turns on an analytic gradient layer happen where
// |dc/dz| crosses γ (within the window), the documented choices, determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "areabench/sim/vehicle.hpp"
#include "helpers.hpp"

namespace areabench::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.141592653589793;

// A hand-built truth: c(z) piecewise linear, 1520 m/s above z1, gradient -G (s⁻¹) down to z2,
// constant below; no c1. Exact under bilinear interpolation (the kinks are nodes).
TruthField layer_field(const Instance& inst, double z1, double z2, double G) {
  auto grid = std::make_shared<TruthGrid>();
  grid->r = {0.0, inst.section.max_range_m};
  grid->z = {0.0};
  if (z1 > 0) grid->z.push_back(z1);
  grid->z.push_back(z2);
  grid->z.push_back(400.0);
  grid->mean.resize(2, static_cast<Eigen::Index>(grid->z.size()));
  for (int i = 0; i < 2; ++i)
    for (std::size_t j = 0; j < grid->z.size(); ++j) {
      const double z = grid->z[j];
      grid->mean(i, static_cast<Eigen::Index>(j)) = 1520 - G * std::clamp(z - z1, 0.0, z2 - z1);
    }
  grid->sigma = Eigen::MatrixXd::Zero(grid->mean.rows(), grid->mean.cols());
  grid->build_index();
  return TruthField(grid, Eigen::MatrixXd::Zero(grid->mean.rows(), grid->mean.cols()));
}

// small.json at 10° pitch and (almost) no noise.
Instance steep() {
  Instance inst = test::bundled("small.json");
  inst.auv.max_pitch_deg = 10;
  inst.svp.noise_variance = 1e-14;
  return inst;
}

double lower(const Instance& inst, double r) {
  return std::min(inst.auv.depth_max_m, inst.section.seabed_depth(r) - inst.auv.seabed_clearance_m);
}

// Envelope, pitch and sample spacing of any track.
void expect_flyable(const Instance& inst, const Track& tr) {
  const double th = inst.auv.max_pitch_deg * kPi / 180, h = inst.auv.sample_spacing_m();
  ASSERT_GE(tr.samples.size(), 2u);
  for (std::size_t i = 0; i < tr.samples.size(); ++i) {
    const auto& s = tr.samples[i];
    EXPECT_GE(s.z_m, inst.auv.depth_min_m - 1e-9);
    EXPECT_LE(s.z_m, lower(inst, s.r_m) + 1e-9);
    EXPECT_LE(s.r_m, inst.section.max_range_m + 1e-9);
    if (i == 0) continue;
    const auto& p = tr.samples[i - 1];
    EXPECT_NEAR(s.r_m - p.r_m, h * std::cos(th), 1e-9);      // speed v at pitch θ, one sample per dt
    EXPECT_LE(std::abs(s.z_m - p.z_m), h * std::sin(th) + 1e-9);  // never steeper than θ
    EXPECT_NEAR(s.t_s - p.t_s, 1.0 / inst.auv.ctd_rate_hz, 1e-9);
  }
  for (std::size_t i = 1; i < tr.vertices.size(); ++i) {
    const Eigen::Vector2d d = tr.vertices[i] - tr.vertices[i - 1];
    EXPECT_GE(d.x(), -1e-12);
    EXPECT_LE(std::abs(d.y()), d.x() * std::tan(th) + 1e-9);
  }
  EXPECT_EQ(tr.kinds.front(), VertexKind::Start);
  EXPECT_EQ(tr.kinds.back(), VertexKind::End);
  EXPECT_NEAR(tr.vertices.back().x(), inst.section.max_range_m, 1e-9);
}

// γ = ∞: the non-adaptive yoyo, a triangle wave between UB and LB at the maximum pitch.
TEST(Vehicle, InfiniteGammaIsTheUbLbTriangleWave) {
  const Instance inst = steep();
  const oa::OaModel M(inst);
  const TruthSet T(M);
  YoyoController ctl(20, kInf);
  const Track tr = fly(inst, ctl, T, 0);
  expect_flyable(inst, tr);
  const double ub = inst.auv.depth_min_m, lb = inst.auv.depth_max_m, th = inst.auv.max_pitch_deg * kPi / 180;
  const double leg = (lb - ub) / std::tan(th);
  ASSERT_EQ(inst.auv.start_depth_m, ub);
  // z(r) of the ideal wave: down from UB, period 2·leg.
  auto wave = [&](double r) {
    const double ph = std::fmod(r, 2 * leg);
    return ph <= leg ? ub + ph * std::tan(th) : lb - (ph - leg) * std::tan(th);
  };
  for (const auto& s : tr.samples) EXPECT_NEAR(s.z_m, wave(s.r_m), 1e-7);
  const int legs = static_cast<int>(inst.section.max_range_m / leg);
  ASSERT_EQ(tr.turns(), legs);
  for (int k = 1; k <= legs; ++k) {
    EXPECT_NEAR(tr.vertices[k].x(), k * leg, 1e-7);
    EXPECT_EQ(tr.kinds[k], k % 2 ? VertexKind::LowerBound : VertexKind::UpperBound);
  }
  EXPECT_TRUE(std::isnan(ctl.last_gradient()) || ctl.last_gradient() >= 0);
}

// Turns on an analytic layer: diving turns just below z2, climbing turns just above z1.
TEST(Vehicle, TurnsWhereTheGradientCrossesGamma) {
  const Instance inst = steep();
  const oa::OaModel M(inst);
  const TruthSet noise(M);
  const double z1 = 20, z2 = 30, G = 1.0;
  const TruthField F = layer_field(inst, z1, z2, G);
  const double dz = inst.auv.sample_spacing_m() * std::sin(inst.auv.max_pitch_deg * kPi / 180);
  for (int p : {2, 8}) {
    YoyoController ctl(p, 0.5 * G);
    const Track tr = fly(inst, ctl, F, noise, 0);
    expect_flyable(inst, tr);
    int down = 0, up = 0;
    for (std::size_t k = 1; k + 1 < tr.vertices.size(); ++k) {
      ASSERT_EQ(tr.kinds[k], VertexKind::Adaptive) << "p = " << p << ", vertex " << k;
      const double z = tr.vertices[k].y();
      const bool was_diving = tr.vertices[k].y() > tr.vertices[k - 1].y();
      if (was_diving) {
        ++down;
        EXPECT_GE(z, z2) << p;
        EXPECT_LE(z, z2 + p * dz + 1e-9) << p;
      } else {
        ++up;
        EXPECT_LE(z, z1) << p;
        EXPECT_GE(z, z1 - p * dz - 1e-9) << p;
      }
    }
    EXPECT_GE(down, 5);
    EXPECT_GE(up, 5);
    // Every adaptive leg is at least p samples long (window restarted at each turn).
    const double leg_min = (p - 1) * inst.auv.sample_spacing_m() * std::cos(inst.auv.max_pitch_deg * kPi / 180);
    for (std::size_t k = 2; k + 1 < tr.vertices.size(); ++k)
      EXPECT_GE(tr.vertices[k].x() - tr.vertices[k - 1].x(), leg_min - 1e-9) << p;
    if (p == 2) {  // two-point slope: the turn is the first sample with at most half a step in the layer
      EXPECT_LE(tr.vertices[1].y(), z2 + 1.5 * dz + 1e-9);
      EXPECT_GE(tr.vertices[1].y(), z2 + 0.5 * dz - 1e-9);
    }
  }
  // A threshold above the layer's gradient never triggers: the UB-LB wave.
  YoyoController never(2, 1.01 * G);
  const Track tr = fly(inst, never, F, noise, 0);
  for (std::size_t k = 1; k + 1 < tr.vertices.size(); ++k) EXPECT_NE(tr.kinds[k], VertexKind::Adaptive);
}

// Starting inside the gradient layer: the first estimate arms the flag, the vehicle turns up
// below the layer and then runs to UB (the layer reaches the surface: it never leaves it above).
TEST(Vehicle, StartInsideTheGradientLayer) {
  const Instance inst = steep();
  const oa::OaModel M(inst);
  const TruthSet noise(M);
  const TruthField F = layer_field(inst, 0, 30, 1.0);
  YoyoController ctl(4, 0.5);
  const Track tr = fly(inst, ctl, F, noise, 0);
  ASSERT_GE(tr.vertices.size(), 4u);
  EXPECT_EQ(tr.kinds[1], VertexKind::Adaptive);
  EXPECT_GE(tr.vertices[1].y(), 30.0);
  EXPECT_LE(tr.vertices[1].y(), 32.0);
  EXPECT_EQ(tr.kinds[2], VertexKind::UpperBound);
}

// No estimate before p samples: no adaptive turn before sample p-1.
TEST(Vehicle, NoAdaptiveTurnBeforePSamples) {
  const Instance inst = steep();
  const oa::OaModel M(inst);
  const TruthSet noise(M);
  const TruthField F = layer_field(inst, 20, 30, 1.0);
  const int p = 150;  // the first 150 samples reach 5 + 149·0.27 = 45 m: through the layer
  YoyoController ctl(p, 0.5);
  const Track tr = fly(inst, ctl, F, noise, 0);
  ASSERT_GT(tr.samples.size(), static_cast<std::size_t>(p));
  for (std::size_t k = 1; k + 1 < tr.vertices.size(); ++k)
    if (tr.kinds[k] == VertexKind::Adaptive) {
      EXPECT_GE(tr.vertices[k].x(), tr.samples[p - 1].r_m - 1e-9);
    }
  // It does turn adaptively once it has p samples (the window still straddles the layer).
  EXPECT_GE(tr.turns(), 1);
}

// The controller alone: sliding window, no restart at a turn, flag reset at a forced turn.
TEST(Vehicle, YoyoControllerChoices) {
  const Instance inst = steep();
  YoyoController ctl(3, 0.5);
  ctl.reset(inst);
  std::vector<TrackSample> s;
  VehicleState st;
  auto add = [&](double z, double c) {
    s.push_back({static_cast<double>(s.size()), z, c, static_cast<double>(s.size())});
    st.z_m = z;
    return ctl.direction(st, s);
  };
  EXPECT_EQ(add(10, 1500), +1);
  EXPECT_TRUE(std::isnan(ctl.last_gradient()));  // fewer than p samples
  EXPECT_EQ(add(11, 1500), +1);
  EXPECT_EQ(add(12, 1499), +1);  // slope over {10, 11, 12}: 0.5, not above γ
  EXPECT_NEAR(ctl.last_gradient(), 0.5, 1e-12);
  EXPECT_EQ(add(13, 1498), +1);  // {11, 12, 13}: 1 > γ: armed (sliding window)
  EXPECT_NEAR(ctl.last_gradient(), 1.0, 1e-12);
  EXPECT_EQ(add(14, 1498), -1);  // {12, 13, 14}: 0.5 <= γ after having been above: turn up
  EXPECT_NEAR(ctl.last_gradient(), 0.5, 1e-12);
  // The window restarts at the apex (sample 14): no estimate until p samples of the new leg.
  st.direction = -1;
  EXPECT_EQ(add(13.5, 1498), -1);
  EXPECT_TRUE(std::isnan(ctl.last_gradient()));
  EXPECT_EQ(add(13, 1498), -1);  // {14, 13.5, 13}: slope 0
  EXPECT_NEAR(ctl.last_gradient(), 0.0, 1e-12);
  // Forced turn: the simulator says we climb now; the flag is reset and the window restarts.
  YoyoController c2(2, 0.5);
  c2.reset(inst);
  std::vector<TrackSample> q;
  VehicleState v;
  for (int i = 0; i < 4; ++i) {
    q.push_back({double(i), 10.0 + i, 1500.0 - 2.0 * i, double(i)});
    EXPECT_EQ(c2.direction(v, q), +1);  // slope 2 > γ: armed
  }
  v.direction = -1;  // e.g. LB reached while armed
  q.push_back({4.0, 12.5, 1494.0, 4.0});
  EXPECT_EQ(c2.direction(v, q), -1);
  EXPECT_TRUE(std::isnan(c2.last_gradient()));  // one sample of the new leg
  q.push_back({5.0, 12.0, 1494.0, 5.0});
  EXPECT_EQ(c2.direction(v, q), -1);  // slope 0 <= γ, but the flag was reset at the forced turn
  EXPECT_NEAR(c2.last_gradient(), 0.0, 1e-12);
  EXPECT_THROW(YoyoController(1, 0.5), std::invalid_argument);
  EXPECT_THROW(YoyoController(5, -1), std::invalid_argument);
  EXPECT_THROW(YoyoController(5, std::nan("")), std::invalid_argument);
}

// The seabed clearance binds where LB is below seabed - clearance.
TEST(Vehicle, SeabedClearanceAndBoundsAlwaysHold) {
  Instance inst = steep();
  inst.auv.depth_max_m = 110;  // below seabed - clearance everywhere (seabed 90..115 m)
  const oa::OaModel M(inst);
  const TruthSet T(M);
  YoyoController ctl(20, kInf);
  const Track tr = fly(inst, ctl, T, 1);
  expect_flyable(inst, tr);
  int seabed = 0;
  for (std::size_t k = 0; k < tr.vertices.size(); ++k)
    if (tr.kinds[k] == VertexKind::Seabed) {
      ++seabed;
      EXPECT_NEAR(tr.vertices[k].y(), lower(inst, tr.vertices[k].x()), 1e-6);
    }
  EXPECT_GE(seabed, 2);
  // The adaptive controller in a real truth obeys the same envelope.
  YoyoController adaptive(10, 0.2);
  expect_flyable(inst, fly(inst, adaptive, T, 1));
}

TEST(Vehicle, DeterministicAndCommonRandomNumbers) {
  const Instance inst = test::bundled("mb06-b5.json");
  const oa::OaModel M(inst);
  const TruthSet T(M);
  YoyoController a(20, 0.5), b(20, 0.5);
  const Track ta = fly(inst, a, T, 3), tb = fly(inst, b, T, 3);
  ASSERT_EQ(ta.samples.size(), tb.samples.size());
  for (std::size_t i = 0; i < ta.samples.size(); ++i) EXPECT_EQ(ta.samples[i].c_m_s, tb.samples[i].c_m_s);
  // Another γ shares the truth and the noise wherever the positions coincide (before the first turn).
  YoyoController c(20, kInf);
  const Track tc = fly(inst, c, T, 3);
  std::size_t same = 0;
  for (std::size_t i = 0; i < std::min(ta.samples.size(), tc.samples.size()); ++i) {
    if (ta.samples[i].r_m != tc.samples[i].r_m || ta.samples[i].z_m != tc.samples[i].z_m) break;
    EXPECT_EQ(ta.samples[i].c_m_s, tc.samples[i].c_m_s);
    ++same;
  }
  EXPECT_GT(same, 10u);
  expect_flyable(inst, ta);
  // Partial range.
  YoyoController d(20, 0.5);
  FlyOptions o;
  o.r_end_m = 2500;
  const Track td = fly(inst, d, T, 3, o);
  EXPECT_NEAR(td.vertices.back().x(), 2500, 1e-9);
  EXPECT_LE(td.samples.back().r_m, 2500 + 1e-9);
  o.r_end_m = -1;
  EXPECT_THROW(fly(inst, d, T, 3, o), std::invalid_argument);
}

}  // namespace
}  // namespace areabench::sim
