// The NetCDF plugin areabench_plugin_netcdf.so: io::read_gridded through the NetCDF C library
// (netcdf.h stays here), loaded by the first read (io/src/netcdf.cpp), so that no other command
// loads libnetcdf and what it needs (HDF5, curl, TLS). See core/include/areabench/plugin.hpp.
#include <netcdf.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iterator>
#include <limits>
#include <numeric>

#include "areabench/errors.hpp"
#include "areabench/format.hpp"
#include "areabench/limits.hpp"
#include "areabench/io/netcdf.hpp"
#include "areabench/plugin.hpp"
#include "areabench/version.hpp"

namespace areabench::io {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

class NcFile {
 public:
  NcFile(const std::string& path, const std::string& var) : path_(path), var_(var) {
    if (!std::filesystem::exists(path)) throw InputError(path, var, "an existing NetCDF file (no such file)");
    const int st = nc_open(path.c_str(), NC_NOWRITE, &id_);
    if (st != NC_NOERR) throw InputError(path, var, std::string("a NetCDF file (") + nc_strerror(st) + ")");
  }
  ~NcFile() { nc_close(id_); }
  NcFile(const NcFile&) = delete;
  NcFile& operator=(const NcFile&) = delete;
  int id() const { return id_; }
  [[noreturn]] void fail(const std::string& expected) const { throw InputError(path_, var_, expected); }
  void check(int st, const std::string& what) const {
    if (st != NC_NOERR) fail(what + " (" + nc_strerror(st) + ")");
  }
  std::optional<std::string> text_att(int varid, const char* name) const {
    nc_type t;
    size_t len;
    if (nc_inq_att(id_, varid, name, &t, &len) != NC_NOERR || t != NC_CHAR) return std::nullopt;
    std::string s(len, '\0');
    check(nc_get_att_text(id_, varid, name, s.data()), std::string("a readable attribute ") + name);
    while (!s.empty() && (s.back() == '\0' || s.back() == ' ')) s.pop_back();
    return s;
  }
  std::vector<double> num_att(int varid, const char* name) const {
    nc_type t;
    size_t len;
    if (nc_inq_att(id_, varid, name, &t, &len) != NC_NOERR || t == NC_CHAR || t == NC_STRING || len == 0) return {};
    std::vector<double> v(len);
    check(nc_get_att_double(id_, varid, name, v.data()), std::string("a readable attribute ") + name);
    return v;
  }
  std::vector<std::string> variables() const {
    int n = 0;
    nc_inq_nvars(id_, &n);
    std::vector<std::string> out;
    char name[NC_MAX_NAME + 1];
    for (int i = 0; i < n; ++i)
      if (nc_inq_varname(id_, i, name) == NC_NOERR) out.emplace_back(name);
    return out;
  }

