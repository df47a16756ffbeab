#include "areabench/runner/sweep.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <deque>
#include <fmt/format.h>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "areabench/distribute.hpp"
#include "areabench/runner/database.hpp"
#include "areabench/runner/execute.hpp"
#include "areabench/runner/external.hpp"
#include "areabench/runner/mpi.hpp"
#include "areabench/status_line.hpp"

namespace areabench::runner {

namespace {

using Clock = std::chrono::steady_clock;
using json = nlohmann::json;

// Wall time a run may spend building its problem and solver before solve() starts, s.
constexpr double kSetupLimitS = 1800;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct Finished {
  int index;
  RunResult result;
};

// Runs of this process: forked children (isolate) or threads.
class Pool {
 public:
  virtual ~Pool() = default;
  virtual int free_slots() const = 0;
  virtual int active() const = 0;
  virtual void start(int index) = 0;
  // Waits up to timeout_ms for completions.
  virtual std::vector<Finished> poll(int timeout_ms) = 0;
};

struct Job {
  const Suite* suite;
  const std::vector<RunSpec>* runs;
  int rank;
  const Instance& instance(int i) const { return suite->instances[(*runs)[i].instance].instance; }
  const SuiteSolver& solver(int i) const { return suite->solvers[(*runs)[i].solver]; }
};

bool write_all(int fd, const std::string& s) {
  size_t off = 0;
  while (off < s.size()) {
    const ssize_t n = ::write(fd, s.data() + off, s.size() - off);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    off += static_cast<size_t>(n);
  }
  return true;
}

class ForkPool : public Pool {
 public:
  ForkPool(Job job, int slots) : job_(job), slots_(slots) {}
  ~ForkPool() override {
    for (auto& c : children_) {
      kill(c.pid, SIGKILL);
      waitpid(c.pid, nullptr, 0);
      close(c.fd);
    }
  }
  int free_slots() const override { return slots_ - static_cast<int>(children_.size()); }
  int active() const override { return static_cast<int>(children_.size()); }

