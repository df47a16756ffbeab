// The external-solver pipe (external.hpp; protocol in docs/protocol/README.md).
#include "areabench/runner/external.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fmt/format.h>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "areabench/graph.hpp"
#include "areabench/protocol.hpp"
#include "areabench/runner/context.hpp"

extern char** environ;

namespace areabench::runner {

using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

json num_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// Printable ASCII only (messages go into JSON and the database): other bytes become '?',
// line breaks " | ".
std::string sanitize(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (unsigned char c : s) {
    if (c == '\n') out += " | ";
    else if (c == '\r' || c == '\t') out += ' ';
    else if (c >= 32 && c < 127) out += static_cast<char>(c);
    else out += '?';
  }
  while (!out.empty() && (out.back() == ' ' || out.back() == '|')) out.pop_back();
  return out;
}

std::string excerpt(const std::string& s, size_t n = 200) {
  return sanitize(s.size() > n ? s.substr(0, n) + "..." : s);
}

std::string find_on_path(const std::string& cmd) {
  if (cmd.find('/') != std::string::npos) return cmd;
  const char* path = std::getenv("PATH");
  std::string p = path ? path : "/usr/local/bin:/usr/bin:/bin";
  size_t pos = 0;
  while (pos <= p.size()) {
    size_t colon = p.find(':', pos);
    if (colon == std::string::npos) colon = p.size();
    const std::string dir = colon > pos ? p.substr(pos, colon - pos) : ".";
    const std::string full = dir + "/" + cmd;
    if (::access(full.c_str(), X_OK) == 0) return full;
    pos = colon + 1;
  }
  return "";
}

void set_nonblocking(int fd) { fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK); }

