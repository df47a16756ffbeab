// fleet_exhaustive: every combination of one graph path per vehicle (the product of the path
// counts), depth-first on one block-Cholesky stack; refused above max_paths. The exact reference
// of the fleet solvers on tiny areas.
#include <memory>

#include "areabench/registry.hpp"
#include "areabench/solvers/fleet_solver.hpp"

namespace areabench::solvers {
namespace {

struct FleetExhaustiveOptions {
  double max_paths = 1e6;
};

const ParamSet<FleetExhaustiveOptions>& fleet_exhaustive_params() {
  static const ParamSet<FleetExhaustiveOptions> ps = [] {
    ParamSet<FleetExhaustiveOptions> s("fleet_exhaustive");
    s.add("max_paths", &FleetExhaustiveOptions::max_paths, "refuse areas with more path combinations (product over vehicles)")
        .range(1, 1e18);
    return s;
  }();
  return ps;
}

class FleetExhaustive : public Solver {
 public:
  explicit FleetExhaustive(FleetExhaustiveOptions o) : o_(o) {}
  std::string name() const override { return "fleet_exhaustive"; }
  bool supports(const Problem& p) const override { return fleet::as_fleet_problem(p) != nullptr; }
  SolveSummary solve(Problem& p, const SolveOptions& o) override {
    auto* fp = fleet::as_fleet_problem(p);
    if (!fp) return SolveContext(p, o).finish(SolveStatus::Unsupported, "fleet_exhaustive needs a fleet problem (fleet_svp)");
    const fleet::FleetModel& m = fp->model();
    double combos = 1;
    for (int k = 0; k < m.vehicles(); ++k) combos *= m.graph(k).path_count().to_double();
    if (!(combos <= o_.max_paths))
      return SolveContext(p, o).finish(SolveStatus::Unsupported, "refused: " + std::to_string(combos) +
                                                                     " path combinations (product over vehicles), more than max_paths=" +
                                                                     std::to_string(o_.max_paths) + " (use fleet_bnb or coordinate_descent)");
    SolveContext ctx(p, o);
    try {
      const FleetSearchStats st = fleet_search(ctx, m, false, 1e300);
      SolveSummary s = ctx.finish(st.complete ? SolveStatus::Optimal : SolveStatus::Timeout,
                                  st.complete ? "all " + std::to_string(st.leaves) + " path combinations evaluated"
                                              : "budget exhausted after " + std::to_string(st.leaves) + " combinations");
      s.stats["combinations"] = combos;
      s.stats["combinations_evaluated"] = static_cast<double>(st.leaves);
      return s;
    } catch (const std::exception& e) {
      return ctx.finish(SolveStatus::Error, e.what());
    }
  }

 private:
  FleetExhaustiveOptions o_;
};

}  // namespace

SolverInfo fleet_exhaustive_info() {
  return {"fleet_exhaustive",
          "fleet: every combination of one graph path per vehicle, depth-first with incremental factorization (exact); "
          "refuses above max_paths",
          {DecisionSpace::FleetPaths},
          fleet_exhaustive_params().specs(),
          [](const Params& p) { return std::make_unique<FleetExhaustive>(fleet_exhaustive_params().read(p)); }};
}

}  // namespace areabench::solvers