  void start(int index) override {
    int fds[2];
    if (pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
    std::fflush(nullptr);
    const pid_t parent = getpid();
    const pid_t pid = fork();
    if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
    if (pid == 0) child(index, fds[1], parent);  // never returns
    close(fds[1]);
    fcntl(fds[0], F_SETFL, fcntl(fds[0], F_GETFL) | O_NONBLOCK);
    Child c;
    c.pid = pid;
    c.fd = fds[0];
    c.index = index;
    c.t0 = Clock::now();
    c.hard_limit_s = job_.solver(index).hard_limit_s;
    children_.push_back(std::move(c));
  }

  std::vector<Finished> poll(int timeout_ms) override {
    std::vector<Finished> done;
    if (children_.empty()) return done;
    std::vector<pollfd> pfd;
    for (auto& c : children_) pfd.push_back({c.fd, POLLIN, 0});
    ::poll(pfd.data(), pfd.size(), timeout_ms);
    for (size_t i = 0; i < children_.size();) {
      Child& c = children_[i];
      const bool eof = drain(c);
      // The hard limit counts from the start of solve(): problem set-up (e.g. the TL Jacobian,
      // Eq. 5.30) may take long once and is then cached; it has its own, generous limit.
      const bool over = c.solving ? (c.hard_limit_s > 0 && since(c.t_solve) > c.hard_limit_s) : since(c.t0) > kSetupLimitS;
      if (!eof && !over) {
        ++i;
        continue;
      }
      if (!eof) kill(c.pid, SIGKILL);
      int st = 0;
      rusage ru{};
      wait4(c.pid, &st, 0, &ru);
      drain(c);
      close(c.fd);
      done.push_back({c.index, conclude(c, st, ru, !eof)});
      children_.erase(children_.begin() + static_cast<long>(i));
    }
    return done;
  }

 private:
  struct Child {
    pid_t pid = 0;
    int fd = -1, index = 0;
    Clock::time_point t0, t_solve;
    bool solving = false;
    double hard_limit_s = 0;
    std::string buf, result;
    std::vector<ProgressEvent> progress;
  };

  [[noreturn]] void child(int index, int fd, pid_t parent) {
    prctl(PR_SET_PDEATHSIG, SIGKILL);  // die with the sweep (kill -9 of the runner)
    if (getppid() != parent) _exit(3);
    if (!std::getenv("AREABENCH_RUN_VERBOSE")) {  // solver libraries (Ipopt, ...) print banners
      const int dn = open("/dev/null", O_WRONLY);
      if (dn >= 0) {
        dup2(dn, 1);
        dup2(dn, 2);
        close(dn);
      }
    }
    const RunSpec& r = (*job_.runs)[index];
    const SuiteSolver& sv = job_.solver(index);
    auto live = [fd](const ProgressEvent& e) {
      write_all(fd, fmt::format("P {:.17g} {} {:.17g}\n", e.elapsed_s, e.evaluations, e.best_value));
    };
    RunResult res = sv.is_external()
                        ? execute_external_run(job_.suite->instances[r.instance], r, sv, job_.suite->seed, live,
                                               [fd] { write_all(fd, "S\n"); })
                        : execute_run(job_.instance(index), r.problem, sv.spec, sv.budget, r.seed, live, false,
                                      [fd] { write_all(fd, "S\n"); });
    res.rank = job_.rank;
    res.progress.clear();  // streamed already
    write_all(fd, "R " + result_to_json(res) + "\n");
    close(fd);
    _exit(0);
  }

  // Reads what is available; true at end of file.
  bool drain(Child& c) {
    char buf[65536];
    for (;;) {
      const ssize_t n = ::read(c.fd, buf, sizeof buf);
      if (n > 0) {
        c.buf.append(buf, static_cast<size_t>(n));
        size_t nl;
        while ((nl = c.buf.find('\n')) != std::string::npos) {
          const std::string line = c.buf.substr(0, nl);
          c.buf.erase(0, nl + 1);
          if (line.rfind("P ", 0) == 0) {
            ProgressEvent e;
            if (std::sscanf(line.c_str() + 2, "%lf %lld %lf", &e.elapsed_s, &e.evaluations, &e.best_value) == 3 &&
                (c.progress.size() < 20000 || e.elapsed_s - c.progress.back().elapsed_s >= 1e-3))
              c.progress.push_back(e);
          } else if (line == "S") {
            c.solving = true;
            c.t_solve = Clock::now();
          } else if (line.rfind("R ", 0) == 0) {
            c.result = line.substr(2);
          }
        }
        continue;
      }
      if (n == 0) return true;
      if (errno == EINTR) continue;
      return false;  // EAGAIN: nothing more for now
    }
  }

  RunResult conclude(Child& c, int st, const rusage& ru, bool killed) {
    RunResult r;
    const double cpu = ru.ru_utime.tv_sec + 1e-6 * ru.ru_utime.tv_usec + ru.ru_stime.tv_sec + 1e-6 * ru.ru_stime.tv_usec;
    if (!killed && !c.result.empty()) {
      try {
        r = result_from_json(c.result);
        r.progress = std::move(c.progress);
        return r;
      } catch (const std::exception& e) {
        r.message = e.what();
      }
    }
    r.wall_s = since(c.solving ? c.t_solve : c.t0);
    r.cpu_s = cpu;
    r.rank = job_.rank;
    r.progress = std::move(c.progress);
    if (!r.progress.empty()) r.evaluations = r.progress.back().evaluations;
    r.finished = now_utc_iso();
    std::string msg;
    if (killed) {
      r.status = SolveStatus::Timeout;
      if (c.solving)
        msg = fmt::format("killed at the hard limit of {:.0f} s (the solver overran its time budget); no solution kept",
                          c.hard_limit_s);
      else
        msg = fmt::format("killed after {:.0f} s {}", kSetupLimitS, kSetupKilledNote);
    } else if (WIFSIGNALED(st) && (WTERMSIG(st) == SIGKILL || WTERMSIG(st) == SIGXFSZ)) {
      // Not sent by the runner (that case is `killed` above): the out-of-memory killer, a user,
      // or the file-size limit; the environment's doing, so resume retries it.
      r.status = SolveStatus::Error;
      r.env_error = true;
      msg = fmt::format("run process was killed from outside the runner by signal {} ({}: out of memory, a user, or "
                        "the file-size limit)", WTERMSIG(st), strsignal(WTERMSIG(st)));
    } else if (WIFSIGNALED(st)) {
      r.status = SolveStatus::Error;
      msg = fmt::format("run process died of signal {} ({})", WTERMSIG(st), strsignal(WTERMSIG(st)));
    } else {
      r.status = SolveStatus::Error;
      msg = fmt::format("run process exited with code {} without a result", WIFEXITED(st) ? WEXITSTATUS(st) : -1);
    }
    r.message = msg + (r.message.empty() ? "" : ": " + r.message);
    return r;
  }

  Job job_;
  int slots_;
  std::vector<Child> children_;
};

class ThreadPool : public Pool {
 public:
  ThreadPool(Job job, int slots) : job_(job), slots_(slots) {}
  ~ThreadPool() override {
    for (auto& [i, t] : threads_) t.join();
  }
  int free_slots() const override { return slots_ - running_; }
  int active() const override { return running_; }
  void start(int index) override {
    ++running_;
    threads_.emplace(index, std::thread([this, index] {
      const RunSpec& r = (*job_.runs)[index];
      const SuiteSolver& sv = job_.solver(index);
      RunResult res = sv.is_external() ? execute_external_run(job_.suite->instances[r.instance], r, sv, job_.suite->seed, {})
                                       : execute_run(job_.instance(index), r.problem, sv.spec, sv.budget, r.seed, {}, true);
      res.rank = job_.rank;
      std::lock_guard<std::mutex> g(m_);
      done_.push_back({index, std::move(res)});
      cv_.notify_all();
    }));
  }
  std::vector<Finished> poll(int timeout_ms) override {
    std::vector<Finished> out;
    {
      std::unique_lock<std::mutex> g(m_);
      cv_.wait_for(g, std::chrono::milliseconds(timeout_ms), [&] { return !done_.empty(); });
      out.swap(done_);
    }
    for (auto& f : out) {
      auto it = threads_.find(f.index);
      it->second.join();
      threads_.erase(it);
      --running_;
    }
    return out;
  }

