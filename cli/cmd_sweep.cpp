// areabench sweep: every registered solver that fits, on the given instances, as one table.
// A quick look without a database; `areabench run` is the full benchmark runner.
#include <algorithm>
#include <fmt/format.h>
#include <iostream>
#include <memory>
#include <set>

#include "areabench/instance.hpp"
#include "areabench/protocol.hpp"
#include "areabench/registry.hpp"
#include "common.hpp"

namespace areabench::cli {

void add_sweep(CLI::App& app) {
  auto* c = app.add_subcommand("sweep", "Run every registered solver that fits on each instance; print a comparison table");
  struct Opts {
    std::vector<std::string> files;
    std::string problem = "svp_path";
    std::string time_limit = "60", seed = "1";  // parsed strictly in the callback
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  c->add_option("FILES", o->files, "instance files")->required();
  c->add_option("--problem", o->problem, "problem spec (default svp_path)");
  c->add_option("--time-limit", o->time_limit, "per-run wall-time budget, seconds, finite, >= 0 (default 60; 0: none)");
  c->add_option("--seed", o->seed, "random seed, an integer in [0, 2^63-1]");
  c->add_flag("--json", o->json, "JSON output (one record per run)");
  c->callback([=] {
    SolveOptions so;
    const double time_limit = parse_seconds_option("--time-limit", o->time_limit);
    if (time_limit > 0) so.budget.time_limit_s = time_limit;
    so.seed = parse_seed_option("--seed", o->seed);
    parse_spec(o->problem);  // a malformed spec is bad input before any work
    // Every file is read before any work starts: a file that is not an instance (the schema in
    // `instances/*.json`) is skipped with a note, a bad instance is reported at once; the others run.
    std::vector<std::pair<std::string, Instance>> loaded;
    std::set<std::string> hashes;
    int bad = 0;
    for (const auto& f : o->files) {
      if (!looks_like_instance(f)) {
        std::cerr << "sweep: skipping " << f << ": not an instance file (no \"section\", \"svp\" or \"auv\" object)\n";
        continue;
      }
      try {
        Instance inst = load_valid_instance(f);
        if (!hashes.insert(inst.content_hash).second) {
          std::cerr << "sweep: skipping " << f << ": same content as an earlier file (" << inst.content_hash << ")\n";
          continue;
        }
        loaded.emplace_back(f, std::move(inst));
      } catch (const InputError& e) {
        std::cerr << "sweep: skipping " << e.what() << "\n";
        ++bad;
      }
    }
    if (loaded.empty()) throw Exit{kExitBadInput, "sweep: no instance to run (" + std::to_string(o->files.size()) + " files given)"};
    json rows = json::array();
    for (const auto& [f, inst] : loaded) {
      // The run protocol (core/include/areabench/protocol.hpp), as `solve` and the runner.
      const std::string why = not_applicable(o->problem, inst);
      if (!why.empty()) {
        if (o->json)
          rows.push_back({{"instance", inst.name}, {"file", f}, {"status", to_string(SolveStatus::Unsupported)}, {"message", why}});
        else
          std::cout << "\n" << inst.name << "  (" << f << ")  skipped: " << why << "\n";
        continue;
      }
      auto problem = make_problem(o->problem, inst);
      const std::string unit = problem->objective().unit();
      const Sense sense = problem->objective().sense();
      struct Row {
        std::string solver;
        SolveStatus status;
        double value, wall;
        long long evals;
        bool has;
      };
      std::vector<Row> table;
      for (const auto& info : solver_registry().all()) {
        auto solver = info.make(Params(info.name, info.params, {}));
        if (!solver->supports(*problem)) continue;
        const RunOutcome run = run_solver(*problem, *solver, so);
        const SolveSummary& s = run.summary;
        Row r{info.name, s.status, run.value(), s.wall_s, s.evaluations, run.has_value()};
        table.push_back(r);
        rows.push_back({{"instance", inst.name}, {"solver", r.solver}, {"status", to_string(r.status)},
                        {"message", s.message}, {"objective", problem->objective().name()},
                        {"value", r.has ? json(r.value) : json(nullptr)}, {"unit", unit},
                        {"sense", sense == Sense::Maximize ? "max" : "min"}, {"wall_s", r.wall},
                        {"evaluations", r.evals}});
      }
      if (o->json) continue;
      double best = 0;
      bool any = false;
      for (const auto& r : table)
        if (r.has && (!any || (sense == Sense::Maximize ? r.value > best : r.value < best))) best = r.value, any = true;
      std::cout << "\n" << inst.name << "  (" << f << ")  objective " << problem->objective().name() << " [" << unit
                << "], " << (sense == Sense::Maximize ? "maximized" : "minimized") << "\n";
      std::cout << fmt::format("  {:<16} {:<12} {:>16} {:>9} {:>10} {:>12}\n", "solver", "status", "value", "of best",
                               "wall_s", "evaluations");
      for (const auto& r : table) {
        std::string v = "-", pct = "-";
        if (r.has) {
          v = fmt::format("{:.6g}", r.value);
          // Share of the best: value/best when maximizing, best/value when minimizing (both <= 100%).
          const double share = sense == Sense::Maximize ? (best > 0 ? r.value / best : -1.0) : (r.value > 0 ? best / r.value : -1.0);
          if (share >= 0) pct = fmt::format("{:.2f}%", 100.0 * share);
        }
        std::cout << fmt::format("  {:<16} {:<12} {:>16} {:>9} {:>10.3f} {:>12}\n", r.solver, to_string(r.status), v, pct,
                                 r.wall, r.evals);
      }
    }
    if (o->json) print_json(rows);
    if (bad > 0)
      throw Exit{kExitBadInput, "sweep: " + std::to_string(bad) + " bad instance file" + (bad > 1 ? "s" : "") +
                                    " skipped (reported above); the others ran"};
  });
}

}  // namespace areabench::cli