// The running process and its three channels.
class Process {
 public:
  Process(const ExternalSolver& ext) {
    const std::string exe = find_on_path(ext.command.at(0));
    if (exe.empty()) throw std::runtime_error("cannot start '" + ext.command[0] + "': not found on PATH");
    int in[2], out[2], err[2], status[2];
    // stdin is a socket: send(MSG_NOSIGNAL) to a process that closed it gives EPIPE, not SIGPIPE.
    if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, in) != 0)
      throw std::runtime_error(std::string("socketpair: ") + std::strerror(errno));
    if (pipe2(out, O_CLOEXEC) != 0 || pipe2(err, O_CLOEXEC) != 0 || pipe2(status, O_CLOEXEC) != 0)
      throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
    std::vector<char*> argv;
    for (const auto& a : ext.command) argv.push_back(const_cast<char*>(a.c_str()));
    argv[0] = const_cast<char*>(exe.c_str());
    argv.push_back(nullptr);
    const char* cwd = ext.cwd.empty() ? nullptr : ext.cwd.c_str();
    const pid_t parent = getpid();
    const pid_t pid = fork();
    if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
    if (pid == 0) {
      // Only async-signal-safe calls between fork and exec (the parent may be multi-threaded).
      setpgid(0, 0);
      prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (getppid() != parent) _exit(127);
      sigset_t none;
      sigemptyset(&none);
      sigprocmask(SIG_SETMASK, &none, nullptr);
      signal(SIGPIPE, SIG_DFL);
      dup2(in[1], 0);
      dup2(out[1], 1);
      dup2(err[1], 2);
      if (syscall(SYS_close_range, 3u, ~0u, 4u /* CLOSE_RANGE_CLOEXEC */) != 0)
        for (int fd = 3; fd < 4096; ++fd) fcntl(fd, F_SETFD, FD_CLOEXEC);
      int e = 0;
      char tag = 'E';
      if (cwd && chdir(cwd) != 0) {
        e = errno;
        tag = 'C';
      } else {
        execve(argv[0], argv.data(), environ);
        e = errno;
      }
      (void)!write(status[1], &tag, 1);
      (void)!write(status[1], &e, sizeof e);
      _exit(127);
    }
    pid_ = pid;
    close(in[1]);
    close(out[1]);
    close(err[1]);
    close(status[1]);
    in_ = in[0];
    out_ = out[0];
    err_ = err[0];
    // The status pipe closes at exec (CLOEXEC); bytes on it mean exec or chdir failed.
    char buf[1 + sizeof(int)];
    ssize_t n;
    do n = ::read(status[0], buf, sizeof buf);
    while (n < 0 && errno == EINTR);
    close(status[0]);
    set_nonblocking(in_);
    set_nonblocking(out_);
    set_nonblocking(err_);
    if (n == static_cast<ssize_t>(sizeof buf)) {
      int e = 0;
      std::memcpy(&e, buf + 1, sizeof e);
      reap();
      for (int fd : {in_, out_, err_}) close(fd);
      throw std::runtime_error(buf[0] == 'C' ? "cannot enter the working directory '" + ext.cwd + "': " + std::strerror(e)
                                             : "cannot start '" + exe + "': " + std::strerror(e));
    }
  }
  ~Process() {
    if (pid_ > 0) kill_group();
    for (int fd : {in_, out_, err_})
      if (fd >= 0) close(fd);
  }

  int in_ = -1, out_ = -1, err_ = -1;
  pid_t pid_ = -1;
  bool exited = false;
  int wait_status = 0;
  double cpu_s = 0;

  // True once the main process has exited (not reaped: its pid keeps the group id reserved).
  bool has_exited() {
    if (exited) return true;
    siginfo_t si{};
    si.si_pid = 0;
    if (waitid(P_PID, pid_, &si, WEXITED | WNOHANG | WNOWAIT) == 0 && si.si_pid == pid_) exited = true;
    return exited;
  }
  // SIGTERM to the group, SIGKILL kTermGraceS later (or at once when the main process is gone),
  // then reaps. Every process of the group is gone afterwards.
  void kill_group() {
    if (pid_ <= 0) return;
    if (!has_exited()) {
      ::kill(-pid_, SIGTERM);
      const auto t0 = Clock::now();
      while (!has_exited() && std::chrono::duration<double>(Clock::now() - t0).count() < kTermGraceS) {
        drain_err();
        ::poll(nullptr, 0, 10);
      }
    }
    ::kill(-pid_, SIGKILL);
    reap();
  }
  void reap() {
    if (pid_ <= 0) return;
    rusage ru{};
    int st = 0;
    while (wait4(pid_, &st, 0, &ru) < 0 && errno == EINTR) {
    }
    wait_status = st;
    cpu_s = ru.ru_utime.tv_sec + 1e-6 * ru.ru_utime.tv_usec + ru.ru_stime.tv_sec + 1e-6 * ru.ru_stime.tv_usec;
    exited = true;
    pid_ = -1;
  }
  void close_stdin() {
    if (in_ >= 0) close(in_);
    in_ = -1;
  }

  // stderr: drained whenever the loop runs; the last kStderrTail bytes are kept.
  void drain_err() {
    char buf[65536];
    for (;;) {
      const ssize_t n = ::read(err_, buf, sizeof buf);
      if (n > 0) {
        err_tail.append(buf, static_cast<size_t>(n));
        if (err_tail.size() > 2 * kStderrTail) err_tail.erase(0, err_tail.size() - kStderrTail);
        err_bytes += n;
        continue;
      }
      if (n < 0 && errno == EINTR) continue;
      return;
    }
  }
  std::string stderr_tail() const {
    const std::string t = err_tail.size() > kStderrTail ? err_tail.substr(err_tail.size() - kStderrTail) : err_tail;
    const std::string s = sanitize(t);
    if (s.empty()) return "";
    return "; stderr" + std::string(err_bytes > static_cast<long long>(kStderrTail) ? " (last bytes)" : "") + ": " + s;
  }
  std::string err_tail;
  long long err_bytes = 0;
};

// "exited with code 3", "died of signal 11 (Segmentation fault)".
std::string describe_exit(int st) {
  if (WIFEXITED(st)) return fmt::format("exited with code {}", WEXITSTATUS(st));
  if (WIFSIGNALED(st)) return fmt::format("died of signal {} ({})", WTERMSIG(st), strsignal(WTERMSIG(st)));
  return "ended";
}

