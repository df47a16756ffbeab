// areabench tl: transmission loss by the split-step Padé PE.
//   areabench tl --ram-in FILE [--line OUT] [--grid OUT]   RAM 1.5 input, RAM-style tl.line output
//   areabench tl INSTANCE [--json] [--out FILE]            TL / TLr of the instance's principal estimate
// Also the a-priori TL variance maps of `areabench evaluate --tl-maps`.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "areabench/protocol.hpp"
#include "areabench/fileio.hpp"
#include "areabench/pe/ramio.hpp"
#include "areabench/tl/maps.hpp"
#include "areabench/tl/setup.hpp"
#include "common.hpp"

namespace areabench::cli {

namespace {

// TL-point values as a depth x range matrix (rows: TL depths), null where the point is not water.
json rect_json(const tl::TlGrid& g, const Eigen::VectorXd& v) {
  json rows = json::array();
  std::vector<std::vector<json>> m(g.depths_m.size(), std::vector<json>(g.ranges_m.size(), nullptr));
  for (int q = 0; q < g.size(); ++q) m[g.depth_index[q]][g.range_index[q]] = v[q];
  for (auto& r : m) rows.push_back(r);
  return rows;
}

void run_ram(const std::string& ram_in, const std::string& line_out, const std::string& grid_out) {
  // Output paths are checked before the PE runs (bad input, not a failure after the work).
  check_output_path(line_out, "--line");
  if (!grid_out.empty()) check_output_path(grid_out, "--grid");
  pe::RamRun run;
  try {
    run = pe::run_ram_file(ram_in, !grid_out.empty());
  } catch (const pe::RamFormatError& e) {
    throw Exit{kExitBadInput, e.what()};
  }
  pe::write_tl_line(line_out, run.result, "--line");
  if (!grid_out.empty()) pe::write_tl_grid(grid_out, run.result, "--grid");
  const auto& r = run.result;
  std::cout << "ram.in '" << run.input.title << "': " << r.line_range_m.size() << " ranges to "
            << (r.line_range_m.empty() ? 0.0 : r.line_range_m.back()) << " m at zr = " << run.input.problem.config.receiver_depth_m
            << " m\nwrote " << line_out << " (range m, TL dB)";
  if (!grid_out.empty()) std::cout << " and " << grid_out << " (" << r.grid_range_m.size() << " x " << r.grid_depth_m.size() << ")";
  std::cout << "\n";
}

void run_instance(const std::string& file, bool as_json, const std::string& out) {
  const Instance inst = load_valid_instance(file);
  if (!out.empty()) check_output_path(out, "--out");
  if (!tl::has_acoustics(inst))
    throw InputError(file, "acoustics", "an acoustic set-up (the instance has no \"acoustics\" block; no defaults are made up)");
  const tl::PeSetup setup = tl::make_pe_setup(inst);
  const auto t0 = std::chrono::steady_clock::now();
  pe::Solver solver(setup.problem);
  pe::Result res;
  solver.run(setup.request, res);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const tl::TlField f = tl::tl_points(setup.grid, res);
  const auto& c = setup.problem.config;
  json j = {{"instance", inst.name},
            {"file", file},
            {"frequency_hz", c.frequency_hz},
            {"source_depth_m", c.source_depth_m},
            {"alpha", setup.request.range_average_alpha},
            {"pe",
             {{"dr_m", c.dr_m},
              {"dz_m", c.dz_m},
              {"max_depth_m", setup.zmax_m},
              {"absorbing_layer_m", setup.absorbing_layer_m},
              {"pade_terms", c.pade_terms},
              {"stability_constraints", c.stability_constraints},
              {"c0_m_s", c.c0_mps},
              {"range_steps", solver.grid().n_steps},
              {"grid_points", solver.grid().n},
              {"profile_sets", setup.problem.environment.profiles.size()}}},
            {"tl_grid", {{"ranges_m", setup.grid.ranges_m}, {"depths_m", setup.grid.depths_m}, {"points", setup.grid.size()}}},
            {"tl_db", rect_json(setup.grid, f.tl_db)},
            {"tlr_db", rect_json(setup.grid, f.tlr_db)},
            {"units", {{"tl_db", "dB re 1 m"}, {"tlr_db", "dB re 1 m"}}},
            {"wall_s", wall}};
  if (!out.empty()) write_file_atomic(out, j.dump(2) + "\n", "--out");
  if (as_json) {
    print_json(j);
    return;
  }
  std::printf("%s: %g Hz, source %g m, %d range steps x %d points (dr %g m, dz %g m, zmax %g m), %.3f s\n",
              inst.name.c_str(), c.frequency_hz, c.source_depth_m, solver.grid().n_steps, solver.grid().n, c.dr_m,
              c.dz_m, setup.zmax_m, wall);
  std::printf("TLr (dB, alpha = %g) at the TL points; rows: depth (m), columns: range (km)\n%8s",
              setup.request.range_average_alpha, "z \\ r");
  const auto& G = setup.grid;
  const int step = std::max<int>(1, static_cast<int>(G.ranges_m.size()) / 12);
  for (size_t i = 0; i < G.ranges_m.size(); i += step) std::printf(" %6.2f", G.ranges_m[i] / 1000);
  std::printf("\n");
  std::vector<std::vector<double>> m(G.depths_m.size(), std::vector<double>(G.ranges_m.size(), NAN));
  for (int q = 0; q < G.size(); ++q) m[G.depth_index[q]][G.range_index[q]] = f.tlr_db[q];
  for (size_t d = 0; d < G.depths_m.size(); ++d) {
    std::printf("%8.1f", G.depths_m[d]);
    for (size_t i = 0; i < G.ranges_m.size(); i += step)
      std::isnan(m[d][i]) ? std::printf(" %6s", "-") : std::printf(" %6.1f", m[d][i]);
    std::printf("\n");
  }
  if (!out.empty()) std::printf("wrote %s\n", out.c_str());
}

}  // namespace

json tl_prior_maps_json(const Instance& inst, int mc_realizations) {
  if (!tl::has_acoustics(inst))
    throw Exit{kExitBadInput, inst.file + ": --tl-maps needs an \"acoustics\" block in the instance"};
  const tl::TlMaps m = tl::prior_maps(inst, mc_realizations, 1, 0);
  json j = {{"tl_points", {{"range_m", json::array()}, {"depth_m", json::array()}, {"weight", json::array()}}},
            {"tl0_db", std::vector<double>(m.tl0_db.data(), m.tl0_db.data() + m.tl0_db.size())},
            {"tlr0_db", std::vector<double>(m.tlr0_db.data(), m.tlr0_db.data() + m.tlr0_db.size())},
            {"linear_var_tl_db2", std::vector<double>(m.linear_var_tl.data(), m.linear_var_tl.data() + m.linear_var_tl.size())},
            {"linear_var_tlr_db2",
             std::vector<double>(m.linear_var_tlr.data(), m.linear_var_tlr.data() + m.linear_var_tlr.size())},
            {"totals",
             {{"linear_tl", {{"value", m.linear_total_tl}, {"unit", m.unit}}},
              {"linear_tlr", {{"value", m.linear_total_tlr}, {"unit", m.unit}}}}},
            {"mc_realizations", m.mc_realizations},
            {"weight_unit", m.grid.weight_unit}};
  for (int q = 0; q < m.grid.size(); ++q) {
    j["tl_points"]["range_m"].push_back(m.grid.range(q));
    j["tl_points"]["depth_m"].push_back(m.grid.depth(q));
    j["tl_points"]["weight"].push_back(m.grid.weights[q]);
  }
  if (m.mc_realizations > 0) {
    j["mc_var_tl_db2"] = std::vector<double>(m.mc_var_tl.data(), m.mc_var_tl.data() + m.mc_var_tl.size());
    j["mc_var_tlr_db2"] = std::vector<double>(m.mc_var_tlr.data(), m.mc_var_tlr.data() + m.mc_var_tlr.size());
    j["totals"]["mc_tl"] = {{"value", m.mc_total_tl}, {"unit", m.unit}};
    j["totals"]["mc_tlr"] = {{"value", m.mc_total_tlr}, {"unit", m.unit}};
  }
  return j;
}

void print_tl_map_totals(const json& maps) {
  for (const auto& [k, v] : maps["totals"].items())
    std::cout << "tl_maps.prior_" << k << " = " << format_value(v["value"].get<double>()) << " "
              << v["unit"].get<std::string>() << "\n";
  std::cout << "tl_maps.mc_realizations = " << maps["mc_realizations"].get<int>() << "\n";
}

void add_tl(CLI::App& app) {
  auto* c = app.add_subcommand(
      "tl", "Transmission loss by the split-step Pade PE: a RAM 1.5 ram.in (--ram-in) or an instance's principal estimate");
  auto instance = std::make_shared<std::string>();
  auto ram_in = std::make_shared<std::string>();
  auto line = std::make_shared<std::string>("tl.line");
  auto grid = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto as_json = std::make_shared<bool>(false);
  auto* opt_inst = c->add_option("INSTANCE", *instance, "instance file: TL and TLr (Eq. 5.22) on its TL grid");
  auto* opt_ram = c->add_option("--ram-in", *ram_in, "RAM 1.5 input file (ram.in format, range-dependent profiles allowed)");
  opt_inst->excludes(opt_ram);
  c->add_option("--line", *line, "with --ram-in: RAM tl.line output (range m, TL dB at zr)")->capture_default_str();
  c->add_option("--grid", *grid, "with --ram-in: also write the tl.grid (areabench ASCII, see ramio.hpp)");
  c->add_option("--out", *out, "with INSTANCE: also write the JSON to this file (atomically)");
  c->add_flag("--json", *as_json, "with INSTANCE: JSON output {tl_grid, tl_db, tlr_db (rows: depths; null below the seabed)}");
  c->callback([=] {
    if (!ram_in->empty()) {
      run_ram(*ram_in, *line, *grid);
      return;
    }
    if (instance->empty()) throw Exit{kExitBadInput, "tl: expected an INSTANCE file or --ram-in FILE"};
    run_instance(*instance, *as_json, *out);
  });
}

}  // namespace areabench::cli