 private:
  std::string path_, var_;
  int id_ = -1;
};

enum class Role { X, Y, Z, Other };

struct Dim {
  std::string name;
  size_t len = 0;
  Role role = Role::Other;
  std::vector<double> coord;  // coordinate values (index when there is no coordinate variable)
  bool up = false;            // vertical axis positive up
  double scale = 1;           // vertical units to metres
};

bool is_east(const std::string& u) {
  const std::string s = lower(u);
  return s == "degrees_east" || s == "degree_east" || s == "degree_e" || s == "degrees_e" || s == "degreee" || s == "degreese";
}
bool is_north(const std::string& u) {
  const std::string s = lower(u);
  return s == "degrees_north" || s == "degree_north" || s == "degree_n" || s == "degrees_n" || s == "degreen" || s == "degreesn";
}
double length_scale(const std::string& u) {
  const std::string s = lower(u);
  if (s == "m" || s == "meter" || s == "meters" || s == "metre" || s == "metres") return 1;
  if (s == "km" || s == "kilometer" || s == "kilometers" || s == "kilometre" || s == "kilometres") return 1000;
  return 0;
}

Dim classify(const NcFile& f, int dimid) {
  Dim d;
  char name[NC_MAX_NAME + 1];
  f.check(nc_inq_dim(f.id(), dimid, name, &d.len), "a readable dimension");
  d.name = name;
  // A declared length is only a number in the header: bound it before allocating its coordinates.
  if (d.len > 400'000'000) f.fail("a dimension of at most 4e8 points, '" + d.name + "' declares " + std::to_string(d.len));
  int cv = -1;
  d.coord.resize(d.len);
  std::iota(d.coord.begin(), d.coord.end(), 0.0);
  if (nc_inq_varid(f.id(), name, &cv) != NC_NOERR) return d;  // no coordinate variable: an index axis
  int nd = 0;
  nc_inq_varndims(f.id(), cv, &nd);
  if (nd != 1) return d;
  f.check(nc_get_var_double(f.id(), cv, d.coord.data()), "readable coordinates of dimension " + d.name);
  const std::string units = f.text_att(cv, "units").value_or("");
  const std::string axis = lower(f.text_att(cv, "axis").value_or(""));
  const std::string sn = lower(f.text_att(cv, "standard_name").value_or(""));
  const auto positive = f.text_att(cv, "positive");
  if (is_east(units) || axis == "x" || sn == "longitude") {
    d.role = Role::X;
  } else if (is_north(units) || axis == "y" || sn == "latitude") {
    d.role = Role::Y;
  } else if (axis == "z" || positive || sn == "depth" || sn == "height" || sn == "altitude") {
    d.role = Role::Z;
    d.scale = length_scale(units);
    if (d.scale == 0)
      f.fail("a vertical axis '" + d.name + "' in units of length (m), got units '" + units +
             "' (pressure or model-level axes are not supported)");
    if (positive) {
      const std::string p = lower(*positive);
      if (p != "down" && p != "up") f.fail("attribute positive = \"down\" or \"up\" on axis '" + d.name + "', got '" + *positive + "'");
      d.up = p == "up";
    } else if (sn == "height" || sn == "altitude") {
      d.up = true;
    } else if (sn != "depth") {
      f.fail("a 'positive' attribute (\"down\" for depth, \"up\" for height) on the vertical axis '" + d.name + "'");
    }
  }
  return d;
}

GriddedField read_gridded_netcdf(const std::string& file, const std::string& variable, bool need_depth,
                                 std::optional<int> member, std::optional<LatBand> band) {
  NcFile f(file, variable);
  int vid = -1;
  if (nc_inq_varid(f.id(), variable.c_str(), &vid) != NC_NOERR) {
    std::string list;
    for (const auto& n : f.variables()) list += (list.empty() ? "" : ", ") + n;
    f.fail("a variable named '" + variable + "' (the file has: " + list + ")");
  }
  nc_type type;
  int nd = 0;
  f.check(nc_inq_vartype(f.id(), vid, &type), "a readable variable");
  if (type == NC_CHAR || type == NC_STRING) f.fail("a numeric variable");
  f.check(nc_inq_varndims(f.id(), vid, &nd), "a readable variable");
  std::vector<int> dimids(nd);
  f.check(nc_inq_vardimid(f.id(), vid, dimids.data()), "readable dimensions");
  std::vector<Dim> dims;
  int ix = -1, iy = -1, iz = -1, im = -1;
  for (int k = 0; k < nd; ++k) {
    dims.push_back(classify(f, dimids[k]));
    const Role r = dims.back().role;
    int& slot = r == Role::X ? ix : r == Role::Y ? iy : r == Role::Z ? iz : im;
    if (slot >= 0) {
      if (r == Role::Other)
        f.fail("at most one dimension besides longitude, latitude and depth (a time or ensemble), got '" + dims[slot].name +
               "' and '" + dims.back().name + "'");
      f.fail("one dimension per axis, got two for the same axis: '" + dims[slot].name + "' and '" + dims.back().name + "'");
    }
    slot = k;
  }
  if (ix < 0) f.fail("a longitude dimension (coordinate variable with units \"degrees_east\" or axis \"X\")");
  if (iy < 0) f.fail("a latitude dimension (coordinate variable with units \"degrees_north\" or axis \"Y\")");
  if (need_depth && iz < 0)
    f.fail("a depth axis (a vertical coordinate with units of length and positive = \"down\"/\"up\" or axis \"Z\")");
  if (!need_depth && iz >= 0 && dims[iz].len > 1) f.fail("a 2-D field (no vertical axis), got vertical axis '" + dims[iz].name + "'");

  GriddedField g;
  g.file = file;
  g.variable = variable;
  g.units = f.text_att(vid, "units").value_or("");
  g.long_name = f.text_att(vid, "long_name").value_or("");
  const std::string sn = lower(f.text_att(vid, "standard_name").value_or(""));
  const std::string pos = lower(f.text_att(vid, "positive").value_or(""));
  g.height_positive_up = !(pos == "down" || sn.find("depth") != std::string::npos || lower(g.long_name).find("depth") != std::string::npos);

  auto monotonic = [&](const Dim& d, const std::vector<double>& c, bool circular, const char* what) {
    for (size_t k = 0; k < c.size(); ++k)
      if (!std::isfinite(c[k])) f.fail("finite " + std::string(what) + " on '" + d.name + "', got " + num(c[k], 6) + " at index " + std::to_string(k));
    if (c.size() < 2) return true;
    auto step = [&](size_t k) {
      double s = c[k] - c[k - 1];
      if (circular) s = std::remainder(s, 360.0);  // in [-180, 180]
      return s;
    };
    const bool up = step(1) > 0;
    double span = 0;
    for (size_t k = 1; k < c.size(); ++k) {
      const double s = step(k);
      span += std::abs(s);
      if (!(up ? s > 0 : s < 0))
        f.fail(std::string(what) + " on '" + d.name + "' strictly " + (up ? "increasing" : "decreasing") + " (monotonic" +
               (circular ? ", wrapping at most once around the globe" : "") + "), got " + num(c[k], 6) + " after " + num(c[k - 1], 6) +
               " at index " + std::to_string(k));
    }
    if (circular && span >= 360) f.fail(std::string(what) + " on '" + d.name + "' covering less than 360 degrees, got " + num(span, 6));
    return up;
  };
  // Only the latitude rows bracketing the band (coordinates checked monotonic first).
  std::vector<size_t> start(nd, 0), count(nd);
  {
    Dim& y = dims[iy];
    const bool up = monotonic(y, y.coord, false, "latitudes");
    if (band && y.len > 2) {
      const auto& c = y.coord;
      const size_t n = c.size();
      size_t a = 0, b = n - 1;
      for (size_t k = 0; k < n; ++k) {
        if (up ? c[k] <= band->lo : c[k] >= band->hi) a = k;
        if ((up ? c[k] >= band->hi : c[k] <= band->lo) && b == n - 1) b = k;
      }
      if (b < a) std::swap(a, b);
      start[iy] = a;
      y.coord = std::vector<double>(c.begin() + static_cast<long>(a), c.begin() + static_cast<long>(b) + 1);
      y.len = y.coord.size();
    }
  }
  for (int k = 0; k < nd; ++k) count[k] = dims[k].len;

  // Raw values, masking as CF: compared before unpacking.
  double total_d = 1;  // in double: the product of declared lengths cannot overflow
  for (const auto& d : dims) total_d *= static_cast<double>(d.len);
  if (total_d == 0) f.fail("a non-empty variable");
  if (total_d > 4e8) f.fail("a variable of at most 4e8 values, '" + variable + "' declares about " + num(total_d, 3));
  const size_t total = static_cast<size_t>(total_d);
  // The raw values and their reordered copy, before either is allocated.
  if (const std::string m = over_memory("reading " + variable + " (" + std::to_string(total) + " values, twice)", 16.0 * total); !m.empty())
    f.fail(m);
  std::vector<double> raw(total);
  f.check(nc_get_vara_double(f.id(), vid, start.data(), count.data(), raw.data()), "readable values");
  std::vector<double> fills = f.num_att(vid, "_FillValue");
  if (fills.empty()) {
    if (type == NC_FLOAT) fills.push_back(static_cast<double>(NC_FILL_FLOAT));
    if (type == NC_DOUBLE) fills.push_back(NC_FILL_DOUBLE);
  }
  for (double m : f.num_att(vid, "missing_value")) fills.push_back(m);
  double vmin = -std::numeric_limits<double>::infinity(), vmax = std::numeric_limits<double>::infinity();
  if (auto r = f.num_att(vid, "valid_range"); r.size() == 2) vmin = r[0], vmax = r[1];
  if (auto r = f.num_att(vid, "valid_min"); r.size() == 1) vmin = r[0];
  if (auto r = f.num_att(vid, "valid_max"); r.size() == 1) vmax = r[0];
  const auto sf = f.num_att(vid, "scale_factor"), ao = f.num_att(vid, "add_offset");
  const double scale = sf.size() == 1 ? sf[0] : 1.0, offset = ao.size() == 1 ? ao[0] : 0.0;
  for (double& x : raw) {
    bool masked = !std::isfinite(x) || x < vmin || x > vmax;
    for (double fv : fills) masked = masked || x == fv;
    x = masked ? kNaN : x * scale + offset;
  }

  // Axes: strictly monotonic, increasing or decreasing (a longitude axis may wrap once around the
  // globe, e.g. 170, 175, -180, -175); stored increasing, longitudes from lon0 upwards.
  auto order = [](size_t n, bool up) {
    std::vector<size_t> p(n);
    std::iota(p.begin(), p.end(), 0);
    if (!up) std::reverse(p.begin(), p.end());
    return p;
  };
  const std::vector<double>& lon_raw = dims[ix].coord;
  const auto px = order(lon_raw.size(), monotonic(dims[ix], lon_raw, true, "longitudes"));
  for (double y : dims[iy].coord)
    if (!(y >= -90 && y <= 90)) f.fail("latitudes in [-90, 90] on '" + dims[iy].name + "', got " + num(y, 6));
  const auto py = order(dims[iy].coord.size(), monotonic(dims[iy], dims[iy].coord, false, "latitudes"));
  std::vector<double> z = iz >= 0 ? dims[iz].coord : std::vector<double>{0.0};
  if (iz >= 0)
    for (double& x : z) x = (dims[iz].up ? -x : x) * dims[iz].scale;
  const auto pz = order(z.size(), iz >= 0 ? monotonic(dims[iz], z, false, "depths") : true);
  // Unwrapped longitudes from the westernmost one (as the file writes it): increasing, < 360 degrees apart.
  for (size_t k : px) {
    double x = g.lon.empty() ? lon_raw[k] : g.lon.back() + std::remainder(lon_raw[k] - g.lon.back(), 360.0);
    if (!g.lon.empty() && x <= g.lon.back()) x += 360;
    g.lon.push_back(x);
  }
  for (size_t k : py) g.lat.push_back(dims[iy].coord[k]);
  if (need_depth)
    for (size_t k : pz) g.depth_m.push_back(z[k]);
  if (g.lon.size() >= 2) {
    const double step = (g.lon.back() - g.lon.front()) / (g.lon.size() - 1);
    g.periodic_lon = g.lon.back() + step >= g.lon.front() + 360 - 1e-6 * step;
  }

  // Members.
  const int nm = im >= 0 ? static_cast<int>(dims[im].len) : 1;
  std::vector<int> keep;
  if (member) {
    if (*member < 0 || *member >= nm)
      f.fail("a time/ensemble index in [0, " + std::to_string(nm) + ")" +
             (im >= 0 ? " of dimension '" + dims[im].name + "'" : " (the variable has no time or ensemble dimension)") +
             ", got " + std::to_string(*member));
    keep.push_back(*member);
  } else {
    for (int m = 0; m < nm; ++m) keep.push_back(m);
  }
  g.members = static_cast<int>(keep.size());
  if (im >= 0) g.member_dim = dims[im].name;

  // Strides of the raw (C order) array, then reorder into [member][depth][lat][lon].
  std::vector<size_t> stride(nd, 1);
  for (int k = nd - 2; k >= 0; --k) stride[k] = stride[k + 1] * dims[k + 1].len;
  auto st = [&](int k) { return k >= 0 ? stride[k] : 0; };
  const int NZ = g.nz();
  g.v.resize(static_cast<size_t>(g.members) * NZ * g.lat.size() * g.lon.size());
  size_t out = 0;
  for (int m : keep)
    for (int k = 0; k < NZ; ++k)
      for (size_t j = 0; j < g.lat.size(); ++j)
        for (size_t i = 0; i < g.lon.size(); ++i)
          g.v[out++] = raw[m * st(im) + (iz >= 0 ? pz[k] : 0) * st(iz) + py[j] * st(iy) + px[i] * st(ix)];
  return g;
}

}  // namespace
}  // namespace areabench::io

AREABENCH_PLUGIN_EXPORT const areabench::Plugin* areabench_plugin() {
  using namespace areabench;
  static const PluginFunction functions[] = {plugin_function_entry("read_gridded", &io::read_gridded_netcdf)};
  static const Plugin plugin{kPluginAbi, kVersion, "NetCDF", nullptr, 0, functions, std::size(functions), nullptr};
  return &plugin;
}