double exit_code_stat(int st) {
  if (WIFEXITED(st)) return WEXITSTATUS(st);
  if (WIFSIGNALED(st)) return -WTERMSIG(st);
  return -1000;
}

json objectives_object(const std::vector<ObjectiveValue>& v) {
  json j = json::object();
  for (const auto& o : v) j[o.name] = {{"value", o.value}, {"unit", o.unit}};
  return j;
}

// A candidate: an array of finite numbers.
bool read_vector(const json& x, std::vector<double>& out) {
  if (!x.is_array()) return false;
  out.clear();
  for (const auto& v : x) {
    if (!v.is_number()) return false;
    out.push_back(v.get<double>());
    if (!std::isfinite(out.back())) return false;
  }
  return true;
}

}  // namespace

std::vector<std::string> split_command(const std::string& text) {
  std::vector<std::string> out;
  std::string cur;
  bool in_word = false;
  char quote = 0;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quote) {
      if (c == quote) quote = 0;
      else if (c == '\\' && quote == '"' && i + 1 < text.size()) cur += text[++i];
      else cur += c;
    } else if (c == '\'' || c == '"') {
      quote = c;
      in_word = true;
    } else if (c == '\\' && i + 1 < text.size()) {
      cur += text[++i];
      in_word = true;
    } else if (std::isspace(static_cast<unsigned char>(c))) {
      if (in_word) out.push_back(cur);
      cur.clear();
      in_word = false;
    } else {
      cur += c;
      in_word = true;
    }
  }
  if (quote) throw std::invalid_argument(std::string("unclosed ") + quote + " quote in the command '" + text + "'");
  if (in_word) out.push_back(cur);
  if (out.empty()) throw std::invalid_argument("empty command: expected a program and its arguments");
  return out;
}

