#include "areabench/pe/ramio.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <vector>

#include <fmt/format.h>

#include "areabench/errors.hpp"
#include "areabench/fileio.hpp"

namespace areabench::pe {
namespace {

// Well below any PE use (a 0.1 Hz march of RAM's test is finite); 1e-300 Hz failed numerically.
constexpr double kRamMinFrequencyHz = 0.1;

// A number as a person writes it (up to 10 significant digits, no trailing zeros).
std::string num(double v) { return fmt::format("{:.10g}", v); }
// Fortran list-directed records from a text stream, with line numbers for errors.
class RecordReader {
 public:
  RecordReader(std::istream& in, std::string name) : in_(in), name_(std::move(name)) {}

  std::string read_title() {
    std::string line;
    if (!std::getline(in_, line)) fail("a title line", "end of file");
    ++line_no_;
    return line;
  }

  // Reads `count` numbers starting on the next non-blank line; false at end of file when
  // allow_eof and nothing was read.
  bool read(std::size_t count, const std::string& what, std::vector<double>& out, bool allow_eof = false) {
    out.clear();
    std::string line;
    while (out.size() < count) {
      if (!std::getline(in_, line)) {
        if (allow_eof && out.empty()) return false;
        fail(std::to_string(count) + " numbers (" + what + ")", "end of file");
      }
      ++line_no_;
      std::istringstream ls(tokens_of(line));
      std::string tok;
      while (out.size() < count && ls >> tok) {
        double v;
        if (!parse_number(tok, v)) fail(std::to_string(count) + " numbers (" + what + ")", tok);
        out.push_back(v);
      }
    }
    last_line_ = line_no_;
    return true;
  }

  int integer(double v, const std::string& what) const {
    if (!(std::abs(v) < 2e9) || v != std::floor(v)) fail("an integer for " + what, num(v));
    return static_cast<int>(v);
  }

  [[noreturn]] void fail(const std::string& expected, const std::string& found) const {
    throw RamFormatError(name_ + ":" + std::to_string(line_no_) + ": expected " + expected + ", found '" + found + "'");
  }
  [[noreturn]] void fail_value(const std::string& message) const {
    throw RamFormatError(name_ + ":" + std::to_string(last_line_) + ": " + message);
  }
  const std::string& name() const { return name_; }

 private:
  static std::string tokens_of(const std::string& line) {
    std::string s = line;
    for (char& ch : s)
      if (ch == ',' || ch == '\t' || ch == '\r') ch = ' ';
    return s;
  }
  static bool parse_number(std::string tok, double& v) {
    for (char& ch : tok)
      if (ch == 'd' || ch == 'D') ch = 'e';
    if (tok.empty()) return false;
    errno = 0;
    char* end = nullptr;
    v = std::strtod(tok.c_str(), &end);
    return end == tok.c_str() + tok.size() && errno == 0 && std::isfinite(v);
  }

