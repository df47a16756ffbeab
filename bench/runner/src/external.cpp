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

namespace {

Clock::duration seconds(double s) { return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s)); }

// One conversation with a started solver process (docs/protocol/README.md): the problem line out,
// then its lines in, each answered, until it answers, exits, breaks the protocol or runs past a
// deadline. Never throws; every end becomes the task's result.
class Conversation {
 public:
  Conversation(AskTellTask& task, const ExternalSolver& ext, Process& P, std::string problem_line)
      : task_(task), ext_(ext), P_(P), budget_(task.spec().budget), outbuf_(std::move(problem_line)) {
    // The task's clock (started before the process): the budget counts the start-up.
    t_start_ = Clock::now() - seconds(task.elapsed_s());
    timed_ = std::isfinite(budget_.time_limit_s);
    // Deadlines: the time budget plus grace; grace after the budget ran out; idle without time budget.
    deadline_ = timed_ ? t_start_ + seconds(budget_.time_limit_s + ext.grace_s) : Clock::time_point::max();
    last_msg_ = Clock::now();
  }

  const RunResult& run() {
    while (end_ == End::None) step();
    const double t_end = std::chrono::duration<double>(Clock::now() - t_start_).count();
    return end_ == End::Answer ? finish_with_answer() : finish_without_answer(t_end);
  }

 private:
  enum class End { None, Answer, Exited, Protocol, Deadline, Idle, Evaluation };

  bool fail(End e, std::string why) {
    end_ = e;
    why_ = std::move(why);
    return false;
  }
  void reply(const json& j) { outbuf_ += j.dump() + "\n"; }
  // The final answer is due within grace_s from now.
  void grace_from_now() { deadline_ = std::min(deadline_, Clock::now() + seconds(ext_.grace_s)); }
  void stop_now(const std::string& reason) {
    if (!stopped_) grace_from_now();
    stopped_ = true;
    reply({{"type", "stop"}, {"reason", reason}, {"evaluations", task_.evaluations()}});
  }

  // One line from the process; false ends the conversation.
  bool handle(const std::string& line) {
    ++messages_;
    json m;
    try {
      m = json::parse(line);
    } catch (const json::exception& e) {
      return fail(End::Protocol, fmt::format("line {} is not JSON ({}): '{}'", messages_, e.what(), excerpt(line)));
    }
    const int verbs = m.is_object() ? static_cast<int>(m.count("evaluate") + m.count("final") + m.count("done")) : 0;
    if (verbs != 1)
      return fail(End::Protocol,
                  fmt::format("line {} is not a protocol message (expected an object with one of \"evaluate\", \"final\", "
                              "\"done\"): '{}'",
                              messages_, excerpt(line)));
    for (const auto& [k, v] : m.items())
      if (k != "evaluate" && k != "final" && k != "done" && k != "objectives")
        return fail(End::Protocol, fmt::format("line {}: unknown key \"{}\" (protocol version {})", messages_, excerpt(k, 40),
                                               kExternalProtocolVersion));
    if (m.contains("done")) {
      end_ = End::Answer;
      return false;
    }
    std::vector<double> x;
    if (m.contains("final")) {
      if (!read_vector(m["final"], x))
        return fail(End::Protocol,
                    fmt::format("line {}: \"final\" must be an array of finite numbers: '{}'", messages_, excerpt(line)));
      final_ = task_.to_solution(x);
      end_ = End::Answer;
      return false;
    }
    if (!read_vector(m["evaluate"], x))
      return fail(End::Protocol,
                  fmt::format("line {}: \"evaluate\" must be an array of finite numbers: '{}'", messages_, excerpt(line)));
    return evaluate(m, x, line);
  }

