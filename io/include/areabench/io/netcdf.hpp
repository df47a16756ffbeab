#pragma once
// Gridded ocean fields from NetCDF files, read through the NetCDF C library in the NetCDF plugin
// (io/plugins/netcdf.cpp) that the first read_gridded() loads; a missing plugin is a PluginError.
// Axes are found by CF conventions: longitude (units degrees_east, axis X or standard_name
// longitude), latitude (degrees_north, Y), vertical (axis Z, a 'positive'
// attribute or standard_name depth/height; units of length; positive "up" = height, turned into
// depth), and at most one other dimension (time, axis T, or an ensemble), whose index can be
// selected. _FillValue, missing_value, valid_min/valid_max/valid_range and the NetCDF default fill
// are masked (NaN: land, below the seabed); scale_factor/add_offset are applied.
// Every error is an InputError(file, variable, expectation).
#include <optional>
#include <string>
#include <vector>

#include "areabench/io/geo.hpp"

namespace areabench::io {

struct GriddedField {
  std::string file, variable, units, long_name;
  // Increasing axes. Longitudes wrapped into [lon.front(), lon.front() + 360).
  std::vector<double> lon, lat;
  std::vector<double> depth_m;  // positive down, increasing; empty for a 2-D (surface) field
  bool periodic_lon = false;    // the longitudes close the globe (interpolation across the seam)
  int members = 1;              // time/ensemble members kept (1 when none or one index selected)
  std::string member_dim;       // that dimension's name ("" if none)
  bool height_positive_up = false;  // 2-D fields: values are heights (relief), not depths
  // Values [member][depth][lat][lon] (depth extent 1 for 2-D fields); NaN where masked.
  std::vector<double> v;

  int nz() const { return depth_m.empty() ? 1 : static_cast<int>(depth_m.size()); }
  double at(int m, int k, int j, int i) const {
    return v[((static_cast<size_t>(m) * nz() + k) * lat.size() + j) * lon.size() + i];
  }
  bool contains(LatLon p) const;
  // Bilinear in (lon, lat) at every level for member m; masked corners are left out and the
  // weights renormalised (NaN when no corner is valid). Throws InputError outside the grid.
  std::vector<double> column(int m, LatLon p) const;
};

// Latitudes a reader needs (degrees, lo <= hi): only the rows bracketing them are read.
struct LatBand {
  double lo = -90, hi = 90;
};

// Reads `variable` of `file`. need_depth: the field must have a vertical axis (else it must not).
// member: index of the time/ensemble dimension to keep (all members when empty). band: only the
// latitude rows bracketing it (all when empty; a section of a global 5' relief reads a few rows).
GriddedField read_gridded(const std::string& file, const std::string& variable, bool need_depth,
                          std::optional<int> member, std::optional<LatBand> band = std::nullopt);

// "FILE[:VAR]" -> (file, var); var = default_var when absent.
std::pair<std::string, std::string> split_file_var(const std::string& spec, const std::string& default_var);

}  // namespace areabench::io
