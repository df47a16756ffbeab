// areabench sweep: every registered solver that fits, on the given instances, as one table.
// A quick look without a database; `areabench run` is the full benchmark runner.
#include <algorithm>
#include <fmt/format.h>
#include <iostream>
#include <memory>
#include <set>

#include "areabench/errors.hpp"
#include "areabench/graph.hpp"
#include "areabench/instance.hpp"
#include "areabench/protocol.hpp"
#include "areabench/registry.hpp"
#include "areabench/status_line.hpp"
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
    StatusLine status("sweep");  // stderr, on a terminal only
    size_t done_instances = 0;
    for (const auto& [f, inst] : loaded) {
      const std::string where = fmt::format("instance {}/{} {}", ++done_instances, loaded.size(), inst.name);
      status.update(where);
      // The run protocol (protocol/include/areabench/protocol.hpp), as `solve` and the runner.
      const std::string why = not_applicable(o->problem, inst);
      if (!why.empty()) {
        if (o->json)
          rows.push_back({{"instance", inst.name}, {"file", f}, {"status", to_string(SolveStatus::Unsupported)}, {"message", why}});
        else
          status.clear(), std::cout << "\n" << inst.name << "  (" << f << ")  skipped: " << why << "\n";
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
        int on_graph;  // 1: a path on the path graph, 0: it leaves the graph (continuous depths), -1: n/a
      };
      const auto* path_problem = dynamic_cast<const PathProblem*>(problem.get());
      std::vector<Row> table;
      const auto& solvers = solver_registry().all();
      for (size_t k = 0; k < solvers.size(); ++k) {
        const auto& info = solvers[k];
        auto solver = info.make(Params(info.name, info.params, {}));
        if (!solver->supports(*problem)) continue;
        const std::string what = fmt::format("{}, solver {}/{} {}", where, k + 1, solvers.size(), info.name);
        status.update(what);
        SolveOptions run_options = so;
        run_options.progress = [&status, &what](const ProgressEvent& e) {
          status.update(fmt::format("{}: {} evaluations", what, e.evaluations));
        };
        const RunOutcome run = run_solver(*problem, *solver, run_options);
        const SolveSummary& s = run.summary;
        Row r{info.name, s.status, run.value(), s.wall_s, s.evaluations, run.has_value(), -1};
        if (path_problem && r.has && !s.solution.depths_m.empty()) {
          try {
            path_problem->graph().nodes_of(s.solution.depths_m);
            r.on_graph = 1;
          } catch (const InfeasibleSolution&) {  // a depth between levels or a segment that is no arc
            r.on_graph = 0;
          }
        }
        table.push_back(r);
        rows.push_back({{"instance", inst.name}, {"solver", r.solver}, {"status", to_string(r.status)},
                        {"message", s.message}, {"objective", problem->objective().name()},
                        {"value", r.has ? json(r.value) : json(nullptr)}, {"unit", unit},
                        {"sense", sense == Sense::Maximize ? "max" : "min"}, {"wall_s", r.wall},
                        {"evaluations", r.evals}, {"on_graph", r.on_graph < 0 ? json(nullptr) : json(r.on_graph == 1)}});
      }
      if (o->json) continue;
      status.clear();  // the table goes to stdout, perhaps the same terminal
      // Best of all solutions, and best of those on the path graph: a continuous solver may leave
      // the graph and beat its optimum, so a graph optimum reads 100 % of the graph best.
      double best = 0, graph_best = 0;
      bool any = false, any_graph = false, off = false;
      auto better = [&](double a, double b) { return sense == Sense::Maximize ? a > b : a < b; };
      for (const auto& r : table) {
        if (!r.has) continue;
        if (!any || better(r.value, best)) best = r.value, any = true;
        if (r.on_graph == 1 && (!any_graph || better(r.value, graph_best))) graph_best = r.value, any_graph = true;
        off = off || r.on_graph == 0;
      }
      // Share of a best: value/best when maximizing, best/value when minimizing (both <= 100%).
      auto share_text = [&](double v, double b) {
        const double share = sense == Sense::Maximize ? (b > 0 ? v / b : -1.0) : (v > 0 ? b / v : -1.0);
        return share >= 0 ? fmt::format("{:.2f}%", 100.0 * share) : std::string("-");
      };
      std::cout << "\n" << inst.name << "  (" << f << ")  objective " << problem->objective().name() << " [" << unit
                << "], " << (sense == Sense::Maximize ? "maximized" : "minimized") << "\n";
      std::cout << fmt::format("  {:<16} {:<12} {:>16} {:>6} {:>9} {:>13} {:>10} {:>12}\n", "solver", "status", "value",
                               "graph", "of best", "of graph best", "wall_s", "evaluations");
      for (const auto& r : table) {
        std::string v = "-", pct = "-", gpct = "-";
        if (r.has) {
          v = fmt::format("{:.6g}", r.value);
          pct = share_text(r.value, best);
          if (any_graph && r.on_graph == 1) gpct = share_text(r.value, graph_best);
        }
        const char* g = r.on_graph == 1 ? "on" : r.on_graph == 0 ? "off" : "-";
        std::cout << fmt::format("  {:<16} {:<12} {:>16} {:>6} {:>9} {:>13} {:>10.3f} {:>12}\n", r.solver,
                                 to_string(r.status), v, g, pct, gpct, r.wall, r.evals);
      }
      if (off)
        std::cout << "  graph off: a continuous-depth solution that leaves the path graph (a depth between levels or a "
                     "segment that is no arc); it may beat the graph optimum, so \"of graph best\" compares the graph "
                     "paths among themselves\n";
      std::cout << std::flush;
    }
    status.close();
    if (o->json) print_json(rows);
    if (bad > 0)
      throw Exit{kExitBadInput, "sweep: " + std::to_string(bad) + " bad instance file" + (bad > 1 ? "s" : "") +
                                    " skipped (reported above); the others ran"};
  });
}

}  // namespace areabench::cli
