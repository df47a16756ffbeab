#pragma once
// Helpers of the robustness tests: run the CLI without a shell under a time and memory watch,
// temporary folders, mutated copies of bundled instances.
#include <string>
#include <vector>

namespace areabench::robust {

struct CliRun {
  int code = -1;          // exit status; -1 when killed by a signal or the timeout
  int signal = 0;         // terminating signal, if any
  bool timed_out = false;
  double wall_s = 0;
  double max_rss_mb = 0;  // peak resident memory of the child (wait4 rusage)
  std::string out;        // stdout and stderr together
};

// Runs `areabench ARGS...` (argv, no shell) with an address-space cap (RLIMIT_AS, mem_cap_mb) and
// a wall-clock limit (SIGKILL after timeout_s). env: extra NAME=VALUE entries; the entry
// RLIMIT_FSIZE=BYTES sets the child's file-size limit (ulimit -f) instead.
CliRun cli(const std::vector<std::string>& args, double timeout_s = 20, double mem_cap_mb = 4096,
        const std::vector<std::string>& env = {});

std::string temp_dir(const std::string& tag);  // fresh, removed at exit
void write_file(const std::string& path, const std::string& text);
std::string read_file(const std::string& path);
std::string source_path(const std::string& rel);  // AREABENCH_SOURCE_DIR/rel

// The bounds for a refused input: exit 2, message names the file and the field, under
// 2 s and 1 GB. Returns "" or what is wrong (for EXPECT_EQ(..., "")).
std::string refused_cleanly(const CliRun& r, const std::string& file, const std::string& field);

}  // namespace areabench::robust