  // {"evaluate": x}: scored by the task (budget, shared objective), answered with a value line.
  bool evaluate(const json& m, const std::vector<double>& x, const std::string& line) {
    if (stopped_ || task_.budget_exhausted()) {
      stop_now(task_.evaluations_left() == 0 ? "evaluation budget exhausted" : "time budget exhausted");
      return true;
    }
    if (m.contains("objectives") && !m["objectives"].is_boolean())
      return fail(End::Protocol,
                  fmt::format("line {}: \"objectives\" must be true or false: '{}'", messages_, excerpt(line)));
    const bool with_obj = m.value("objectives", false);
    const Evaluation e = task_.evaluate(task_.to_solution(x), with_obj);
    if (e.status == EvalStatus::OverBudget) {
      stop_now(e.message);
      return true;
    }
    if (e.status == EvalStatus::Error) return fail(End::Evaluation, e.message);
    json r = {{"type", "value"},
              {"feasible", e.status == EvalStatus::Ok},
              {"value", e.status == EvalStatus::Ok ? json(e.value) : json(nullptr)},
              {"evaluations", e.evaluations},
              {"evaluations_left", e.evaluations_left >= 0 ? json(e.evaluations_left) : json(nullptr)},
              {"time_left_s", num_or_null(e.time_left_s)},
              {"best", task_.has_best() ? json(task_.best_value()) : json(nullptr)},
              {"improved", e.improved},
              {"budget_exhausted", e.budget_exhausted}};
    if (e.status == EvalStatus::Infeasible) r["message"] = e.message;
    if (with_obj && e.status == EvalStatus::Ok) r["objectives"] = objectives_object(e.objectives);
    reply(r);
    if (e.budget_exhausted && !stopped_) {
      stopped_ = true;  // the reply says so; the final answer is due within grace_s
      grace_from_now();
    }
    return true;
  }

  // Write what is pending (non-blocking; a process that does not read cannot stall us).
  void write_pending() {
    while (!outbuf_.empty() && P_.in_ >= 0) {
      const ssize_t n = ::send(P_.in_, outbuf_.data(), outbuf_.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
      if (n > 0) {
        outbuf_.erase(0, static_cast<size_t>(n));
        continue;
      }
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && (errno == EPIPE || errno == ECONNRESET)) {
        outbuf_.clear();  // it closed its stdin; its exit or its next line decides
        P_.close_stdin();
      }
      break;
    }
  }

  // Wake at the deadline, and at least every 50 ms to notice an exit whose stdout stays open
  // (a grandchild holding it); then read what stdout has.
  void wait_and_read(Clock::time_point now) {
    double wait_s = 0.05;
    if (deadline_ != Clock::time_point::max()) wait_s = std::min(wait_s, std::chrono::duration<double>(deadline_ - now).count());
    pollfd pfd[3] = {{P_.out_, POLLIN, 0}, {P_.err_, POLLIN, 0}, {P_.in_, static_cast<short>(outbuf_.empty() ? 0 : POLLOUT), 0}};
    const int nfds = P_.in_ >= 0 && !outbuf_.empty() ? 3 : 2;
    ::poll(pfd, static_cast<nfds_t>(nfds), std::max(0, static_cast<int>(std::ceil(wait_s * 1000))));
    P_.drain_err();
    char buf[65536];
    for (;;) {
      const ssize_t n = out_eof_ ? 0 : ::read(P_.out_, buf, sizeof buf);
      if (n > 0) {
        inbuf_.append(buf, static_cast<size_t>(n));
        last_msg_ = Clock::now();
        continue;
      }
      if (n < 0 && errno == EINTR) continue;
      if (n == 0) out_eof_ = true;
      break;
    }
  }