std::string external_problem_message(AskTellTask& task, const ExternalSolver& ext) {
  Problem& p = task.problem();
  const Instance& inst = p.instance();
  const Budget& b = task.spec().budget;
  json m;
  m["type"] = "problem";
  m["protocol"] = kExternalProtocolName;
  m["version"] = kExternalProtocolVersion;
  m["instance"] = inst.name;
  m["problem"] = task.spec().problem;
  json spaces = json::array();
  for (auto s : p.spaces()) spaces.push_back(to_string(s));
  m["spaces"] = spaces;
  m["space"] = spaces.empty() ? json(nullptr) : spaces[0];
  m["objective"] = p.objective().name();
  m["unit"] = p.objective().unit();
  m["sense"] = to_string(p.objective().sense());
  m["budget"] = {{"evaluations", b.max_evaluations >= 0 ? json(b.max_evaluations) : json(nullptr)},
                 {"time_s", num_or_null(b.time_limit_s)},
                 {"grace_s", ext.grace_s}};
  m["seed"] = task.spec().seed;
  m["repetition"] = task.spec().repetition;
  if (auto* pp = dynamic_cast<PathProblem*>(&p)) {
    const PathGraph& g = pp->graph();
    const int N = g.stages();
    json ranges = json::array(), lower = json::array(), upper = json::array(), seabed = json::array();
    for (int k = 0; k <= N; ++k) {
      const double r = g.stage_range(k);
      ranges.push_back(r);
      seabed.push_back(inst.section.seabed_depth(r));
      // Box bounds; the seabed clearance and the pitch limit are constraints beyond them.
      lower.push_back(k == 0 ? g.start_depth() : inst.auv.depth_min_m);
      upper.push_back(k == 0 ? g.start_depth()
                             : std::min(inst.auv.depth_max_m, inst.section.seabed_depth(r) - inst.auv.seabed_clearance_m));
    }
    // Only the nodes on some complete path (a walk along the arcs never ends early), renumbered
    // in stage order from 0 (the start).
    const int end = g.end();
    std::vector<char> ok(g.node_count(), 0);
    ok[end] = 1;
    for (int k = N; k >= 0; --k)
      for (int v : g.stage_nodes(k))
        for (int w : g.successors(v)) ok[v] |= ok[w];
    std::vector<int> id(g.node_count(), -1);
    json nodes = json::array(), arcs = json::array(), stage_depths = json::array();
    for (int k = 0; k <= N; ++k) {
      json d = json::array();
      for (int v : g.stage_nodes(k))
        if (ok[v]) {
          id[v] = static_cast<int>(nodes.size());
          nodes.push_back({k, g.nodes()[v].depth_m});
          d.push_back(g.nodes()[v].depth_m);
        }
      stage_depths.push_back(d);
    }
    for (int k = 0; k < N; ++k)
      for (int v : g.stage_nodes(k))
        if (ok[v])
          for (int w : g.successors(v))
            if (w != end && ok[w]) arcs.push_back({id[v], id[w]});
    m["dimension"] = N + 1;
    m["path"] = {{"waypoints", N + 1},
                 {"ranges_m", ranges},
                 {"start_depth_m", g.start_depth()},
                 {"lower_m", lower},
                 {"upper_m", upper},
                 {"seabed_m", seabed},
                 {"seabed_clearance_m", inst.auv.seabed_clearance_m},
                 {"max_step_m", g.max_step_m()}};
    m["graph"] = {{"levels_m", g.levels_m()}, {"stage_depths_m", stage_depths}, {"nodes", nodes}, {"arcs", arcs},
                  {"start", 0}};
  } else if (auto* pp = dynamic_cast<ParamProblem*>(&p)) {
    json vars = json::array();
    for (const auto& v : pp->variables())
      vars.push_back({{"name", v.name}, {"unit", v.unit}, {"integer", v.integer}, {"lower", num_or_null(v.lower)},
                      {"upper", num_or_null(v.upper)}, {"grid", v.grid}});
    m["dimension"] = pp->variables().size();
    json def = json::array();
    for (double x : pp->default_point()) def.push_back(num_or_null(x));
    m["params"] = {{"variables", vars}, {"default", def}};
  } else {
    throw std::invalid_argument("problem " + p.name() + " is decided by a " +
                                (spaces.empty() ? std::string("?") : spaces[0].get<std::string>()) +
                                ", which protocol version 1 does not carry (path and parameter problems only)");
  }
  return m.dump();
}

