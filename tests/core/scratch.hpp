#pragma once
// Scratch helpers shared by the test folders: temporary folders removed when the test program
// exits, whole-file text read and write, and a shell command's exit code with its output.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

namespace areabench::test {

namespace scratch_detail {
inline std::vector<std::filesystem::path>& created() {
  static std::vector<std::filesystem::path> v;
  return v;
}
inline void remove_created() {
  std::error_code ec;
  for (const auto& p : created()) std::filesystem::remove_all(p, ec);
}
}  // namespace scratch_detail

// A fresh empty folder TMPDIR/areabench-NAME-PID (emptied if it existed), removed at exit.
inline std::string scratch_dir(const std::string& name) {
  if (scratch_detail::created().empty()) std::atexit(scratch_detail::remove_created);
  const auto p = std::filesystem::temp_directory_path() / ("areabench-" + name + "-" + std::to_string(getpid()));
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  scratch_detail::created().push_back(p);
  return p.string();
}

inline void write_text(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

inline std::string read_text(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

struct Captured {
  int code = -1;    // exit status; -1 when the command could not start or did not exit normally
  std::string out;  // its stdout (add 2>&1 to the command for stderr too)
};

// Runs `command` through /bin/sh (popen) and collects its output.
inline Captured capture(const std::string& command) {
  Captured r;
  FILE* p = popen(command.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int st = pclose(p);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

}  // namespace areabench::test
