// areabench sweep: every registered solver that fits, on the given instances, as one table.
// A quick look without a database; `areabench run` is the full benchmark runner.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>

#include "areabench/budget.hpp"
#include "areabench/instance.hpp"
#include "areabench/registry.hpp"
#include "common.hpp"

namespace areabench::cli {

void add_sweep(CLI::App& app) {
  auto* c = app.add_subcommand("sweep", "Run every registered solver that fits on each instance; print a comparison table");
  struct Opts {
    std::vector<std::string> files;
    std::string problem = "svp_path";
    double time_limit = 60;
    std::uint64_t seed = 1;
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  c->add_option("FILES", o->files, "instance files")->required();
  c->add_option("--problem", o->problem, "problem spec (default svp_path)");
  c->add_option("--time-limit", o->time_limit, "per-run wall-time budget, seconds (default 60)");
  c->add_option("--seed", o->seed, "random seed");
  c->add_flag("--json", o->json, "JSON output (one record per run)");
  c->callback([=] {
    json rows = json::array();
    for (const auto& f : o->files) {
      const Instance inst = load_instance(f);
      auto problem = make_problem(o->problem, inst);
      const std::string unit = problem->objective().unit();
      struct Row {
        std::string solver, status;
        double value, wall;
        long long evals;
        bool has;
      };
      std::vector<Row> table;
      for (const auto& info : solver_registry().all()) {
        auto solver = info.make(Params(info.name, info.params, {}));
        if (!solver->supports(*problem)) continue;
        SolveOptions so;
        so.budget.time_limit_s = o->time_limit;
        so.seed = o->seed;
        SolveSummary s = solver->solve(*problem, so);
        note_time_limit_overrun(s, so.budget);
        Row r{info.name, to_string(s.status), 0, s.wall_s, s.evaluations, false};
        if (!s.solution.empty()) {
          try {
            const auto v = problem->report(s.solution);
            r.value = v.front().value;
            r.has = true;
          } catch (const std::exception&) {
            r.status = "invalid";  // the solver returned an infeasible solution
          }
        }
        table.push_back(r);
        rows.push_back({{"instance", inst.name}, {"solver", r.solver}, {"status", r.status},
                        {"objective", problem->objective().name()}, {"value", r.has ? json(r.value) : json(nullptr)},
                        {"unit", unit}, {"wall_s", r.wall}, {"evaluations", r.evals}});
      }
      if (o->json) continue;
      double best = 0;
      bool any = false;
      for (const auto& r : table)
        if (r.has && (!any || r.value > best)) best = r.value, any = true;
      std::cout << "\n" << inst.name << "  (" << f << ")  objective " << problem->objective().name() << " [" << unit
                << "], maximized\n";
      std::printf("  %-16s %-12s %16s %9s %10s %12s\n", "solver", "status", "value", "of best", "wall_s", "evaluations");
      for (const auto& r : table) {
        char v[32] = "-", pct[32] = "-";
        if (r.has) {
          std::snprintf(v, sizeof v, "%.6g", r.value);
          if (best > 0) std::snprintf(pct, sizeof pct, "%.2f%%", 100.0 * r.value / best);
        }
        std::printf("  %-16s %-12s %16s %9s %10.3f %12lld\n", r.solver.c_str(), r.status.c_str(), v, pct, r.wall, r.evals);
      }
    }
    if (o->json) print_json(rows);
  });
}

}  // namespace areabench::cli
