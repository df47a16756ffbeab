// Test solver plugins (tests/plugins/CMakeLists.txt builds one library per variant):
//   VARIANT_NAME: the solver it registers ("test_descend", or "lookback" for the clash test);
//   VARIANT_MAJOR_DELTA / VARIANT_MINOR_DELTA: added to this build's ABI version in the stamp
//     (a plugin of another major, or of a newer minor);
//   VARIANT_INTERNAL: an internal-plugin table (areabench_plugin_pagmo.so of another ABI).
// test_descend is a real solver: from every level of stage 1 it follows the successor closest to
// the seabed-side (deepest) level, scores each complete path and keeps the best.
#include <memory>
#include <string>
#include <vector>

#include "areabench/graph.hpp"
#include "areabench/params.hpp"
#include "areabench/plugin.hpp"
#include "areabench/registry.hpp"

#ifndef VARIANT_NAME
#define VARIANT_NAME "test_descend"
#endif
#ifndef VARIANT_MAJOR_DELTA
#define VARIANT_MAJOR_DELTA 0
#endif
#ifndef VARIANT_MINOR_DELTA
#define VARIANT_MINOR_DELTA 0
#endif

namespace {
using namespace areabench;

struct DescendOptions {
  bool deepest = true;  // follow the deepest successor (false: the shallowest)
};

const ParamSet<DescendOptions>& descend_params() {
  static const ParamSet<DescendOptions> ps = [] {
    ParamSet<DescendOptions> s(VARIANT_NAME);
    s.add("deepest", &DescendOptions::deepest, "follow the deepest successor (false: the shallowest)");
    return s;
  }();
  return ps;
}

class Descend : public Solver {
 public:
  explicit Descend(DescendOptions o) : o_(o) {}
  std::string name() const override { return VARIANT_NAME; }
  bool supports(const Problem& p) const override { return dynamic_cast<const PathProblem*>(&p) != nullptr; }
  SolveSummary solve(Problem& p, const SolveOptions& o) override {
    SolveContext ctx(p, o);
    if (!supports(p)) return ctx.finish(SolveStatus::Unsupported, "needs a path problem");
    const PathGraph& g = dynamic_cast<PathProblem&>(p).graph();
    for (const int first : g.successors(g.start())) {
      if (ctx.out_of_budget()) break;
      std::vector<int> nodes{g.start(), first};
      while (nodes.back() != g.end() && !g.successors(nodes.back()).empty()) {
        int pick = -1;
        for (const int n : g.successors(nodes.back()))
          if (pick < 0 || (o_.deepest ? g.nodes()[n].depth_m > g.nodes()[pick].depth_m
                                      : g.nodes()[n].depth_m < g.nodes()[pick].depth_m))
            pick = n;
        nodes.push_back(pick);
      }
      if (nodes.back() != g.end()) continue;
      nodes.pop_back();
      Solution s;
      s.depths_m = g.depths_of(nodes);
      ctx.offer(s, p.objective().evaluate(s));
    }
    return ctx.finish(ctx.has_incumbent() ? SolveStatus::Feasible : SolveStatus::Timeout);
  }

 private:
  DescendOptions o_;
};

[[maybe_unused]] void register_solvers(std::vector<SolverInfo>& out) {
  out.push_back({VARIANT_NAME, "test plugin: greedy descents from every first node", {DecisionSpace::GraphPath},
                 descend_params().specs(),
                 [](const Params& p) { return std::make_unique<Descend>(descend_params().read(p)); }});
}

constexpr PluginAbiStamp stamp() {
  PluginAbiStamp s = kPluginAbi;
  s.major += VARIANT_MAJOR_DELTA;
  s.minor += VARIANT_MINOR_DELTA;
  return s;
}
#ifdef VARIANT_INTERNAL
const Plugin kPlugin{stamp(), kVersion, "none", nullptr, 0, nullptr, 0, nullptr};
#else
const Plugin kPlugin{stamp(), kVersion, "test plugin", nullptr, 0, nullptr, 0, &register_solvers};
#endif
}  // namespace

AREABENCH_PLUGIN_EXPORT const areabench::Plugin* areabench_plugin() { return &kPlugin; }
