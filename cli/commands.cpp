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

// One line per subcommand (or subcommand group member, e.g. `export runs`), with the name it
// adds at the top level (main.cpp adds only the adders of the command being run).
std::vector<Command> commands() {
  return {
      {"validate", add_validate},
      {"graph", add_graph},
      {"evaluate", add_evaluate},
      {"solve", add_solve},
      {"list", add_list},
      {"sweep", add_sweep},
      {"run", add_run},
      {"generate", add_generate},
      {"compare", add_compare},
      {"report", add_report},
      {"tl", add_tl},
      {"export", add_export_runs},
      {"import", add_import},
      {"export", add_export},
      {"route", add_route},
      {"simulate-ctd", add_simulate_ctd},
      {"completion", add_completion},  // walks the app when it runs, so it sees every subcommand
  };
}

}  // namespace areabench::cli
