// independent: every vehicle of a fleet planned alone on its own section (the single-section
// look-back or exhaustive optimum, other sections and vehicles ignored), scored jointly by the
// fleet objective. The baseline the joint solvers must beat (issue 24).
#include <memory>

#include "areabench/registry.hpp"
#include "areabench/solvers/fleet_solver.hpp"

namespace areabench::solvers {
namespace {

struct IndependentOptions {
  std::string method = "lookback";
  int n = 1;
};

const ParamSet<IndependentOptions>& independent_params() {
  static const ParamSet<IndependentOptions> ps = [] {
    ParamSet<IndependentOptions> s("independent");
    s.add("method", &IndependentOptions::method, "single-section planner of each vehicle alone").choices({"lookback", "exhaustive"});
    s.add("n", &IndependentOptions::n, "look-back steps (method=lookback)").range(0, 1000000);
    return s;
  }();
  return ps;
}

class Independent : public Solver {
 public:
  explicit Independent(IndependentOptions o) : o_(std::move(o)) {}
  std::string name() const override { return "independent"; }
  bool supports(const Problem& p) const override { return fleet::as_fleet_problem(p) != nullptr; }
  SolveSummary solve(Problem& p, const SolveOptions& o) override {
    SolveContext ctx(p, o);
    auto* fp = fleet::as_fleet_problem(p);
    if (!fp) return ctx.finish(SolveStatus::Unsupported, "independent needs a fleet problem (fleet_svp)");
    try {
      std::vector<double> alone;
      const FleetPaths paths = plan_each_alone(ctx, fp->model(), single_path_spec(o_.method, o_.n), &alone);
      offer_fleet(ctx, paths);
      SolveSummary s = ctx.finish(ctx.out_of_budget() ? SolveStatus::Timeout : SolveStatus::Feasible,
                                  "each vehicle planned alone by " + single_path_spec(o_.method, o_.n));
      double sum = 0;
      for (size_t k = 0; k < alone.size(); ++k) {
        s.stats["vehicle" + std::to_string(k) + "_alone_reduction_m2_s2_m2"] = alone[k];
        sum += alone[k];
      }
      s.stats["sum_alone_reduction_m2_s2_m2"] = sum;
      return s;
    } catch (const std::exception& e) {
      return ctx.finish(SolveStatus::Error, e.what());
    }
  }

 private:
  IndependentOptions o_;
};

}  // namespace

SolverInfo independent_info() {
  return {"independent",
          "fleet: each vehicle's single-section look-back (or exhaustive) path planned alone, scored jointly",
          {DecisionSpace::FleetPaths},
          independent_params().specs(),
          [](const Params& p) { return std::make_unique<Independent>(independent_params().read(p)); }};
}

}  // namespace areabench::solvers
