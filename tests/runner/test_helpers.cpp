#include "test_helpers.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

namespace areabench::runner::test {

namespace fs = std::filesystem;

namespace {
std::vector<fs::path>& created() {
  static std::vector<fs::path> v;
  return v;
}
void remove_created() {
  std::error_code ec;
  for (const auto& p : created()) fs::remove_all(p, ec);
}
}  // namespace

std::string temp_dir(const std::string& tag) {
  if (created().empty()) std::atexit(remove_created);
  const fs::path p = fs::temp_directory_path() / ("areabench-runner-test-" + std::to_string(getpid()) + "-" + tag);
  fs::remove_all(p);
  fs::create_directories(p);
  created().push_back(p);
  return p.string();
}

void write_file(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

std::string read_file(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

CliResult cli(const std::string& args) {
  CliResult r;
  const std::string cmd = std::string("'") + AREABENCH_CLI + "' " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.output.append(buf.data(), n);
  const int st = pclose(p);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

std::string instance_path(const std::string& name) { return std::string(AREABENCH_SOURCE_DIR) + "/instances/" + name; }

Instance named_instance(const std::string& name, const std::string& best_known_json) {
  nlohmann::json j = nlohmann::json::parse(read_file(instance_path("fig7-10.json")), nullptr, true, true);
  j["name"] = name;
  if (!best_known_json.empty()) j["best_known"] = nlohmann::json::parse(best_known_json);
  return parse_instance(j.dump(), instance_path("fig7-10.json"));
}

}  // namespace areabench::runner::test
