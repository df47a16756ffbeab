#include "robust_helpers.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <thread>

#include "scratch.hpp"

namespace areabench::robust {

std::string temp_dir(const std::string& tag) { return areabench::test::scratch_dir("robust-" + tag); }
void write_file(const std::string& path, const std::string& text) { areabench::test::write_text(path, text); }
std::string read_file(const std::string& path) { return areabench::test::read_text(path); }

std::string source_path(const std::string& rel) { return std::string(AREABENCH_SOURCE_DIR) + "/" + rel; }

CliRun cli(const std::vector<std::string>& args, double timeout_s, double mem_cap_mb, const std::vector<std::string>& env) {
  CliRun r;
  char tmpl[] = "/tmp/areabench-robust-out-XXXXXX";
  const int fd = mkstemp(tmpl);
  if (fd < 0) return r;
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(fd, 1);
    dup2(fd, 2);
    const int devnull = open("/dev/null", O_RDONLY);
    if (devnull >= 0) dup2(devnull, 0);
    rlimit lim{};
    lim.rlim_cur = lim.rlim_max = static_cast<rlim_t>(mem_cap_mb * 1024 * 1024);
    setrlimit(RLIMIT_AS, &lim);
    for (const auto& e : env) {
      if (e.rfind("RLIMIT_FSIZE=", 0) == 0) {  // not a variable: the file-size limit (ulimit -f) in bytes
        rlimit f{};
        f.rlim_cur = f.rlim_max = static_cast<rlim_t>(std::strtoull(e.c_str() + 13, nullptr, 10));
        setrlimit(RLIMIT_FSIZE, &f);
        continue;
      }
      putenv(const_cast<char*>(e.c_str()));
    }
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(AREABENCH_CLI));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(AREABENCH_CLI, argv.data());
    _exit(127);
  }
  int st = 0;
  rusage ru{};
  for (;;) {
    const pid_t w = wait4(pid, &st, WNOHANG, &ru);
    if (w == pid) break;
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > timeout_s) {
      kill(pid, SIGKILL);
      wait4(pid, &st, 0, &ru);
      r.timed_out = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.max_rss_mb = ru.ru_maxrss / 1024.0;  // Linux: kilobytes
  if (WIFEXITED(st)) r.code = WEXITSTATUS(st);
  if (WIFSIGNALED(st)) r.signal = WTERMSIG(st);
  close(fd);
  r.out = read_file(tmpl);
  unlink(tmpl);
  return r;
}

std::string refused_cleanly(const CliRun& r, const std::string& file, const std::string& field) {
  std::ostringstream why;
  if (r.timed_out) why << "timed out after " << r.wall_s << " s; ";
  if (r.signal) why << "killed by signal " << r.signal << "; ";
  if (r.code != 2) why << "exit " << r.code << " (expected 2); ";
  if (r.wall_s > 2.0) why << "took " << r.wall_s << " s (> 2 s); ";
  if (r.max_rss_mb > 1024) why << "peak memory " << r.max_rss_mb << " MB (> 1 GB); ";
  if (!file.empty() && r.out.find(file) == std::string::npos) why << "message does not name the file '" << file << "'; ";
  if (!field.empty() && r.out.find(field) == std::string::npos) why << "message does not name the field '" << field << "'; ";
  const std::string w = why.str();
  return w.empty() ? "" : w + "output: " + r.out;
}

}  // namespace areabench::robust