const RunResult& run_external(AskTellTask& task, const ExternalSolver& ext) {
  std::string problem_line;
  try {
    problem_line = external_problem_message(task, ext) + "\n";
  } catch (const std::invalid_argument& e) {
    return task.abort(SolveStatus::Unsupported, e.what());
  }
  std::unique_ptr<Process> proc;
  try {
    proc = std::make_unique<Process>(ext);
  } catch (const std::exception& e) {
    return task.abort(SolveStatus::Error, e.what());
  }
  Process& P = *proc;
  const Budget& budget = task.spec().budget;
  // The task's clock (started before the process): the budget counts the start-up.
  const auto t_start = Clock::now() - std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(task.elapsed_s()));
  auto at = [&](double s) { return t_start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s)); };
  const bool timed = std::isfinite(budget.time_limit_s);
  // Deadlines: the time budget plus grace; grace after the budget ran out; idle without time budget.
  Clock::time_point deadline = timed ? at(budget.time_limit_s + ext.grace_s) : Clock::time_point::max();
  Clock::time_point last_msg = Clock::now();
  bool stopped = false;  // the budget ran out: the next answer must be final/done
  std::string outbuf = problem_line, inbuf;
  long long messages = 0;
  enum class End { None, Answer, Exited, Protocol, Deadline, Idle, Evaluation } end = End::None;
  std::string why;
  std::optional<Solution> final;
  bool answered = false;

  auto reply = [&](const json& j) { outbuf += j.dump() + "\n"; };
  auto stop_now = [&](const std::string& reason) {
    if (!stopped) deadline = std::min(deadline, Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                                 std::chrono::duration<double>(ext.grace_s)));
    stopped = true;
    reply({{"type", "stop"}, {"reason", reason}, {"evaluations", task.evaluations()}});
  };
  // One line from the process; false ends the conversation.
  auto handle = [&](const std::string& line) -> bool {
    ++messages;
    json m;
    try {
      m = json::parse(line);
    } catch (const json::exception& e) {
      end = End::Protocol;
      why = fmt::format("line {} is not JSON ({}): '{}'", messages, e.what(), excerpt(line));
      return false;
    }
    const int verbs = m.is_object() ? static_cast<int>(m.count("evaluate") + m.count("final") + m.count("done")) : 0;
    if (verbs != 1) {
      end = End::Protocol;
      why = fmt::format("line {} is not a protocol message (expected an object with one of \"evaluate\", \"final\", \"done\"): '{}'",
                        messages, excerpt(line));
      return false;
    }
    for (const auto& [k, v] : m.items())
      if (k != "evaluate" && k != "final" && k != "done" && k != "objectives") {
        end = End::Protocol;
        why = fmt::format("line {}: unknown key \"{}\" (protocol version {})", messages, excerpt(k, 40), kExternalProtocolVersion);
        return false;
      }
    if (m.contains("done")) {
      answered = true;
      end = End::Answer;
      return false;
    }
    std::vector<double> x;
    if (m.contains("final")) {
      if (!read_vector(m["final"], x)) {
        end = End::Protocol;
        why = fmt::format("line {}: \"final\" must be an array of finite numbers: '{}'", messages, excerpt(line));
        return false;
      }
      final = task.to_solution(x);
      answered = true;
      end = End::Answer;
      return false;
    }
    if (!read_vector(m["evaluate"], x)) {
      end = End::Protocol;
      why = fmt::format("line {}: \"evaluate\" must be an array of finite numbers: '{}'", messages, excerpt(line));
      return false;
    }
    if (stopped || task.budget_exhausted()) {
      stop_now(task.evaluations_left() == 0 ? "evaluation budget exhausted" : "time budget exhausted");
      return true;
    }
    if (m.contains("objectives") && !m["objectives"].is_boolean()) {
      end = End::Protocol;
      why = fmt::format("line {}: \"objectives\" must be true or false: '{}'", messages, excerpt(line));
      return false;
    }
    const bool with_obj = m.value("objectives", false);
    const Evaluation e = task.evaluate(task.to_solution(x), with_obj);
    if (e.status == EvalStatus::OverBudget) {
      stop_now(e.message);
      return true;
    }
    if (e.status == EvalStatus::Error) {
      end = End::Evaluation;
      why = e.message;
      return false;
    }
    json r = {{"type", "value"},
              {"feasible", e.status == EvalStatus::Ok},
              {"value", e.status == EvalStatus::Ok ? json(e.value) : json(nullptr)},
              {"evaluations", e.evaluations},
              {"evaluations_left", e.evaluations_left >= 0 ? json(e.evaluations_left) : json(nullptr)},
              {"time_left_s", num_or_null(e.time_left_s)},
              {"best", task.has_best() ? json(task.best_value()) : json(nullptr)},
              {"improved", e.improved},
              {"budget_exhausted", e.budget_exhausted}};
    if (e.status == EvalStatus::Infeasible) r["message"] = e.message;
    if (with_obj && e.status == EvalStatus::Ok) r["objectives"] = objectives_object(e.objectives);
    reply(r);
    if (e.budget_exhausted && !stopped) {
      stopped = true;  // the reply says so; the final answer is due within grace_s
      deadline = std::min(deadline, Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                       std::chrono::duration<double>(ext.grace_s)));
    }
    return true;
  };

  bool out_eof = false, closed_only = false;
  while (end == End::None) {
    // Write what is pending (non-blocking; a process that does not read cannot stall us).
    while (!outbuf.empty() && P.in_ >= 0) {
      const ssize_t n = ::send(P.in_, outbuf.data(), outbuf.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
      if (n > 0) {
        outbuf.erase(0, static_cast<size_t>(n));
        continue;
      }
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && (errno == EPIPE || errno == ECONNRESET)) {
        outbuf.clear();  // it closed its stdin; its exit or its next line decides
        P.close_stdin();
      }
      break;
    }
    const auto now = Clock::now();
    if (now >= deadline) {
      end = End::Deadline;
      break;
    }
    if (!timed && !stopped && std::chrono::duration<double>(now - last_msg).count() > ext.idle_timeout_s) {
      end = End::Idle;
      break;
    }
    // Wake at the deadline, and at least every 50 ms to notice an exit whose stdout stays open
    // (a grandchild holding it).
    double wait_s = 0.05;
    if (deadline != Clock::time_point::max()) wait_s = std::min(wait_s, std::chrono::duration<double>(deadline - now).count());
    pollfd pfd[3] = {{P.out_, POLLIN, 0}, {P.err_, POLLIN, 0}, {P.in_, static_cast<short>(outbuf.empty() ? 0 : POLLOUT), 0}};
    const int nfds = P.in_ >= 0 && !outbuf.empty() ? 3 : 2;
    ::poll(pfd, static_cast<nfds_t>(nfds), std::max(0, static_cast<int>(std::ceil(wait_s * 1000))));
    P.drain_err();
    // stdout: every complete line is a message.
    char buf[65536];
    for (;;) {
      const ssize_t n = out_eof ? 0 : ::read(P.out_, buf, sizeof buf);
      if (n > 0) {
        inbuf.append(buf, static_cast<size_t>(n));
        last_msg = Clock::now();
        continue;
      }
      if (n < 0 && errno == EINTR) continue;
      if (n == 0) out_eof = true;
      break;
    }
    size_t pos = 0, nl;
    while (end == End::None && (nl = inbuf.find('\n', pos)) != std::string::npos) {
      std::string line = inbuf.substr(pos, nl - pos);
      pos = nl + 1;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.find_first_not_of(" \t") == std::string::npos) continue;
      if (!handle(line)) break;
    }
    inbuf.erase(0, pos);
    if (end != End::None) break;
    if (inbuf.size() > kMaxLineBytes) {
      end = End::Protocol;
      why = fmt::format("a line longer than {} MiB without a newline: '{}'", kMaxLineBytes >> 20, excerpt(inbuf));
      break;
    }
    if (out_eof || P.has_exited()) {
      closed_only = !P.has_exited();
      // A last unterminated line still counts.
      if (!inbuf.empty() && inbuf.find_first_not_of(" \t\r") != std::string::npos && handle(inbuf) && end == End::None)
        end = End::Exited;
      if (end == End::None) end = End::Exited;
      inbuf.clear();
    }
  }

  // The final result goes back to the process before it is let go.
  const double t_end = std::chrono::duration<double>(Clock::now() - t_start).count();
  if (end == End::Answer) {
    task.finish(final);
    const RunResult& r = task.result();
    json res = {{"type", "result"}, {"status", to_string(r.status)}, {"message", r.message},
                {"value", r.has_value() ? json(r.value()) : json(nullptr)}, {"evaluations", r.evaluations},
                {"objectives", objectives_object(r.objectives)}};
    outbuf += res.dump() + "\n";
    const auto t_bye = Clock::now();
    // Deliver the result and let the process exit on its own within grace_s.
    while (!P.has_exited() && std::chrono::duration<double>(Clock::now() - t_bye).count() < ext.grace_s) {
      if (!outbuf.empty() && P.in_ >= 0) {
        const ssize_t n = ::send(P.in_, outbuf.data(), outbuf.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
        if (n > 0) outbuf.erase(0, static_cast<size_t>(n));
        else if (n < 0 && errno != EAGAIN && errno != EINTR) outbuf.clear();
        if (outbuf.empty()) P.close_stdin();
      }
      ::poll(nullptr, 0, 5);
      P.drain_err();
      char buf[65536];
      while (::read(P.out_, buf, sizeof buf) > 0) {
      }
    }
    P.close_stdin();
    const bool lingered = !P.has_exited();
    P.kill_group();
    P.drain_err();
    task.add_stat("process_exit_code", exit_code_stat(P.wait_status));
    task.add_stat("process_cpu_s", P.cpu_s);
    task.add_stat("protocol_messages", static_cast<double>(messages));
    task.add_cpu_s(P.cpu_s);
    if (lingered) task.add_note(fmt::format("the process did not exit within {:g} s of its answer and was killed", ext.grace_s));
    else if (!(WIFEXITED(P.wait_status) && WEXITSTATUS(P.wait_status) == 0))
      task.add_note("the process " + describe_exit(P.wait_status) + " after its answer" + P.stderr_tail());
    return task.result();
  }

  // No answer. A process that closed its stdout is usually exiting (a crash, an early exit): give
  // it up to 1 s so that the message reports its own exit status, not the kill.
  if (end == End::Exited && closed_only) {
    const auto t_closed = Clock::now();
    while (!P.has_exited() && std::chrono::duration<double>(Clock::now() - t_closed).count() < std::min(1.0, ext.grace_s)) {
      P.drain_err();
      ::poll(nullptr, 0, 5);
    }
    closed_only = !P.has_exited();
  }
  // Stop the process first, then conclude with its exit status and stderr.
  P.close_stdin();
  P.kill_group();
  P.drain_err();
  task.add_stat("process_exit_code", exit_code_stat(P.wait_status));
  task.add_stat("process_cpu_s", P.cpu_s);
  task.add_stat("protocol_messages", static_cast<double>(messages));
  task.add_cpu_s(P.cpu_s);
  const std::string tail = P.stderr_tail();
  switch (end) {
    case End::Deadline:
      return task.abort(SolveStatus::Timeout,
                        stopped ? fmt::format("no final answer within the grace period of {:g} s after the budget ran out; "
                                              "the process was killed after {:.3g} s{}", ext.grace_s, t_end, tail)
                                : fmt::format("no final answer by the time budget of {:g} s + grace {:g} s; the process was "
                                              "killed{}", budget.time_limit_s, ext.grace_s, tail));
    case End::Idle:
      return task.abort(SolveStatus::Timeout, fmt::format("no message for {:g} s (idle timeout, no time budget); the "
                                                          "process was killed{}", ext.idle_timeout_s, tail));
    case End::Protocol:
      return task.abort(SolveStatus::Error, "protocol error: " + why + tail);
    case End::Evaluation:
      return task.abort(SolveStatus::Error, why + tail);
    default:
      return task.abort(SolveStatus::Error, "the process " +
                                                (closed_only ? "closed its stdout (and was killed)" : describe_exit(P.wait_status)) +
                                                " before its final answer ({\"final\": x} or {\"done\": true})" + tail);
  }
}