 private:
  Job job_;
  int slots_, running_ = 0;
  std::map<int, std::thread> threads_;
  std::mutex m_;
  std::condition_variable cv_;
  std::vector<Finished> done_;
};

// Progress of the sweep: a bar (areabench/status_line.hpp) on a terminal, plain heartbeat lines
// on a TERM=dumb terminal, and one line per finished run wherever there is no bar (failures also
// above the bar).
class Progress {
 public:
  Progress(std::ostream& out, ProgressMode mode, int total, int todo)
      : out_(out), bar_(mode == ProgressMode::Bar), total_(total), todo_(todo),
        status_("", mode == ProgressMode::Bar ? ProgressMode::Bar : ProgressMode::Off, 0, &out) {}
  void started(const std::string& what) {
    current_ = what;
    draw();
  }
  void finished(int done_total, const std::string& what, const RunResult& r) {
    done_total_ = done_total;
    ++done_now_;
    const bool failed =
        r.status == SolveStatus::Error || r.status == SolveStatus::Invalid;
    if (bar_ && !failed) {
      draw();
      return;
    }
    const std::string v = r.has_value() ? fmt::format(" {:.6g} {}", r.value(), r.unit) : std::string();
    const std::string line =
        fmt::format("[{:>{}}/{}] {}: {}{}, {:.3f} s, {} evaluations{}{}", done_total_, width(), total_, what,
                    status_text(r.status, r.env_error), v, r.wall_s, r.evaluations, r.message.empty() ? "" : " - ", r.message.substr(0, 160));
    if (bar_) status_.note(line);  // failures stay visible above the bar
    else out_ << line << "\n" << std::flush;
    draw();
  }
  void tick() {}  // the status line's ticker redraws the elapsed time
  void close() { status_.close(); }
  void set_done(int d) { done_total_ = d; }

