#include "areabench/io/netcdf.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <limits>
#include <stdexcept>

#include "areabench/errors.hpp"
#include "areabench/format.hpp"
#include "areabench/plugin.hpp"

namespace areabench::io {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

std::pair<std::string, std::string> split_file_var(const std::string& spec, const std::string& def) {
  const auto pos = spec.rfind(':');
  if (pos == std::string::npos || pos == 0 || spec.find('/', pos) != std::string::npos) return {spec, def};
  return {spec.substr(0, pos), spec.substr(pos + 1)};
}

// The reader is in the NetCDF plugin (io/plugins/netcdf.cpp), loaded by the first call.
GriddedField read_gridded(const std::string& file, const std::string& variable, bool need_depth, std::optional<int> member,
                          std::optional<LatBand> band) {
#if !AREABENCH_WITH_NETCDF
  (void)variable, (void)need_depth, (void)member, (void)band;
  throw std::runtime_error("cannot read " + file +
                           ": this areabench was built without its NetCDF reader (AREABENCH_WITH_NETCDF=OFF; rebuild "
                           "with libnetcdf-dev installed and the option ON)");
#endif
  static auto* const read = plugin_function<decltype(read_gridded)>("netcdf", "read_gridded", "NetCDF import");
  return read(file, variable, need_depth, member, band);
}

bool GriddedField::contains(LatLon p) const {
  if (p.lat_deg < lat.front() || p.lat_deg > lat.back()) return false;
  const double x = wrap_longitude(p.lon_deg, lon.front());
  return periodic_lon || x <= lon.back();
}

std::vector<double> GriddedField::column(int m, LatLon p) const {
  if (!contains(p))
    throw InputError(file, variable,
                     "points inside the grid (latitude " + num(lat.front(), 6) + ".." + num(lat.back(), 6) + ", longitude " +
                         num(lon.front(), 6) + ".." + num(lon.back(), 6) + "), got (" + num(p.lat_deg, 6) + ", " + num(p.lon_deg, 6) +
                         ")");
  auto bracket = [](const std::vector<double>& a, double x, int& i0, double& t) {
    if (a.size() == 1) {
      i0 = 0, t = 0;
      return;
    }
    auto it = std::upper_bound(a.begin(), a.end(), x);
    i0 = std::clamp(static_cast<int>(it - a.begin()) - 1, 0, static_cast<int>(a.size()) - 2);
    t = std::clamp((x - a[i0]) / (a[i0 + 1] - a[i0]), 0.0, 1.0);
  };
  int j0, i0, i1;
  double ty, tx;
  bracket(lat, p.lat_deg, j0, ty);
  const double x = wrap_longitude(p.lon_deg, lon.front());
  if (x > lon.back()) {  // across the seam of a periodic grid
    i0 = static_cast<int>(lon.size()) - 1, i1 = 0;
    tx = (x - lon.back()) / (lon.front() + 360 - lon.back());
  } else {
    bracket(lon, x, i0, tx);
    i1 = lon.size() > 1 ? i0 + 1 : i0;
  }
  const int j1 = lat.size() > 1 ? j0 + 1 : j0;
  const double w[4] = {(1 - tx) * (1 - ty), tx * (1 - ty), (1 - tx) * ty, tx * ty};
  std::vector<double> col(nz());
  for (int k = 0; k < nz(); ++k) {
    const double c[4] = {at(m, k, j0, i0), at(m, k, j0, i1), at(m, k, j1, i0), at(m, k, j1, i1)};
    double s = 0, ws = 0;
    for (int q = 0; q < 4; ++q)
      if (std::isfinite(c[q]) && w[q] > 0) s += w[q] * c[q], ws += w[q];
    // A point exactly on a valid node has weight 1 there even if its neighbours are masked.
    col[k] = ws > 1e-9 ? s / ws : kNaN;
  }
  return col;
}

}  // namespace areabench::io
