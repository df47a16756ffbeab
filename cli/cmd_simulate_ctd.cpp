// areabench simulate-ctd INSTANCE (--path Z | --policy FILE [--candidate K]) --out CTD.csv: the CTD
// log that the vehicle would record flying through one simulated truth (objectives/sim), in the
// CSV format `areabench route --data` reads: a path, a policy's candidate, or the policy itself
// in closed loop (each next waypoint chosen by routing::route from the samples so far, as on
// board). A sample log for route, and a way to try a policy mid-mission without a vehicle.
#include <fmt/format.h>

#include <iostream>
#include <limits>
#include <memory>

#include "areabench/graph.hpp"
#include "areabench/instance.hpp"
#include "areabench/oa/oa.hpp"
#include "areabench/routing/policy.hpp"
#include "areabench/sim/track.hpp"
#include "areabench/sim/truth.hpp"
#include "common.hpp"

namespace areabench::cli {

void add_simulate_ctd(CLI::App& app) {
  auto* c = app.add_subcommand(
      "simulate-ctd",
      "Write the CTD log (r_m, z_m, c_m_s, t_s) flown along a path through a simulated truth: input for `route --data`");
  struct Opts {
    std::string file, path, policy, out;
    std::string candidate, stages = "-1", truth = "0", truth_seed = "1";  // parsed strictly
  };
  auto o = std::make_shared<Opts>();
  c->add_option("FILE", o->file, "instance file (the truth is drawn from its SVP prior)")->required();
  c->add_option("--path", o->path, "waypoint depths z0,...,zN in metres to fly");
  c->add_option("--policy", o->policy,
                "fly this policy (solve --policy-out) instead of --path, each next waypoint chosen as `route` does");
  c->add_option("--candidate", o->candidate, "with --policy: fly its candidate path K instead (0: the base path)");
  c->add_option("--stages", o->stages,
                "fly only the first K segments (a log that ends mid-mission, at waypoint K; default -1: all)");
  c->add_option("--truth", o->truth, "truth index t >= 0 (default 0)");
  c->add_option("--truth-seed", o->truth_seed, "seed of the truth set and of the CTD noise (default 1, as the simulators)");
  c->add_option("--out,-o", o->out, "CSV file to write (atomic)")->required();
  c->callback([=] {
    if (o->path.empty() == o->policy.empty())
      throw Exit{kExitBadInput, "simulate-ctd: give exactly one of --path and --policy"};
    const long long truth = parse_int_option("--truth", o->truth, 0, std::numeric_limits<int>::max(), "a truth index");
    const std::uint64_t seed = parse_seed_option("--truth-seed", o->truth_seed);
    if (!o->candidate.empty() && o->policy.empty()) throw Exit{kExitBadInput, "--candidate: needs --policy"};
    const Instance inst = load_instance(o->file);
    std::vector<double> z;
    routing::Policy policy;
    const bool closed_loop = !o->policy.empty() && o->candidate.empty();
    if (!o->path.empty()) {
      z = parse_depths(o->path);
    } else {
      policy = routing::load_policy(o->policy);
      const long long k = closed_loop ? 0
                                      : parse_int_option("--candidate", o->candidate, 0,
                                                         static_cast<long long>(policy.candidates.size()) - 1,
                                                         "a candidate index of " + o->policy);
      z = policy.candidates[static_cast<size_t>(k)];
    }
    // The whole path (for a policy: its base path) must fit the instance, as in evaluate; a
    // policy of another instance fails here with the segment named.
    check_path(inst, z);
    const int n = static_cast<int>(z.size()) - 1;
    const long long stages = parse_int_option("--stages", o->stages, -1, n, "segments to fly, -1: all");
    if (stages == 0)
      throw Exit{kExitBadInput, "--stages = '0': expected 1.." + std::to_string(n) +
                                    " or -1 (at the start nothing is flown: call `route` without --data)"};
    const int fly = stages > 0 ? static_cast<int>(stages) : n;
    const oa::OaModel model(inst);
    sim::TruthOptions to;
    to.seed = seed;
    const sim::TruthSet truths(model, to);
    auto flown = [&](const std::vector<double>& path) {
      sim::Track t = sim::path_track(inst, path);
      sim::measure(t, truths, static_cast<int>(truth));
      return t;
    };
    if (closed_loop) {
      // As on board: from the samples of the segments flown so far, route() gives the next waypoint.
      z.assign(1, z.front());
      for (int k = 0; k < fly; ++k) {
        std::vector<routing::CtdSample> samples;
        if (k > 0)
          for (const auto& s : flown(z).samples) samples.push_back({s.r_m, s.z_m, s.c_m_s});
        const routing::RouteResult r = routing::route(policy, samples);
        if (r.finished) break;
        z.push_back(r.next_depth_m);  // a depth of a candidate: the segments passed check_path with it
      }
    } else {
      z.resize(static_cast<size_t>(fly) + 1);
    }
    const sim::Track track = flown(z);
    std::string csv = fmt::format("# areabench simulate-ctd {}: truth {} (seed {}), {} of {} segments{}, path", o->file,
                                  truth, seed, z.size() - 1, n, closed_loop ? " flown by policy " + o->policy : "");
    for (double d : z) csv += " " + format_value(d);
    csv += "\nr_m,z_m,c_m_s,t_s\n";
    for (const auto& s : track.samples) csv += fmt::format("{:.4f},{:.4f},{:.5f},{:.3f}\n", s.r_m, s.z_m, s.c_m_s, s.t_s);
    write_file_atomic(o->out, csv, "--out");
    std::cout << "wrote " << o->out << ": " << track.samples.size() << " CTD samples over " << z.size() - 1 << " segment"
              << (z.size() == 2 ? "" : "s") << " (truth " << truth << ", seed " << seed << ")\n";
  });
}

}  // namespace areabench::cli
