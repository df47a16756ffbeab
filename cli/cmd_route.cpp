// areabench route: the on-board decision of an adaptive-routing policy (problems/routing).
//   areabench route --policy FILE --data CTD.csv [--json]
// CTD.csv: the samples flown so far (header with r_m, z_m, c_m_s). Prints the next waypoint.
// Only the policy library is used here: no PE, no OA.
#include <chrono>
#include <iostream>
#include <memory>

#include "areabench/routing/policy.hpp"
#include "common.hpp"

namespace areabench::cli {

void add_route(CLI::App& app) {
  auto* c = app.add_subcommand("route", "Next waypoint of an adaptive-routing policy from the CTD samples flown so far");
  struct Opts {
    std::string policy, data;
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  c->add_option("--policy", o->policy, "policy file (areabench solve --problem adaptive_routing --policy-out)")->required();
  c->add_option("--data", o->data, "CSV of the CTD samples flown so far, in flight order (columns r_m, z_m, c_m_s); omit at the start");
  c->add_flag("--json", o->json, "JSON output");
  c->callback([=] {
    using clock = std::chrono::steady_clock;
    const auto t0 = clock::now();
    const routing::Policy p = routing::load_policy(o->policy);
    const auto t1 = clock::now();
    const std::vector<routing::CtdSample> samples = o->data.empty() ? std::vector<routing::CtdSample>{} : routing::read_ctd_csv(o->data);
    const auto t2 = clock::now();
    routing::RouteResult r;
    try {
      r = routing::route(p, samples);
    } catch (const std::invalid_argument& e) {
      throw Exit{kExitBadInput, (o->data.empty() ? std::string("(no data)") : o->data) + ": " + e.what()};
    }
    const auto t3 = clock::now();
    const double load_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
    const double decide_us = std::chrono::duration<double, std::micro>(t3 - t2).count();
    if (o->json) {
      json j = {{"policy", o->policy},
                {"rule", routing::to_string(p.rule)},
                {"samples", samples.size()},
                {"stage", r.stage},
                {"finished", r.finished},
                {"path_m", r.path_m},
                {"load_ms", load_ms},
                {"decide_us", decide_us}};
      if (!r.finished) j["next_waypoint"] = {{"range_m", r.next_range_m}, {"depth_m", r.next_depth_m}};
      else j["next_waypoint"] = nullptr;
      if (r.node >= 0) {
        j["decision"] = {{"node", r.node},
                         {"children_m", p.nodes[r.node].children_m},
                         {"chosen", r.choice.child},
                         {"score", r.choice.score},
                         {"reference", p.nodes[r.node].reference}};
      }
      print_json(j);
    } else if (r.finished) {
      std::cout << "finished   all " << r.stage << " segments flown\n";
    } else {
      std::cout << "stage      " << r.stage << " (at waypoint " << r.stage << ")\nnext       r = " << format_value(r.next_range_m)
                << " m, z = " << format_value(r.next_depth_m) << " m\n";
      if (r.node >= 0) std::cout << "decision   child " << r.choice.child << " of " << p.nodes[r.node].child_count() << "\n";
      std::cout << "load_ms    " << format_value(load_ms) << "\ndecide_us  " << format_value(decide_us) << "\n";
    }
  });
}

}  // namespace areabench::cli
