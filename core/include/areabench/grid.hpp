#pragma once
// Small geometric value types: 1-D axes, rectangular 2-D fields with bilinear interpolation,
// piecewise-linear curves (bathymetry, profiles). Ranges r and depths z in metres, z positive down.
#include <Eigen/Core>
#include <utility>
#include <vector>

namespace areabench {

// Strictly increasing coordinates.
struct Axis {
  std::vector<double> x;
  int size() const { return static_cast<int>(x.size()); }
  // Index i with x[i] <= v < x[i+1], clamped to [0, size-2]; t in [0,1] is the fraction (clamped).
  std::pair<int, double> locate(double v) const;
  // Index of the nearest coordinate.
  int nearest(double v) const;
};

// v(ir, iz) on ranges x depths; bilinear inside, constant extrapolation outside.
struct Field2D {
  Axis r, z;
  Eigen::MatrixXd v;
  double at(double rr, double zz) const;
};

// Piecewise-linear y(x) through (x, y) points, constant beyond the ends.
struct Curve {
  std::vector<std::pair<double, double>> pts;
  double at(double x) const;
  bool empty() const { return pts.empty(); }
};

}  // namespace areabench
