#pragma once
// Progress of a long command on stderr, one mechanism for every subcommand (`run`, `sweep`,
// `solve`, `evaluate`, `import`, `report`, `generate`, `tl`).
//
// Mode (progress_mode()): AREABENCH_PROGRESS=off|lines|bar|auto; auto (default, or any other
// value) is Bar when stderr is a terminal whose TERM is not "dumb", Lines on a terminal with
// TERM=dumb (plain lines, no carriage return or escape code), Off when stderr is a pipe or file.
// Bar redraws one line ("\r" + text + ESC[K); Lines prints the latest text at most every
// kLineIntervalS; notes are permanent lines in both. Nothing is drawn before `delay_s` has
// passed, so a quick command stays silent; a ticker thread redraws the elapsed time while the
// command works in one long call. Thread-safe.
#include <condition_variable>
#include <iosfwd>
#include <mutex>
#include <string>
#include <thread>

namespace areabench {

enum class ProgressMode { Off, Lines, Bar };
ProgressMode progress_mode();                 // for std::cerr, as above
std::string format_duration(double seconds);  // "1m05s", "2h03m", "--" for NaN / negative

class StatusLine {
 public:
  static constexpr double kLineIntervalS = 5;
  StatusLine(std::string label, ProgressMode mode, double delay_s = 1.0, std::ostream* out = nullptr);
  explicit StatusLine(std::string label, double delay_s = 1.0) : StatusLine(std::move(label), progress_mode(), delay_s) {}
  ~StatusLine();
  StatusLine(const StatusLine&) = delete;
  StatusLine& operator=(const StatusLine&) = delete;

  ProgressMode mode() const { return mode_; }
  // The current state ("instance 2/7 mb06-b5: solver ga"); redrawn now if due.
  void update(const std::string& text);
  // A permanent line (a failure, a finished step); shown at once in Bar and Lines mode.
  void note(const std::string& line);
  // Erases the bar (before the command prints on a terminal shared with stdout); the next
  // update or tick draws it again.
  void clear();
  // Ends the display (erases the bar; the ticker stops). Called by the destructor.
  void close();

 private:
  void draw_locked(bool force);
  void ticker();
  std::string label_;
  ProgressMode mode_;
  double delay_s_;
  std::ostream& out_;
  std::string text_;
  double t0_ = 0, last_line_ = -1e300;
  bool drawn_ = false, closed_ = false;
  std::mutex m_;
  std::condition_variable cv_;
  std::thread ticker_;
};

}  // namespace areabench
