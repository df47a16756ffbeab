#include "areabench/runner/context.hpp"

#include <unistd.h>

#include <array>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <thread>

namespace areabench::runner {

namespace {
std::string run_capture(const std::string& cmd) {
  std::string out;
  if (FILE* p = popen(cmd.c_str(), "r")) {
    std::array<char, 256> buf{};
    while (fgets(buf.data(), buf.size(), p)) out += buf.data();
    if (pclose(p) != 0) return "";
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}
}  // namespace

std::string now_utc_iso() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

ExperimentContext current_context() {
  ExperimentContext c;
  c.git_commit = run_capture("git -C '" AREABENCH_SOURCE_DIR "' describe --always --dirty --abbrev=40 2>/dev/null");
  if (c.git_commit.empty()) c.git_commit = "unknown";
  c.build_type = AREABENCH_BUILD_TYPE;
  c.compiler = AREABENCH_COMPILER;
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  c.host = host;
  std::ifstream cpu("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpu, line))
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      c.cpu = colon == std::string::npos ? line : line.substr(colon + 2);
      break;
    }
  c.cores = static_cast<int>(std::thread::hardware_concurrency());
  c.date_utc = now_utc_iso();
  std::ifstream cmd("/proc/self/cmdline", std::ios::binary);
  std::string arg;
  while (std::getline(cmd, arg, '\0')) c.command += (c.command.empty() ? "" : " ") + arg;
  return c;
}

}  // namespace areabench::runner
