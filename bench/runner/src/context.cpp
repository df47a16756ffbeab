#include "areabench/runner/context.hpp"

#include <unistd.h>

#include <ctime>
#include <fstream>
#include <thread>

#include "areabench/version.hpp"

namespace areabench::runner {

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
  c.version = kVersion;
  c.git_commit = build_commit();  // the binary's commit, recorded at build time
  c.build_type = kBuildType;
  c.compiler = kCompiler;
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
  c.load_avg = load_average();
  std::ifstream cmd("/proc/self/cmdline", std::ios::binary);
  std::string arg;
  while (std::getline(cmd, arg, '\0')) c.command += (c.command.empty() ? "" : " ") + arg;
  return c;
}

std::string load_average() {
  std::ifstream f("/proc/loadavg");
  std::string a, b, c;
  if (!(f >> a >> b >> c)) return "";
  return a + " " + b + " " + c;
}

}  // namespace areabench::runner
