#include "areabench/status_line.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fmt/format.h>
#include <iostream>

namespace areabench {

namespace {
double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
}  // namespace

ProgressMode progress_mode() {
  const char* env = std::getenv("AREABENCH_PROGRESS");
  const std::string v = env ? env : "";
  if (v == "off") return ProgressMode::Off;
  if (v == "lines") return ProgressMode::Lines;
  if (v == "bar") return ProgressMode::Bar;
  if (!isatty(2)) return ProgressMode::Off;
  const char* term = std::getenv("TERM");
  if (term && std::strcmp(term, "dumb") == 0) return ProgressMode::Lines;
  return ProgressMode::Bar;
}

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "--";
  const long t = std::lround(s);
  if (t >= 3600) return fmt::format("{}h{:02}m", t / 3600, (t / 60) % 60);
  return fmt::format("{}m{:02}s", t / 60, t % 60);
}

StatusLine::StatusLine(std::string label, ProgressMode mode, double delay_s, std::ostream* out)
    : label_(std::move(label)), mode_(mode), delay_s_(delay_s), out_(out ? *out : std::cerr), t0_(now_s()) {
  if (mode_ != ProgressMode::Off) ticker_ = std::thread([this] { ticker(); });
}

StatusLine::~StatusLine() { close(); }

void StatusLine::update(const std::string& text) {
  std::lock_guard<std::mutex> g(m_);
  text_ = text;
  draw_locked(false);
}

void StatusLine::note(const std::string& line) {
  std::lock_guard<std::mutex> g(m_);
  if (mode_ == ProgressMode::Off || closed_) return;
  if (mode_ == ProgressMode::Bar) {
    out_ << "\r" << line << "\033[K\n";
    drawn_ = false;
    draw_locked(true);
  } else {
    out_ << line << "\n" << std::flush;
  }
}

void StatusLine::clear() {
  std::lock_guard<std::mutex> g(m_);
  if (mode_ == ProgressMode::Bar && drawn_) out_ << "\r\033[K" << std::flush;
  drawn_ = false;
}

void StatusLine::close() {
  {
    std::lock_guard<std::mutex> g(m_);
    if (closed_) return;
    closed_ = true;
    if (mode_ == ProgressMode::Bar && drawn_) out_ << "\r\033[K" << std::flush;
    drawn_ = false;
  }
  cv_.notify_all();
  if (ticker_.joinable()) ticker_.join();
}

void StatusLine::draw_locked(bool force) {
  if (mode_ == ProgressMode::Off || closed_) return;
  const double t = now_s(), el = t - t0_;
  if (el < delay_s_) return;
  std::string line = label_;
  if (!text_.empty()) line += (line.empty() ? "" : ": ") + text_;
  line += "  (" + format_duration(el) + ")";
  if (mode_ == ProgressMode::Bar) {
    out_ << "\r" << line.substr(0, 160) << "\033[K" << std::flush;
    drawn_ = true;
  } else if (force || t - last_line_ >= kLineIntervalS) {
    out_ << line << "\n" << std::flush;
    last_line_ = t;
  }
}

void StatusLine::ticker() {
  std::unique_lock<std::mutex> g(m_);
  // Bar: the elapsed time moves every half second; Lines: draw_locked prints every kLineIntervalS.
  while (!closed_) {
    cv_.wait_for(g, std::chrono::milliseconds(500));
    if (!closed_) draw_locked(false);
  }
}

}  // namespace areabench
