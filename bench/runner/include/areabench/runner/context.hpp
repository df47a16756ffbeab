#pragma once
// The experiment context recorded with every sweep (Google Benchmark's context reporter):
// build, host and command.
#include <string>

namespace areabench::runner {

struct ExperimentContext {
  std::string version;      // areabench version (project() in CMakeLists.txt)
  std::string git_commit;   // commit the binary was built from (areabench::build_commit()), or "unknown"
  std::string build_type, compiler, host, cpu;
  int cores = 0;
  std::string date_utc;     // ISO 8601
  std::string command;      // the command line (from /proc/self/cmdline)
  std::string load_avg;     // "1-min 5-min 15-min" load averages (/proc/loadavg), "" when unreadable
};

ExperimentContext current_context();
std::string now_utc_iso();
// The first three fields of /proc/loadavg ("1.20 0.85 0.60"), "" when unreadable.
std::string load_average();

}  // namespace areabench::runner
