#include "areabench/grid.hpp"

#include <algorithm>
#include <cmath>

#include "areabench/errors.hpp"

namespace areabench {

InputError::InputError(std::string file, std::string field, std::string expected)
    : std::runtime_error(file + ": field '" + field + "': " + expected),
      file_(std::move(file)),
      field_(std::move(field)),
      expected_(std::move(expected)) {}

std::pair<int, double> Axis::locate(double v) const {
  const int n = size();
  if (n < 2) return {0, 0.0};
  auto it = std::upper_bound(x.begin(), x.end(), v);
  int i = static_cast<int>(it - x.begin()) - 1;
  i = std::clamp(i, 0, n - 2);
  double t = (v - x[i]) / (x[i + 1] - x[i]);
  return {i, std::clamp(t, 0.0, 1.0)};
}

int Axis::nearest(double v) const {
  auto [i, t] = locate(v);
  if (size() < 2) return 0;
  return t < 0.5 ? i : i + 1;
}

double Field2D::at(double rr, double zz) const {
  if (r.size() == 1 && z.size() == 1) return v(0, 0);
  auto [i, t] = r.locate(rr);
  auto [j, u] = z.locate(zz);
  const int i1 = r.size() > 1 ? i + 1 : i, j1 = z.size() > 1 ? j + 1 : j;
  return (1 - t) * ((1 - u) * v(i, j) + u * v(i, j1)) + t * ((1 - u) * v(i1, j) + u * v(i1, j1));
}

double Curve::at(double xv) const {
  if (pts.empty()) return 0.0;
  if (xv <= pts.front().first) return pts.front().second;
  if (xv >= pts.back().first) return pts.back().second;
  auto it =
      std::upper_bound(pts.begin(), pts.end(), xv, [](double a, const std::pair<double, double>& p) { return a < p.first; });
  const auto& b = *it;
  const auto& a = *(it - 1);
  const double t = (xv - a.first) / (b.first - a.first);
  return a.second + t * (b.second - a.second);
}

}  // namespace areabench
