// Uses the installed areabench: an objective value, a built-in solver, a public solver header
// (the look-back path function, areabench/solvers/lookback.hpp) and (when built) ga.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "areabench/instance.hpp"
#include "areabench/oa/svp_variance.hpp"
#include "areabench/registry.hpp"
#include "areabench/solvers/lookback.hpp"
#include "areabench/solvers/path_solver.hpp"
#include "areabench/version.hpp"

// argv: instance file, ON|OFF (ga plugin built), the installed command's svp_variance.reduction.
int main(int argc, char** argv) {
  if (argc < 4) return 2;
  const std::string build_type = CONSUMER_BUILD_TYPE;
  std::printf("areabench %s, build type: %s\n", areabench::kVersion, build_type.empty() ? "<empty>" : build_type.c_str());
  const areabench::Instance inst = areabench::load_instance(argv[1]);
  areabench::oa::SvpVarianceObjective obj(inst);
  areabench::Solution s;
  s.depths_m = {5, 25, 45, 65, 45, 25, 5};
  const double expected = std::strtod(argv[3], nullptr);
  bool found = false;
  for (const auto& v : obj.details(s))
    if (v.name == "svp_variance.reduction") {
      std::printf("%s %.17g (areabench evaluate: %.17g)\n", v.name.c_str(), v.value, expected);
      if (v.value != expected) return 1;
      found = true;
    }
  if (!found) return 1;
  auto problem = areabench::make_problem("svp_path", inst);
  const auto exhaustive = areabench::make_solver("exhaustive")->solve(*problem, {});
  std::printf("exhaustive: %s\n", areabench::to_string(exhaustive.status));
  if (exhaustive.status != areabench::SolveStatus::Optimal) return 1;
  // The look-back path function called directly gives the path of the registered solver.
  areabench::SolveOptions lo;
  areabench::SolveContext ctx(*problem, lo);
  const auto direct = areabench::solvers::lookback_path(ctx, *areabench::solvers::as_path_problem(*problem),
                                                        areabench::solvers::LookbackOptions{});
  const auto lookback = areabench::make_solver("lookback:n=1")->solve(*problem, {});
  std::printf("lookback_path: %zu depths, complete %d; lookback:n=1 %s\n", direct.depths_m.size(), direct.complete ? 1 : 0,
              areabench::to_string(lookback.status));
  if (!direct.complete || direct.depths_m.empty() || direct.depths_m != lookback.solution.depths_m) return 1;
  if (std::string(argv[2]) == "ON") {  // a solver of an optional dependency (pagmo2)
    areabench::SolveOptions o;
    o.budget.max_evaluations = 200;
    const auto ga = areabench::make_solver("ga:pop=10")->solve(*problem, o);
    std::printf("ga: %s\n", areabench::to_string(ga.status));
    if (ga.solution.empty()) return 1;
  }
  return 0;
}
