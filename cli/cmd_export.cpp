// areabench export waypoints|ram-in: vehicle and acoustic files from an instance.
//   export waypoints INSTANCE --path z0,..,zN | --solution RESULT.json [--format moos|csv|geojson] [--out F]
//   export ram-in INSTANCE [--field prior|posterior --path ... --data SAMPLES.csv] [--out ram.in]
#include <cmath>
#include <iostream>
#include <sstream>

#include "areabench/protocol.hpp"
#include "areabench/fileio.hpp"
#include "areabench/instance.hpp"
#include "areabench/io/export.hpp"
#include "areabench/params.hpp"
#include "common.hpp"

namespace areabench::cli {

namespace {

void write_text(const std::string& path, const std::string& text) {
  if (path.empty() || path == "-") {
    std::cout << text;
    return;
  }
  write_file_atomic(path, text);
}

std::vector<double> path_of(const std::string& path, const std::string& solution) {
  if (path.empty() == solution.empty()) throw Exit{kExitBadInput, "export: expected exactly one of --path z0,...,zN or --solution RESULT.json"};
  if (!path.empty()) return parse_depths(path);
  const json j = json::parse(read_input_file(solution, solution), nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("path_m") || !j["path_m"].is_array() || j["path_m"].empty())
    throw Exit{kExitBadInput, solution + ": field 'path_m': expected the non-empty depth array of `areabench solve --json`"};
  std::vector<double> z;
  for (const auto& v : j["path_m"]) {
    if (!v.is_number()) throw Exit{kExitBadInput, solution + ": field 'path_m': expected numbers (m)"};
    z.push_back(v.get<double>());
  }
  return z;
}

// CSV lines "range_m,depth_m,c_m_s" ('#' comments, an optional header line).
std::vector<Eigen::Vector3d> read_samples(const std::string& file) {
  std::istringstream in(read_input_file(file, file));
  std::vector<Eigen::Vector3d> s;
  std::string line;
  int no = 0;
  while (std::getline(in, line)) {
    ++no;
    if (line.empty() || line[0] == '#' || line.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (s.empty() && line.find("range") != std::string::npos) continue;
    // Three decimal numbers (no hex, nan, inf), each in its physical range.
    Eigen::Vector3d v;
    std::vector<std::string> cells;
    for (size_t pos = 0;;) {
      const size_t comma = line.find(',', pos);
      std::string c = line.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
      const auto a = c.find_first_not_of(" \t\r"), b = c.find_last_not_of(" \t\r");
      cells.push_back(a == std::string::npos ? "" : c.substr(a, b - a + 1));
      if (comma == std::string::npos) break;
      pos = comma + 1;
    }
    const std::string at = file + ": line " + std::to_string(no) + ": ";
    if (cells.size() != 3) throw Exit{kExitBadInput, at + "expected range_m,depth_m,c_m_s (3 decimal numbers)"};
    static const char* const names[3] = {"range_m", "depth_m", "c_m_s"};
    static const double lo[3] = {0, 0, 1300}, hi[3] = {1e7, 11000, 1800};
    for (int q = 0; q < 3; ++q) {
      const auto x = parse_number(cells[q]);
      if (!x) throw Exit{kExitBadInput, at + names[q] + " = '" + cells[q] + "': expected a finite decimal number"};
      if (!(*x >= lo[q] && *x <= hi[q]))
        throw Exit{kExitBadInput, at + names[q] + " = " + cells[q] + ": expected a value in [" + format_value(lo[q]) + ", " +
                                      format_value(hi[q]) + "] " + (q == 2 ? "m/s (sea water)" : "m")};
      v[q] = *x;
    }
    s.push_back(v);
  }
  if (s.empty()) throw Exit{kExitBadInput, file + ": expected at least one CTD sample line range_m,depth_m,c_m_s"};
  return s;
}

}  // namespace

void add_export(CLI::App& app) {
  CLI::App* ex = &export_group(app);
  struct Opts {
    std::string instance, path, solution, format = "csv", out, field = "prior", data;
  };
  {
    auto o = std::make_shared<Opts>();
    auto* c = ex->add_subcommand("waypoints", "Waypoints of a path: x/y along the bearing, lat/lon, depth per leg, times");
    c->add_option("INSTANCE", o->instance, "instance file")->required();
    c->add_option("--path", o->path, "waypoint depths z0,...,zN (m)");
    c->add_option("--solution", o->solution, "a `solve --json` result file (its path_m)");
    c->add_option("--format", o->format, "csv, geojson (geo-referenced instances) or moos (MOOS-IvP behaviour block)")
        ->check(CLI::IsMember({"csv", "geojson", "moos"}))
        ->capture_default_str();
    c->add_option("--out,-o", o->out, "output file (default: stdout), written atomically");
    c->callback([o] {
      const Instance inst = load_valid_instance(o->instance);
      if (!o->out.empty() && o->out != "-") check_output_path(o->out, "--out");
      const auto w = io::plan_waypoints(inst, path_of(o->path, o->solution));
      write_text(o->out, o->format == "moos" ? io::waypoints_moos(inst, w)
                         : o->format == "geojson" ? io::waypoints_geojson(inst, w)
                                                  : io::waypoints_csv(inst, w));
    });
  }
  {
    auto o = std::make_shared<Opts>();
    o->out = "ram.in";
    auto* c = ex->add_subcommand("ram-in", "RAM 1.5 ram.in of the instance's acoustic set-up and sound-speed field");
    c->add_option("INSTANCE", o->instance, "instance file (with an acoustics block)")->required();
    c->add_option("--field", o->field, "prior (principal estimate) or posterior (OA posterior mean after --path with --data)")
        ->check(CLI::IsMember({"prior", "posterior"}))
        ->capture_default_str();
    c->add_option("--path", o->path, "with --field posterior: waypoint depths z0,...,zN (m)");
    c->add_option("--solution", o->solution, "with --field posterior: a `solve --json` result file");
    c->add_option("--data", o->data, "with --field posterior: CTD samples CSV range_m,depth_m,c_m_s");
    c->add_option("--out,-o", o->out, "output file ('-' for stdout), written atomically")->capture_default_str();
    c->callback([o] {
      const Instance inst = load_valid_instance(o->instance);
      if (!o->out.empty() && o->out != "-") check_output_path(o->out, "--out");
      std::vector<double> field;
      if (o->field == "posterior") {
        if (o->data.empty()) throw Exit{kExitBadInput, "--field posterior: expected --data SAMPLES.csv (the CTD measurements)"};
        field = io::posterior_field(inst, path_of(o->path, o->solution), read_samples(o->data), o->data);
      } else {
        if (!o->path.empty() || !o->solution.empty() || !o->data.empty())
          throw Exit{kExitBadInput, "--path/--solution/--data: expected only with --field posterior"};
        field = io::prior_field(inst);
      }
      write_text(o->out, io::ram_in_text(inst, field));
      if (o->out != "-") std::cout << "wrote " << o->out << " (" << o->field << " field of " << inst.name << ")\n";
    });
  }
}

}  // namespace areabench::cli
