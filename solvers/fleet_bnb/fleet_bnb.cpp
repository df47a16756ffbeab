// fleet_bnb: joint branch and bound over one graph path per vehicle. Starts from the independent
// look-back plans, then a depth-first search (children best bound first) pruned by the monotone
// bound of fleet_search over every open vehicle's dominating data; `optimal` when it finishes.
#include <memory>

#include "areabench/registry.hpp"
#include "areabench/solvers/fleet_solver.hpp"

namespace areabench::solvers {
namespace {

struct FleetBnbOptions {
  double max_nodes = 1e8;
};

const ParamSet<FleetBnbOptions>& fleet_bnb_params() {
  static const ParamSet<FleetBnbOptions> ps = [] {
    ParamSet<FleetBnbOptions> s("fleet_bnb");
    s.add("max_nodes", &FleetBnbOptions::max_nodes, "segment pushes of the search at most (then timeout with the incumbent)")
        .range(1, 1e18);
    return s;
  }();
  return ps;
}

class FleetBnb : public Solver {
 public:
  explicit FleetBnb(FleetBnbOptions o) : o_(o) {}
  std::string name() const override { return "fleet_bnb"; }
  bool supports(const Problem& p) const override { return fleet::as_fleet_problem(p) != nullptr; }
  SolveSummary solve(Problem& p, const SolveOptions& o) override {
    SolveContext ctx(p, o);
    auto* fp = fleet::as_fleet_problem(p);
    if (!fp) return ctx.finish(SolveStatus::Unsupported, "fleet_bnb needs a fleet problem (fleet_svp)");
    try {
      offer_fleet(ctx, plan_each_alone(ctx, fp->model(), "lookback:n=1", nullptr));
      const FleetSearchStats st = fleet_search(ctx, fp->model(), true, o_.max_nodes);
      SolveSummary s = ctx.finish(st.complete ? SolveStatus::Optimal : SolveStatus::Timeout,
                                  st.complete ? "proven optimal: every pruned node's bound is at most the incumbent"
                                              : "stopped by the budget or max_nodes; the incumbent is not proven");
      s.stats["nodes"] = static_cast<double>(st.nodes);
      s.stats["leaves"] = static_cast<double>(st.leaves);
      s.stats["pruned"] = static_cast<double>(st.pruned);
      s.stats["bound_evaluations"] = static_cast<double>(st.bounds);
      s.stats["root_bound_m2_s2_m2"] = st.root_bound;
      return s;
    } catch (const std::exception& e) {
      return ctx.finish(SolveStatus::Error, e.what());
    }
  }

 private:
  FleetBnbOptions o_;
};

}  // namespace

SolverInfo fleet_bnb_info() {
  return {"fleet_bnb",
          "fleet: joint branch and bound over one path per vehicle, monotone dominating-data bound over every open vehicle "
          "(proves optima on small areas)",
          {DecisionSpace::FleetPaths},
          fleet_bnb_params().specs(),
          [](const Params& p) { return std::make_unique<FleetBnb>(fleet_bnb_params().read(p)); }};
}

}  // namespace areabench::solvers
