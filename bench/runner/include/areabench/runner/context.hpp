#pragma once
// The experiment context recorded with every sweep (Google Benchmark's context reporter):
// build, host and command.
#include <string>

namespace areabench::runner {

struct ExperimentContext {
  std::string git_commit;   // `git describe --always --dirty --abbrev=40` of the source tree, or "unknown"
  std::string build_type, compiler, host, cpu;
  int cores = 0;
  std::string date_utc;     // ISO 8601
  std::string command;      // the command line (from /proc/self/cmdline)
};

ExperimentContext current_context();
std::string now_utc_iso();

}  // namespace areabench::runner