 private:
  int width() const { return static_cast<int>(std::to_string(total_).size()); }
  void draw() {
    if (!bar_) return;
    const double el = since(t0_);
    const double eta = done_now_ > 0 ? el / done_now_ * (todo_ - done_now_) : std::nan("");
    const int W = 30;
    const int fill = total_ > 0 ? W * done_total_ / total_ : W;
    std::string b(static_cast<size_t>(fill), '#');
    b.append(static_cast<size_t>(W - fill), '.');
    status_.update(fmt::format("[{}] {}/{}  ETA {}  {}", b, done_total_, total_, format_duration(eta), current_.substr(0, 60)));
  }
  std::ostream& out_;
  bool bar_;
  int total_, todo_, done_total_ = 0, done_now_ = 0;
  std::string current_;
  Clock::time_point t0_ = Clock::now();
  StatusLine status_;
};

std::string describe(const Suite& s, const RunSpec& r) {
  return s.instances[r.instance].instance.name + " " + r.problem + " " + s.solvers[r.solver].spec + " #" +
         std::to_string(r.repetition);
}

void worker_loop(const Suite& suite, const std::vector<RunSpec>& runs, const SweepOptions& o, int rank) {
  Job job{&suite, &runs, rank};
  std::unique_ptr<Pool> pool;
  if (o.isolate) pool = std::make_unique<ForkPool>(job, 1);
  else pool = std::make_unique<ThreadPool>(job, 1);
  for (;;) {
    const int index = mpi::recv_task();
    if (index < 0) break;
    pool->start(index);
    std::vector<Finished> f;
    while (f.empty()) f = pool->poll(200);
    mpi::send_result(index, result_to_json(f.front().result));
  }
}

// --distribute truths, ranks > 0: every run rank 0 sends is run here too, in lockstep, its
// Monte-Carlo loops split (the result is rank 0's to record).
void study_worker_loop(const Suite& suite, const std::vector<RunSpec>& runs, const mpi::World& world) {
  Job job{&suite, &runs, world.rank};
  for (;;) {
    const int index = mpi::recv_task();
    if (index < 0) break;
    const RunSpec& r = runs[index];
    mpi::DistributionScope scope(world);
    execute_run(job.instance(index), r.problem, job.solver(index).spec, job.solver(index).budget, r.seed, {}, true,
                [] { dist::sync(); });
  }
}

}  // namespace

SweepSummary run_suite(const Suite& suite, const SweepOptions& o) {
  const auto t0 = Clock::now();
  const mpi::World world = mpi::start();
  const std::vector<RunSpec> runs = expand_runs(suite);
  SweepSummary sum;
  sum.ranks = world.size;
  sum.total = static_cast<int>(runs.size());
  const bool study = o.distribute_truths && world.size > 1;
  if (world.rank != 0) {
    sum.root = false;
    if (study) study_worker_loop(suite, runs, world);
    else worker_loop(suite, runs, o, world.rank);
    mpi::barrier();
    mpi::stop();
    return sum;
  }
  std::ostream& log = o.log ? *o.log : std::cerr;
  const int jobs = std::max(1, o.jobs);
  std::vector<int> pending;
  std::vector<Database::RunIds> ids(runs.size());
  std::unique_ptr<Database> db;
  try {
    db = std::make_unique<Database>(o.db_path);
    const auto recorded = db->recorded_runs();
    std::vector<long long> inst_id(suite.instances.size()), solver_id(suite.solvers.size());
    for (size_t i = 0; i < suite.instances.size(); ++i) inst_id[i] = db->ensure_instance(suite.instances[i]);
    for (size_t k = 0; k < suite.solvers.size(); ++k) solver_id[k] = db->ensure_solver(suite.solvers[k].spec);
    for (size_t i = 0; i < runs.size(); ++i) {
      ids[i] = {sum.experiment_id, inst_id[runs[i].instance], solver_id[runs[i].solver]};
      const auto it = recorded.find(runs[i].key);
      if (it == recorded.end()) {
        pending.push_back(static_cast<int>(i));
      } else if (should_retry(it->second.first, it->second.second, o.retry)) {
        pending.push_back(static_cast<int>(i));
        ++sum.retried[it->second.first];
      } else {
        ++sum.skipped;
      }
    }
    // The experiment row is written with the first recorded run (a process that finds every run
    // done or claimed by another one leaves no empty experiment).
  } catch (...) {
    for (int w = 1; w < world.size; ++w) mpi::send_task(w, -1);
    mpi::barrier();
    mpi::stop();
    throw;
  }

  // A bar only on std::cerr (the mode is about stderr); every other case logs a line per run.
  const ProgressMode mode = o.progress == 1                        ? ProgressMode::Bar
                            : o.progress < 0 && &log == &std::cerr ? progress_mode()
                                                                   : ProgressMode::Lines;
  Progress prog(log, mode, sum.total, static_cast<int>(pending.size()));
  std::string retried;
  for (const auto& [status, n] : sum.retried) retried += fmt::format("{}{} {}", retried.empty() ? "" : ", ", n, status);
  log << "suite " << suite.name << ": " << sum.total << " runs, " << sum.skipped << " already in " << o.db_path
      << ", " << pending.size() << " to do (" << (retried.empty() ? "" : "retried: " + retried + "; ") << jobs << " local job" << (jobs > 1 ? "s" : "")
      << (world.size > 1 ? ", " + std::to_string(world.size - 1) + " MPI worker ranks" : std::string()) << ")\n";
  prog.set_done(sum.skipped);

  Job job{&suite, &runs, 0};
  std::unique_ptr<Pool> pool;
  if (o.isolate) pool = std::make_unique<ForkPool>(job, jobs);
  else pool = std::make_unique<ThreadPool>(job, jobs);

  size_t next = 0;
  int done_total = sum.skipped;
  int remote_active = 0;
  // Next pending run this process claims in the database, -1 when none is left; runs finished or
  // claimed by another `areabench run` on the same database are skipped.
  auto next_claimed = [&]() -> int {
    while (next < pending.size()) {
      const int index = pending[next++];
      if (db->claim(runs[index].key, o.retry)) return index;
      ++sum.skipped;
      prog.set_done(++done_total);
    }
    return -1;
  };
  auto record = [&](int index, const RunResult& r) {
    if (sum.experiment_id == 0) sum.experiment_id = db->add_experiment(current_context(), suite, jobs, world.size);
    ids[index].experiment = sum.experiment_id;
    if (!db->insert_run(ids[index], runs[index], suite.solvers[runs[index].solver], r, o.retry))
      log << "run " << runs[index].key << " was recorded by another process first; this result is dropped\n";
    ++sum.executed;
    ++sum.statuses[status_text(r.status, r.env_error)];
    prog.finished(++done_total, describe(suite, runs[index]), r);
  };
  if (study) {
    // One run at a time on every rank (external solvers on rank 0 alone, undistributed).
    for (int index = next_claimed(); index >= 0; index = next_claimed()) {
      const RunSpec& r = runs[index];
      const SuiteSolver& sv = suite.solvers[r.solver];
      RunResult res;
      if (sv.is_external()) {
        prog.started(describe(suite, r));
        res = execute_external_run(suite.instances[r.instance], r, sv, suite.seed, {});
      } else {
        prog.started(describe(suite, r) + " (" + std::to_string(world.size) + " ranks)");
        for (int w = 1; w < world.size; ++w) mpi::send_task(w, index);
        mpi::DistributionScope scope(world);
        dist::reset_counters();
        res = execute_run(job.instance(index), r.problem, sv.spec, sv.budget, r.seed, {}, true, [] { dist::sync(); });
        const dist::Counters c = dist::counters();
        if (mode != ProgressMode::Bar)
          log << "run " << r.key << ": " << c.loops << " Monte-Carlo loops over " << world.size << " ranks, rank 0 computed "
              << c.local_jobs << " of " << c.jobs << " jobs\n";
      }
      res.rank = 0;
      record(index, res);
    }
    for (int w = 1; w < world.size; ++w) mpi::send_task(w, -1);
    prog.close();
    mpi::barrier();
    mpi::stop();
    sum.wall_s = since(t0);
    return sum;
  }
  // Workers first get one run each; each result earns the next.
  for (int w = 1; w < world.size; ++w) {
    const int index = next_claimed();
    if (index >= 0) {
      prog.started(describe(suite, runs[index]) + " (rank " + std::to_string(w) + ")");
      mpi::send_task(w, index);
      ++remote_active;
    } else {
      mpi::send_task(w, -1);
    }
  }
  while (next < pending.size() || pool->active() > 0 || remote_active > 0) {
    while (pool->free_slots() > 0 && next < pending.size()) {
      const int index = next_claimed();
      if (index < 0) break;
      prog.started(describe(suite, runs[index]));
      pool->start(index);
    }
    for (auto& f : pool->poll(world.size > 1 ? 10 : 200)) record(f.index, f.result);
    int src = 0, index = 0;
    std::string payload;
    while (remote_active > 0 && mpi::poll_result(src, index, payload)) {
      record(index, result_from_json(payload));
      const int again = next_claimed();
      if (again >= 0) {
        prog.started(describe(suite, runs[again]) + " (rank " + std::to_string(src) + ")");
        mpi::send_task(src, again);
      } else {
        mpi::send_task(src, -1);
        --remote_active;
      }
    }
    prog.tick();
  }
  prog.close();
  mpi::barrier();
  mpi::stop();
  sum.wall_s = since(t0);
  return sum;
}

}  // namespace areabench::runner
