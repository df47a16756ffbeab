#include "gnuplot_run.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <vector>

#include "areabench/fileio.hpp"

namespace areabench::runner {

int run_gnuplot(const std::string& gnuplot, const std::string& dir, const std::string& script, const std::string& log) {
  int in[2];
  check_output_path(log, "report --out");  // the output-path policy of areabench/fileio.hpp
  if (pipe2(in, O_CLOEXEC) != 0) return -1;
  const int out = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (out < 0) {
    ::close(in[0]);
    ::close(in[1]);
    return -1;
  }
  const pid_t pid = fork();
  if (pid == 0) {
    if (dup2(in[0], 0) < 0 || dup2(out, 1) < 0 || dup2(out, 2) < 0 || chdir(dir.c_str()) != 0) _exit(127);
    execl(gnuplot.c_str(), gnuplot.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  ::close(in[0]);
  ::close(out);
  if (pid < 0) {
    ::close(in[1]);
    return -1;
  }
  // A gnuplot that stops reading early must not kill us with SIGPIPE.
  struct sigaction ign {}, old {};
  ign.sa_handler = SIG_IGN;
  sigaction(SIGPIPE, &ign, &old);
  size_t off = 0;
  while (off < script.size()) {
    const ssize_t w = ::write(in[1], script.data() + off, script.size() - off);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) break;
    off += static_cast<size_t>(w);
  }
  ::close(in[1]);
  sigaction(SIGPIPE, &old, nullptr);
  int st = 0;
  while (waitpid(pid, &st, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + (WIFSIGNALED(st) ? WTERMSIG(st) : 0);
}

int run_gnuplot_svg(const std::string& gnuplot, const std::string& dir, const std::string& head, const std::string& tail,
                    const std::string& log, std::string* svg) {
  std::string tmpl = dir + "/.figure-XXXXXX";
  std::vector<char> buf(tmpl.begin(), tmpl.end());
  buf.push_back('\0');
  const int fd = ::mkstemp(buf.data());
  if (fd < 0) return -1;
  ::close(fd);
  const std::string tmp(buf.data());
  const std::string base = tmp.substr(dir.size() + 1);  // letters, digits, '.', '-' and '_' only
  const int rc = run_gnuplot(gnuplot, dir, head + "set output '" + base + "'\n" + tail, log);
  if (rc == 0) {
    try {
      *svg = read_input_file(tmp, tmp);
    } catch (...) {
      ::unlink(tmp.c_str());
      throw;
    }
  }
  ::unlink(tmp.c_str());
  return rc;
}

std::string gnuplot_plain_quote(const std::string& s) {
  std::string o;
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) c = ' ';
    if (c == '`') c = '\'';
    if (c == '\\' || c == '"') o += '\\';
    o += c;
  }
  return o;
}

}  // namespace areabench::runner
