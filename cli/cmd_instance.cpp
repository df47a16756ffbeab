// areabench validate | graph | evaluate
#include <fmt/format.h>
#include <iostream>
#include <memory>

#include "areabench/protocol.hpp"
#include "areabench/errors.hpp"
#include "areabench/graph.hpp"
#include "areabench/instance.hpp"
#include "areabench/oa/svp_variance.hpp"
#include "areabench/registry.hpp"
#include "areabench/status_line.hpp"
#include "cmd_yoyo.hpp"
#include "common.hpp"

namespace areabench::cli {

// A-priori TL / TLr variance maps of `areabench evaluate --tl-maps` (cmd_tl.cpp).
json tl_prior_maps_json(const Instance& inst, int mc_realizations);
void print_tl_map_totals(const json& maps);

namespace {

json graph_json(const PathGraph& g) {
  const BigCount p = g.path_count();
  json j;
  j["nodes"] = g.node_count();
  j["arcs"] = g.arc_count();
  // Exact: a JSON number only while a double holds it exactly, else a decimal string.
  if (p.exact_in_double()) j["paths"] = p.to_uint64();
  else j["paths"] = p.str();
  j["stages"] = g.stages();
  j["levels_m"] = g.levels_m();
  j["stage_spacing_m"] = g.stage_spacing();
  j["max_step_m"] = g.max_step_m();
  return j;
}

}  // namespace

void add_validate(CLI::App& app) {
  auto* c = app.add_subcommand("validate", "Check an instance file; exit 0 if valid, 2 with the field otherwise");
  auto file = std::make_shared<std::string>();
  auto as_json = std::make_shared<bool>(false);
  c->add_option("FILE", *file, "instance file (JSON, // comments allowed)")->required();
  c->add_flag("--json", *as_json, "print a JSON summary");
  c->callback([=] {
    // The one verdict of every command (protocol.hpp); then what is valid but suspicious.
    const Instance inst = load_valid_instance(*file);
    const PathGraph g(inst);
    const std::vector<std::string> warnings = instance_warnings(inst);
    for (const auto& w : warnings) std::cerr << "warning: " << w << "\n";
    if (*as_json) {
      json j = {{"file", *file}, {"valid", true}, {"name", inst.name}, {"content_hash", inst.content_hash},
                {"graph", graph_json(g)}, {"warnings", warnings}};
      print_json(j);
    } else {
      std::cout << *file << ": valid instance '" << inst.name << "' (" << g.node_count() << " nodes, "
                << g.arc_count() << " arcs, " << g.path_count().str() << " paths)\n";
    }
  });
}

void add_graph(CLI::App& app) {
  auto* c = app.add_subcommand("graph", "Path-graph size: nodes, arcs and the exact number of start-end paths");
  auto file = std::make_shared<std::string>();
  auto as_json = std::make_shared<bool>(false);
  c->add_option("FILE", *file, "instance file")->required();
  c->add_flag("--json", *as_json, "JSON output: {nodes, arcs, paths (string when not exact as a double), ...}");
  c->callback([=] {
    const Instance inst = load_valid_instance(*file);
    const PathGraph g(inst);
    const json j = graph_json(g);
    if (*as_json) {
      print_json(j);
      return;
    }
    std::cout << "nodes  " << g.node_count() << "\narcs   " << g.arc_count() << "\npaths  " << g.path_count().str()
              << "\nstages " << g.stages() << " (" << g.stage_spacing() << " m)\nlevels " << g.levels_m().size()
              << " (max step " << g.max_step_m() << " m per stage)\n";
  });
}

void add_evaluate(CLI::App& app) {
  auto* c = app.add_subcommand("evaluate", "Every applicable objective for a path (depths in metres)");
  auto file = std::make_shared<std::string>();
  auto path = std::make_shared<std::string>();
  auto as_json = std::make_shared<bool>(false);
  auto with_maps = std::make_shared<bool>(false);
  c->add_option("FILE", *file, "instance file")->required();
  c->add_option("--path", *path, "waypoint depths z0,z1,...,zN in metres (one per stage, z0 = start depth)");
  auto problem_spec = std::make_shared<std::string>();
  auto params = std::make_shared<std::string>();
  auto tracks = std::make_shared<std::string>();
  c->add_option("--problem", *problem_spec, "parameter problem spec, e.g. yoyo_params[:evaluator=mc,truths=50] (then --params)");
  c->add_option("--params", *params, "parameters of a --problem decided by parameters, e.g. p=20,gamma=0.5 (gamma=inf allowed)");
  c->add_option("--tracks", *tracks, "yoyo_params: write the flown track of each truth to this JSON file");
  c->add_flag("--json", *as_json, "JSON output");
  c->add_flag("--maps", *with_maps, "with --json: prior and posterior sigma maps (m/s), on the SVP points and on the SVP grid");
  auto objective_specs = std::make_shared<std::vector<std::string>>();
  auto tl_maps = std::make_shared<bool>(false);
  auto tl_maps_mc = std::make_shared<int>(100);
  c->add_option("--objective", *objective_specs,
                "also evaluate NAME[:k=v,...] (repeatable; e.g. mc_tl:truths=4,realizations=50, which is never run "
                "by default; a default objective given here runs with these parameters instead)")
      ->allow_extra_args(false);
  c->add_flag("--tl-maps", *tl_maps, "include the a-priori var(TL) / var(TLr) maps (dB^2) on the TL points (linear + MC)");
  c->add_option("--tl-maps-mc", *tl_maps_mc, "prior realizations for the MC maps of --tl-maps (0: linear only)")
      ->check(CLI::NonNegativeNumber);
  c->callback([=] {
    const McRanks ranks;  // under mpirun: the Monte-Carlo truths over the ranks
    if (*with_maps && !*as_json)
      throw Exit{kExitBadInput, "evaluate: --maps needs --json (the maps are JSON arrays; see README.md, JSON contract)"};
    const Instance inst = load_valid_instance(*file);
    if (!problem_spec->empty() || !params->empty() || !tracks->empty()) {
      if (problem_spec->empty()) throw Exit{kExitBadInput, "--params / --tracks: need --problem (e.g. yoyo_params)"};
      if (!path->empty()) throw Exit{kExitBadInput, "--path: not with --problem (give --params)"};
      auto problem = make_problem(*problem_spec, inst);
      evaluate_param_problem(inst, *file, *problem, *params, *tracks, *as_json);
      return;
    }
    if (path->empty()) throw Exit{kExitBadInput, "--path: required (or --problem NAME --params ...)"};
    const std::vector<double> z = parse_depths(*path);
    check_path(inst, z);
    Solution s;
    s.depths_m = z;
    std::vector<ObjectiveValue> all;
    json maps = json::object();
    std::vector<std::string> specs;
    for (const auto& info : objective_registry().all()) {
      bool given = false;
      for (const auto& o : *objective_specs) given |= parse_spec(o).name == info.name;
      if (!given && info.applicable(inst)) specs.push_back(info.name);
    }
    specs.insert(specs.end(), objective_specs->begin(), objective_specs->end());
    StatusLine status("evaluate " + inst.name);  // stderr, on a terminal only (mc_tl runs take minutes)
    for (size_t k = 0; k < specs.size(); ++k) {
      status.update(fmt::format("objective {}/{} {}", k + 1, specs.size(), specs[k]));
      auto obj = make_objective(specs[k], inst);
      auto d = require_finite(obj->details(s));
      all.insert(all.end(), d.begin(), d.end());
    }
    if (*tl_maps) status.update("a-priori TL maps");
    if (*with_maps) {
      const oa::SvpVarianceObjective svp(inst);
      const auto& M = svp.model();
      std::vector<double> r(M.size()), zz(M.size());
      for (int i = 0; i < M.size(); ++i) r[i] = M.svp_range(i), zz[i] = M.svp_depth(i);
      const Eigen::VectorXd post = svp.posterior_sigma(z);
      maps["svp_points"] = {{"range_m", r}, {"depth_m", zz}};
      maps["prior_sigma_m_s"] = std::vector<double>(M.sigma().data(), M.sigma().data() + M.size());
      maps["posterior_sigma_m_s"] = std::vector<double>(post.data(), post.data() + post.size());
      // The same values on the rectangular SVP grid: rows = depths, columns = ranges, null below
      // the seabed (points that are not in the water carry no prior).
      const Axis& ar = inst.svp.sigma_m_s.r;
      const Axis& az = inst.svp.sigma_m_s.z;
      json prior_g = json::array(), post_g = json::array();
      for (int iz = 0; iz < az.size(); ++iz) prior_g.push_back(json(std::vector<std::nullptr_t>(ar.size(), nullptr)));
      post_g = prior_g;
      for (int i = 0; i < M.size(); ++i) {
        const int ir = ar.nearest(r[i]), iz = az.nearest(zz[i]);
        prior_g[iz][ir] = M.sigma()(i);
        post_g[iz][ir] = post(i);
      }
      maps["grid"] = {{"range_m", ar.x}, {"depth_m", az.x}, {"prior_sigma_m_s", prior_g}, {"posterior_sigma_m_s", post_g}};
    }
    const json tl = *tl_maps ? tl_prior_maps_json(inst, *tl_maps_mc) : json();
    status.close();
    if (*as_json) {
      json j = {{"instance", inst.name}, {"file", *file}, {"path_m", z}, {"objectives", objectives_json(all)}};
      if (*with_maps) j["maps"] = maps;
      if (*tl_maps) j["tl_maps"] = tl;
      print_json(j);
      return;
    }
    for (const auto& o : all) std::cout << o.name << " = " << format_value(o.value) << " " << o.unit << "\n";
    std::cout << totals_note(all);
    if (*tl_maps) print_tl_map_totals(tl);
  });
}

}  // namespace areabench::cli
