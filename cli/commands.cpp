#include "commands.hpp"

namespace areabench::cli {

void add_validate(CLI::App&);
void add_graph(CLI::App&);
void add_evaluate(CLI::App&);
void add_solve(CLI::App&);
void add_list(CLI::App&);
void add_sweep(CLI::App&);
void add_run(CLI::App&);
void add_generate(CLI::App&);
void add_compare(CLI::App&);
void add_report(CLI::App&);
void add_tl(CLI::App&);
void add_export_runs(CLI::App&);
void add_import(CLI::App&);
void add_export(CLI::App&);
void add_route(CLI::App&);
void add_simulate_ctd(CLI::App&);
void add_completion(CLI::App&);

// One line per subcommand (or subcommand group member, e.g. `export runs`).
std::vector<CommandAdder> commands() {
  return {
      add_validate,
      add_graph,
      add_evaluate,
      add_solve,
      add_list,
      add_sweep,
      add_run,
      add_generate,
      add_compare,
      add_report,
      add_tl,
      add_export_runs,
      add_import,
      add_export,
      add_route,
      add_simulate_ctd,
      add_completion,  // walks the app when it runs, so it sees every subcommand
  };
}

}  // namespace areabench::cli