  // Every complete line of stdout is a message.
  void take_lines() {
    size_t pos = 0, nl;
    while (end_ == End::None && (nl = inbuf_.find('\n', pos)) != std::string::npos) {
      std::string line = inbuf_.substr(pos, nl - pos);
      pos = nl + 1;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.find_first_not_of(" \t") == std::string::npos) continue;
      if (!handle(line)) break;
    }
    inbuf_.erase(0, pos);
  }

  void step() {
    write_pending();
    const auto now = Clock::now();
    if (now >= deadline_) {
      end_ = End::Deadline;
      return;
    }
    if (!timed_ && !stopped_ && std::chrono::duration<double>(now - last_msg_).count() > ext_.idle_timeout_s) {
      end_ = End::Idle;
      return;
    }
    wait_and_read(now);
    take_lines();
    if (end_ != End::None) return;
    if (inbuf_.size() > kMaxLineBytes) {
      fail(End::Protocol,
           fmt::format("a line longer than {} MiB without a newline: '{}'", kMaxLineBytes >> 20, excerpt(inbuf_)));
      return;
    }
    if (out_eof_ || P_.has_exited()) {
      closed_only_ = !P_.has_exited();
      // A last unterminated line still counts.
      if (!inbuf_.empty() && inbuf_.find_first_not_of(" \t\r") != std::string::npos && handle(inbuf_) && end_ == End::None)
        end_ = End::Exited;
      if (end_ == End::None) end_ = End::Exited;
      inbuf_.clear();
    }
  }

  void record_process() {
    task_.add_stat("process_exit_code", exit_code_stat(P_.wait_status));
    task_.add_stat("process_cpu_s", P_.cpu_s);
    task_.add_stat("protocol_messages", static_cast<double>(messages_));
    task_.add_cpu_s(P_.cpu_s);
  }

  // The final result goes back to the process before it is let go (within grace_s).
  const RunResult& finish_with_answer() {
    task_.finish(final_);
    const RunResult& r = task_.result();
    json res = {{"type", "result"},
                {"status", to_string(r.status)},
                {"message", r.message},
                {"value", r.has_value() ? json(r.value()) : json(nullptr)},
                {"evaluations", r.evaluations},
                {"objectives", objectives_object(r.objectives)}};
    outbuf_ += res.dump() + "\n";
    const auto t_bye = Clock::now();
    while (!P_.has_exited() && std::chrono::duration<double>(Clock::now() - t_bye).count() < ext_.grace_s) {
      if (!outbuf_.empty() && P_.in_ >= 0) {
        const ssize_t n = ::send(P_.in_, outbuf_.data(), outbuf_.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
        if (n > 0)
          outbuf_.erase(0, static_cast<size_t>(n));
        else if (n < 0 && errno != EAGAIN && errno != EINTR)
          outbuf_.clear();
        if (outbuf_.empty()) P_.close_stdin();
      }
      ::poll(nullptr, 0, 5);
      P_.drain_err();
      char buf[65536];
      while (::read(P_.out_, buf, sizeof buf) > 0) {
      }
    }
    P_.close_stdin();
    const bool lingered = !P_.has_exited();
    P_.kill_group();
    P_.drain_err();
    record_process();
    if (lingered)
      task_.add_note(fmt::format("the process did not exit within {:g} s of its answer and was killed", ext_.grace_s));
    else if (!(WIFEXITED(P_.wait_status) && WEXITSTATUS(P_.wait_status) == 0))
      task_.add_note("the process " + describe_exit(P_.wait_status) + " after its answer" + P_.stderr_tail());
    return task_.result();
  }

  // No answer: stop the process first, then conclude with its exit status and stderr.
  const RunResult& finish_without_answer(double t_end) {
    // A process that closed its stdout is usually exiting (a crash, an early exit): give it up to
    // 1 s so that the message reports its own exit status, not the kill.
    if (end_ == End::Exited && closed_only_) {
      const auto t_closed = Clock::now();
      while (!P_.has_exited() && std::chrono::duration<double>(Clock::now() - t_closed).count() < std::min(1.0, ext_.grace_s)) {
        P_.drain_err();
        ::poll(nullptr, 0, 5);
      }
      closed_only_ = !P_.has_exited();
    }
    P_.close_stdin();
    P_.kill_group();
    P_.drain_err();
    record_process();
    const std::string tail = P_.stderr_tail();
    switch (end_) {
      case End::Deadline:
        return task_.abort(SolveStatus::Timeout,
                           stopped_ ? fmt::format("no final answer within the grace period of {:g} s after the budget ran out; "
                                                  "the process was killed after {:.3g} s{}",
                                                  ext_.grace_s, t_end, tail)
                                    : fmt::format("no final answer by the time budget of {:g} s + grace {:g} s; the process was "
                                                  "killed{}",
                                                  budget_.time_limit_s, ext_.grace_s, tail));
      case End::Idle:
        return task_.abort(SolveStatus::Timeout, fmt::format("no message for {:g} s (idle timeout, no time budget); the "
                                                             "process was killed{}",
                                                             ext_.idle_timeout_s, tail));
      case End::Protocol:
        return task_.abort(SolveStatus::Error, "protocol error: " + why_ + tail);
      case End::Evaluation:
        return task_.abort(SolveStatus::Error, why_ + tail);
      default:
        return task_.abort(SolveStatus::Error,
                           "the process " + (closed_only_ ? "closed its stdout (and was killed)" : describe_exit(P_.wait_status)) +
                               " before its final answer ({\"final\": x} or {\"done\": true})" + tail);
    }
  }

  AskTellTask& task_;
  const ExternalSolver& ext_;
  Process& P_;
  const Budget& budget_;
  Clock::time_point t_start_, deadline_, last_msg_;
  bool timed_ = false;
  bool stopped_ = false;  // the budget ran out: the next answer must be final/done
  bool out_eof_ = false, closed_only_ = false;
  std::string outbuf_, inbuf_;
  long long messages_ = 0;
  End end_ = End::None;
  std::string why_;
  std::optional<Solution> final_;
};

}  // namespace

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
  return Conversation(task, ext, *proc, std::move(problem_line)).run();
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
