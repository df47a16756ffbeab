// coordinate_descent: fleet paths improved one vehicle at a time. From the independent plans,
// each round re-plans every vehicle in turn by the single-path solver (look-back by default) on
// fleet::VehicleSubproblem (its marginal reduction given the others' data, fixed); a new path is
// kept only when the joint objective improves, so the result is never worse than the start.
// Stops after a round without change (stats.rounds counts the rounds, the last included).
#include <memory>

#include "areabench/registry.hpp"
#include "areabench/solvers/fleet_solver.hpp"

namespace areabench::solvers {
namespace {

struct CdOptions {
  std::string method = "lookback";
  int n = 1;
  int max_rounds = 100;
};

const ParamSet<CdOptions>& cd_params() {
  static const ParamSet<CdOptions> ps = [] {
    ParamSet<CdOptions> s("coordinate_descent");
    s.add("method", &CdOptions::method, "single-path planner of one vehicle (start and re-plans)").choices({"lookback", "exhaustive"});
    s.add("n", &CdOptions::n, "look-back steps (method=lookback)").range(0, 1000000);
    s.add("max_rounds", &CdOptions::max_rounds, "rounds over every vehicle at most").range(1, 1000000);
    return s;
  }();
  return ps;
}

class CoordinateDescent : public Solver {
 public:
  explicit CoordinateDescent(CdOptions o) : o_(std::move(o)) {}
  std::string name() const override { return "coordinate_descent"; }
  bool supports(const Problem& p) const override { return fleet::as_fleet_problem(p) != nullptr; }
  SolveSummary solve(Problem& p, const SolveOptions& o) override {
    SolveContext ctx(p, o);
    auto* fp = fleet::as_fleet_problem(p);
    if (!fp) return ctx.finish(SolveStatus::Unsupported, "coordinate_descent needs a fleet problem (fleet_svp)");
    const std::string spec = single_path_spec(o_.method, o_.n);
    int rounds = 0, accepted = 0;
    double start = 0;
    bool stopped = false;
    try {
      FleetPaths paths = plan_each_alone(ctx, fp->model(), spec, nullptr);
      double best = start = offer_fleet(ctx, paths);
      bool changed = true;
      while (changed && rounds < o_.max_rounds && !stopped) {
        changed = false;
        ++rounds;
        for (int k = 0; k < fp->model().vehicles(); ++k) {
          if (ctx.out_of_budget()) {
            stopped = true;
            break;
          }
          std::vector<double> z = replan_vehicle(ctx, fp->shared_model(), k, paths, spec);
          if (z == paths[k]) continue;
          FleetPaths cand = paths;
          cand[k] = std::move(z);
          const double v = offer_fleet(ctx, cand);
          if (ctx.better(v, best)) {
            best = v;
            paths = std::move(cand);
            changed = true;
            ++accepted;
          }
        }
      }
    } catch (const std::exception& e) {
      return ctx.finish(SolveStatus::Error, e.what());
    }
    stopped = stopped || ctx.out_of_budget();
    SolveSummary s = ctx.finish(stopped ? SolveStatus::Timeout : SolveStatus::Feasible,
                                "coordinate descent with " + spec + ": " + std::to_string(rounds) + " rounds, " +
                                    std::to_string(accepted) + " re-plans kept");
    s.stats["rounds"] = rounds;
    s.stats["replans_kept"] = accepted;
    s.stats["start_reduction_m2_s2_m2"] = start;
    return s;
  }

 private:
  CdOptions o_;
};

}  // namespace

SolverInfo coordinate_descent_info() {
  return {"coordinate_descent",
          "fleet: each vehicle re-planned by look-back with the others fixed, from the independent plans, until a round "
          "changes nothing (stats.rounds)",
          {DecisionSpace::FleetPaths},
          cd_params().specs(),
          [](const Params& p) { return std::make_unique<CoordinateDescent>(cd_params().read(p)); }};
}

}  // namespace areabench::solvers
