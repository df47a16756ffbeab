#include "areabench/sim/track.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "areabench/sim/truth.hpp"

namespace areabench::sim {

const char* to_string(VertexKind k) {
  switch (k) {
    case VertexKind::Start: return "start";
    case VertexKind::Waypoint: return "waypoint";
    case VertexKind::Adaptive: return "adaptive";
    case VertexKind::UpperBound: return "upper_bound";
    case VertexKind::LowerBound: return "lower_bound";
    case VertexKind::Seabed: return "seabed";
    case VertexKind::End: return "end";
  }
  return "?";
}

int Track::turns() const {
  int n = 0;
  for (VertexKind k : kinds)
    if (k == VertexKind::Adaptive || k == VertexKind::UpperBound || k == VertexKind::LowerBound ||
        k == VertexKind::Seabed)
      ++n;
  return n;
}

Track path_track(const Instance& inst, const std::vector<double>& depths_m) {
  Track tr;
  const int N = static_cast<int>(depths_m.size()) - 1;
  if (N < 0) return tr;
  const double dr = inst.graph.stage_spacing_m, h = inst.auv.sample_spacing_m(), v = inst.auv.speed_m_s;
  // Positions from oa::sample_path itself (the identity the objectives rely on); times from the
  // same per-segment clock: sample i of segment k is at arc length (Σ_{j<k} L_j) + i·h.
  const std::vector<Eigen::Vector2d> pos = oa::sample_path(inst, depths_m);
  tr.samples.reserve(pos.size());
  double s0 = 0;
  std::size_t next = 0;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int k = 0; k < N; ++k) {
    const double L = std::hypot(dr, depths_m[k + 1] - depths_m[k]);
    const int n = static_cast<int>(std::ceil(L / h - 1e-12));
    for (int i = 0; i < n; ++i, ++next) tr.samples.push_back({pos[next].x(), pos[next].y(), nan, (s0 + i * h) / v});
    s0 += L;
  }
  tr.samples.push_back({pos[next].x(), pos[next].y(), nan, s0 / v});
  if (next + 1 != pos.size()) throw std::logic_error("path_track: sample count differs from oa::sample_path");
  for (int k = 0; k <= N; ++k) {
    tr.vertices.emplace_back(k * dr, depths_m[k]);
    tr.kinds.push_back(k == 0 ? VertexKind::Start : k == N ? VertexKind::End : VertexKind::Waypoint);
  }
  return tr;
}

void measure(Track& track, const TruthField& truth, const TruthSet& noise, int t) {
  for (TrackSample& s : track.samples) s.c_m_s = truth.c(s.r_m, s.z_m) + noise.noise_at(t, s.r_m, s.z_m);
}

void measure(Track& track, const TruthSet& truths, int t) { measure(track, *truths.shared_truth(t), truths, t); }

oa::DataSet project_track(const oa::OaGrid& g, const Track& track) {
  // First-hit order with merged counts, as oa::project_segment's accumulator.
  oa::DataSet out;
  std::unordered_map<int, int> where;
  for (const TrackSample& s : track.samples) {
    const int node = g.nearest(s.r_m, s.z_m);
    if (!out.empty() && out.back().node == node) {
      out.back().count += 1;
      continue;
    }
    const auto it = where.find(node);
    if (it != where.end()) {
      out[it->second].count += 1;
      continue;
    }
    where.emplace(node, static_cast<int>(out.size()));
    out.push_back({node, 1.0});
  }
  return out;
}

Eigen::VectorXd datum_values(const oa::OaGrid& g, const Track& track, const oa::DataSet& d) {
  const int m = static_cast<int>(d.size());
  std::unordered_map<int, int> where;
  for (int a = 0; a < m; ++a) where.emplace(d[a].node, a);
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(m), cnt = Eigen::VectorXd::Zero(m);
  for (const TrackSample& s : track.samples) {
    if (!std::isfinite(s.c_m_s))
      throw std::invalid_argument("datum_values: the sample at r = " + std::to_string(s.r_m) + " m, z = " +
                                  std::to_string(s.z_m) + " m is not measured (call sim::measure first)");
    const auto it = where.find(g.nearest(s.r_m, s.z_m));
    if (it == where.end())
      throw std::invalid_argument("datum_values: the sample at r = " + std::to_string(s.r_m) + " m, z = " +
                                  std::to_string(s.z_m) + " m maps to no datum of the data set");
    sum[it->second] += s.c_m_s;
    cnt[it->second] += 1;
  }
  for (int a = 0; a < m; ++a)
    if (cnt[a] == 0) throw std::invalid_argument("datum_values: datum " + std::to_string(a) + " has no sample of the track");
  return sum.cwiseQuotient(cnt);
}

}  // namespace areabench::sim
