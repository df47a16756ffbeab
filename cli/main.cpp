// areabench: benchmark optimization solvers on AUV sampling problems (Wang 2007).
#include <CLI/CLI.hpp>
#include <csignal>
#include <iostream>
#include <new>
#include <string>
#include <string_view>

#include "areabench/errors.hpp"
#include "areabench/limits.hpp"
#include "areabench/plugin.hpp"
#include "areabench/registry.hpp"
#include "areabench/version.hpp"
#include "commands.hpp"
#include "common.hpp"

int main(int argc, char** argv) {
  using namespace areabench;
  // A file-size limit (ulimit -f) then fails the write with EFBIG, which the writers report
  // (exit 2, the file left as it was), instead of killing the process without a word.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"areabench: benchmark optimization solvers on AUV sampling problems (Wang, MIT 2007)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("areabench ") + kVersion + " (commit " + build_commit() + ", " +
                                        kBuildType + ", " + kCompiler + ")");
  // Inherited by every subcommand created after it (CLI11 copies the parent's footer).
  app.footer(cli::kExitCodesHelp);
  // --plugin FILE (repeatable, before or after the subcommand): solver plugins loaded and
  // registered once the command line is parsed, before any command runs (plugin.hpp).
  std::vector<std::string> plugins;
  app.add_option("--plugin", plugins,
                 "load a solver plugin (a shared library built with areabench_add_solver_plugin, solvers/README.md); "
                 "repeatable; its solvers are then listed, solved, run and compared like built-ins")
      ->type_name("FILE")
      ->allow_extra_args(false);  // one FILE per --plugin: what follows is the command's
  app.fallthrough();  // subcommands pass --plugin up to here (set before they are added: inherited)
  app.parse_complete_callback([&plugins] {
    for (const auto& f : plugins) load_solver_plugin(f, solver_registry());
  });
  // Only the command being run is set up (CLI11's set-up of all of them is a good part of a short
  // run): its name is the first word that is not an option or --plugin's FILE. Without such a
  // word, for an unknown one and for `completion` (which walks the app), every command is added.
  std::string_view run_name;
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (a == "--plugin") {
      ++i;
    } else if (!a.empty() && a[0] != '-') {
      run_name = a;
      break;
    }
  }
  const auto table = cli::commands();
  bool known = false;
  for (const auto& c : table) known = known || (c.name == run_name && c.name != "completion");
  for (const auto& c : table)
    if (!known || c.name == run_name) c.add(app);
  bool help = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    help = help || a == "-h" || a == "--help" || a == "--help-all" || a == "--version";
  }
  try {
    // Every AREABENCH_* variable is parsed strictly before anything runs (help aside).
    if (!help) check_environment();
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return cli::kExitBadInput;
  } catch (const cli::Exit& e) {
    if (!e.message.empty()) std::cerr << "areabench: " << e.message << "\n";
    return e.code;
  } catch (const InputError& e) {
    std::cerr << "areabench: " << e.what() << "\n";
    return cli::kExitBadInput;
  } catch (const InfeasibleSolution& e) {
    std::cerr << "areabench: infeasible path: " << e.what() << "\n";
    return cli::kExitBadInput;
  } catch (const NotPositiveDefinite& e) {
    // Validation bounds Rω, σ and the grids, so this is our numerical failure, not bad input.
    std::cerr << "areabench: numerical failure (not caused by the input as validated; please report it): " << e.what() << "\n";
    return cli::kExitFailure;
  } catch (const std::invalid_argument& e) {
    std::cerr << "areabench: " << e.what() << "\n";
    return cli::kExitBadInput;
  } catch (const std::bad_alloc&) {
    // Last resort: set-ups are sized before they allocate, so this is a gap in an estimate.
    std::cerr << "areabench: error: out of memory (an allocation failed; the size estimates before the work did not "
                 "catch this set-up, please report it with the command)\n";
    return cli::kExitFailure;
  } catch (const std::exception& e) {
    std::cerr << "areabench: error: " << e.what() << "\n";
    return cli::kExitFailure;
  }
  return cli::kExitOk;
}