RunResult execute_external_run(const SuiteInstance& inst, const RunSpec& run, const SuiteSolver& solver,
                               std::uint64_t suite_seed, const ProgressHook& live,
                               const std::function<void()>& on_solve_start) {
  RunResult r;
  r.started = now_utc_iso();
  try {
    const std::string why = not_applicable(run.problem, inst.instance);
    if (!why.empty()) {
      r.status = SolveStatus::Unsupported;
      r.message = why;
      r.finished = now_utc_iso();
      return r;
    }
    TaskSpec t;
    t.instance = std::shared_ptr<const Instance>(std::shared_ptr<const Instance>{}, &inst.instance);  // not owned
    t.instance_source = inst.source;
    t.problem = run.problem;
    t.budget = solver.budget;
    t.seed = run.seed;
    t.repetition = run.repetition;
    t.suite_seed = suite_seed;
    t.key = run.key;
    t.hard_limit_s = solver.hard_limit_s;
    AskTellTask task(t, solver.external.name, solver.external.version);
    if (live) task.set_progress_hook(live);
    if (on_solve_start) on_solve_start();
    r = run_external(task, solver.external);
  } catch (const std::exception& e) {
    r.status = SolveStatus::Error;
    r.message = e.what();
    r.finished = now_utc_iso();
  }
  return r;
}

}  // namespace areabench::runner
