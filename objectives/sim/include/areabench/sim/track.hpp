#pragma once
// Tracks (issue 9): what a vehicle flies and measures. A polyline of vertices at arbitrary ranges
// and its CTD samples (r, z, measured c, time). A graph path is one kind of track (path_track);
// the vehicle simulator (vehicle.hpp) produces the others. The objectives score a track through
// its OA data set: project_track() maps every sample to its nearest OA node and merges counts,
// exactly as oa::project_path does for a path (Eq. 5.6, 5.13), so
//   SvpVarianceObjective::reduction(project_track(g, path_track(inst, z))) == reduction(z)
// bit for bit (same sample positions, same order, same arithmetic).
#include <Eigen/Core>
#include <vector>

#include "areabench/instance.hpp"
#include "areabench/oa/oa.hpp"

namespace areabench::sim {

class TruthSet;
class TruthField;

struct TrackSample {
  double r_m = 0, z_m = 0;
  double c_m_s = 0;  // measured sound speed (truth + noise), m/s; NaN until measured
  double t_s = 0;    // time since the start of the run, s
};

// Why the vehicle has a vertex there (one entry per vertex).
enum class VertexKind { Start, Waypoint, Adaptive, UpperBound, LowerBound, Seabed, End };
const char* to_string(VertexKind k);

struct Track {
  std::vector<Eigen::Vector2d> vertices;  // polyline (r, z), metres, r non-decreasing
  std::vector<VertexKind> kinds;          // same length as vertices
  std::vector<TrackSample> samples;       // in time order
  int turns() const;                      // vertices of kind Adaptive, UpperBound, LowerBound or Seabed
};

// Graph path z0..zN at ranges k·Δr: vertices = waypoints, samples at EXACTLY the positions of
// oa::sample_path (sample clock restarted per segment, plus the final waypoint); t_s = arc length
// travelled / v; c = NaN.
Track path_track(const Instance& inst, const std::vector<double>& depths_m);

// c of every sample = truth at its exact position (bilinear) + truths.noise_at(t, r, z).
void measure(Track& track, const TruthSet& truths, int t);
void measure(Track& track, const TruthField& truth, const TruthSet& noise, int t);

// The OA data set of a track: nearest OA node per sample, counts merged, first-hit order.
oa::DataSet project_track(const oa::OaGrid& g, const Track& track);
// Mean measured c per datum of d (m/s): the d' of Eq. 5.6 plus the node's c̄. Throws
// std::invalid_argument if a sample maps to no datum of d or a sample is unmeasured (NaN).
Eigen::VectorXd datum_values(const oa::OaGrid& g, const Track& track, const oa::DataSet& d);

}  // namespace areabench::sim