  std::istream& in_;
  std::string name_;
  int line_no_ = 0, last_line_ = 0;
};

// Physical ranges of the ram.in fields (objectives/pe/README.md, "ram.in ranges"): the instance
// ranges (instances/README.md) where a field has one. Outside them a value is a typo or a unit
// error, and would overflow the march (a speed of 1e308 gives a NaN TL).
struct Bound {
  double lo, hi;
  const char* unit;
};
constexpr Bound kFrequency{kRamMinFrequencyHz, 1e5, "Hz"};
constexpr Bound kReferenceSpeed{1000, 6000, "m/s"};
constexpr Bound kRange{0, 2e7, "m"};  // half the Earth's circumference
constexpr Bound kGridDepth{0, 22000, "m"};
constexpr Bound kWaterSpeed{1300, 1800, "m/s"};
constexpr Bound kSeabedSpeed{1000, 6000, "m/s"};
constexpr Bound kSeabedDensity{1, 5, "g/cm^3"};
constexpr Bound kSeabedAttenuation{0, 50, "dB/wavelength"};

void check(const RecordReader& rr, const std::string& field, double v, const Bound& b) {
  if (!(v >= b.lo && v <= b.hi))
    rr.fail_value(field + " = " + num(v) + ": expected a value in [" + num(b.lo) + ", " + num(b.hi) + "] " + b.unit);
}

// Reads (z, value) pairs until z < 0.
DepthProfile read_profile(RecordReader& rr, const std::string& what, const Bound& value_range) {
  DepthProfile p;
  std::vector<double> v;
  for (;;) {
    rr.read(2, "z, " + what + " (terminate with -1 -1)", v);
    if (v[0] < 0.0) break;
    if (!p.empty() && !(v[0] > p.back().z_m))
      rr.fail_value(what + " profile depth " + num(v[0]) + " m: expected depths strictly increasing (previous " +
                    num(p.back().z_m) + " m)");
    check(rr, what + " profile depth z", v[0], kGridDepth);
    check(rr, what, v[1], value_range);
    p.push_back({v[0], v[1]});
  }
  if (p.empty()) rr.fail_value(what + " profile: expected at least one (z, value) line before -1 -1");
  return p;
}

void read_profile_set(RecordReader& rr, RangeProfiles& s) {
  s.water_c = read_profile(rr, "cw", kWaterSpeed);
  s.seabed_c = read_profile(rr, "cb", kSeabedSpeed);
  s.seabed_rho = read_profile(rr, "rhob", kSeabedDensity);
  s.seabed_attn = read_profile(rr, "attn", kSeabedAttenuation);
}

// The text is formatted in memory, then written by core's one writer (areabench/fileio.hpp: the
// output-path policy, atomic rename, errno in the message).
template <class Body>
void atomic_write(const std::string& path, const std::string& label, Body&& body) {
  char* data = nullptr;
  std::size_t size = 0;
  std::FILE* f = ::open_memstream(&data, &size);
  if (f == nullptr) throw std::runtime_error(path + ": cannot format the output in memory: " + std::strerror(errno));
  const bool ok = body(f);
  std::fclose(f);
  const std::string text(data != nullptr ? data : "", size);
  std::free(data);
  if (!ok) throw std::runtime_error(path + ": cannot format the output in memory");
  write_file_atomic(path, text, label);
}

}  // namespace

RamInput parse_ram_in(std::istream& in, const std::string& name) {
  RecordReader rr(in, name);
  RamInput out;
  Config& c = out.problem.config;
  Environment& e = out.problem.environment;
  std::vector<double> v;
  out.title = rr.read_title();
  rr.read(3, "freq, zs, zr", v);
  c.frequency_hz = v[0];
  c.source_depth_m = v[1];
  c.receiver_depth_m = v[2];
  check(rr, "freq", v[0], kFrequency);
  check(rr, "zs", v[1], kGridDepth);
  check(rr, "zr", v[2], kGridDepth);
  rr.read(3, "rmax, dr, ndr", v);
  c.max_range_m = v[0];
  c.dr_m = v[1];
  c.ndr = rr.integer(v[2], "ndr");
  check(rr, "rmax", v[0], kRange);
  check(rr, "dr", v[1], kRange);
  rr.read(4, "zmax, dz, ndz, zmplt", v);
  c.max_depth_m = v[0];
  c.dz_m = v[1];
  c.ndz = rr.integer(v[2], "ndz");
  c.plot_max_depth_m = v[3];
  check(rr, "zmax", v[0], kGridDepth);
  check(rr, "dz", v[1], kGridDepth);
  check(rr, "zmplt", v[3], kGridDepth);
  rr.read(4, "c0, np, ns, rs", v);
  c.c0_mps = v[0];
  c.pade_terms = rr.integer(v[1], "np");
  c.stability_constraints = rr.integer(v[2], "ns");
  c.stability_range_m = v[3];
  check(rr, "c0", v[0], kReferenceSpeed);
  check(rr, "rs", v[3], kRange);
  for (;;) {
    rr.read(2, "rb, zb (terminate with -1 -1)", v);
    if (v[0] < 0.0) break;
    if (!e.bathymetry.empty() && !(v[0] > e.bathymetry.back().range_m))
      rr.fail_value("bathymetry range " + num(v[0]) + " m: expected ranges strictly increasing");
    check(rr, "rb", v[0], kRange);
    check(rr, "zb", v[1], kGridDepth);
    e.bathymetry.push_back({v[0], v[1]});
  }
  if (e.bathymetry.empty()) rr.fail_value("bathymetry: expected at least one (rb, zb) line before -1 -1");
  e.profiles.emplace_back();
  read_profile_set(rr, e.profiles.back());
  while (rr.read(1, "rp (range of the next profile update)", v, true)) {
    if (!(v[0] > e.profiles.back().range_m))
      rr.fail_value("rp = " + num(v[0]) + " m: expected a range greater than the previous update (" +
                    num(e.profiles.back().range_m) + " m)");
    check(rr, "rp", v[0], kRange);
    RangeProfiles s;
    s.range_m = v[0];
    read_profile_set(rr, s);
    e.profiles.push_back(std::move(s));
  }
  try {
    validate(out.problem);
  } catch (const std::invalid_argument& ex) {
    throw RamFormatError(name + ": " + ex.what());
  }
  return out;
}

RamInput read_ram_in(const std::string& path) {
  std::string text;
  try {
    text = read_input_file(path, path);  // a regular file within AREABENCH_MAX_INPUT_MB
  } catch (const InputError& e) {
    throw RamFormatError(e.what());
  }
  std::istringstream f(text);
  return parse_ram_in(f, path);
}

RamRun run_ram_file(const std::string& ram_in_path, bool with_grid) {
  RamRun run;
  run.input = read_ram_in(ram_in_path);
  Solver solver(run.input.problem);
  OutputRequest req;
  req.ram_line = true;
  req.ram_grid = with_grid;
  solver.run(req, run.result);
  return run;
}

void write_tl_line(const std::string& path, const Result& r, const std::string& label) {
  // Last guard: a non-finite TL is a numerical failure, never a result (nothing is written).
  for (std::size_t k = 0; k < r.line_range_m.size(); ++k)
    if (!std::isfinite(r.line_tl_db[k]) || !std::isfinite(r.line_range_m[k]))
      throw NumericalError(path + ": tl.line TL at range " + num(r.line_range_m[k]) + " m is " + num(r.line_tl_db[k]) + " dB");
  atomic_write(path, label, [&](std::FILE* f) {
    for (std::size_t k = 0; k < r.line_range_m.size(); ++k)
      if (std::fprintf(f, "%15.6f %15.7f\n", r.line_range_m[k], r.line_tl_db[k]) < 0) return false;
    return true;
  });
}

void write_tl_grid(const std::string& path, const Result& r, const std::string& label) {
  const auto nr = static_cast<std::size_t>(r.grid_tl_db.cols());
  const auto nd = static_cast<std::size_t>(r.grid_tl_db.rows());
  for (std::size_t k = 0; k < nr; ++k)
    for (std::size_t d = 0; d < nd; ++d)
      if (const double v = r.grid_tl_db(static_cast<Eigen::Index>(d), static_cast<Eigen::Index>(k)); !std::isfinite(v))
        throw NumericalError(path + ": tl.grid TL at range " + num(r.grid_range_m[k]) + " m, depth " + num(r.grid_depth_m[d]) +
                             " m is " + num(v) + " dB");
  atomic_write(path, label, [&](std::FILE* f) {
    if (std::fprintf(f,
                     "# areabench tl.grid v1: line 2 n_ranges n_depths, line 3 depths (m), then per range: "
                     "range (m) and TL (dB re 1 m) at each depth\n%zu %zu\n",
                     nr, nd) < 0)
      return false;
    for (std::size_t d = 0; d < nd; ++d)
      if (std::fprintf(f, d + 1 < nd ? "%.6g " : "%.6g", r.grid_depth_m[d]) < 0) return false;
    std::fputc('\n', f);
    for (std::size_t k = 0; k < nr; ++k) {
      if (std::fprintf(f, "%.6f", r.grid_range_m[k]) < 0) return false;
      for (std::size_t d = 0; d < nd; ++d)
        if (std::fprintf(f, " %.4f", r.grid_tl_db(static_cast<Eigen::Index>(d), static_cast<Eigen::Index>(k))) < 0) return false;
      std::fputc('\n', f);
    }
    return true;
  });
}

}  // namespace areabench::pe
