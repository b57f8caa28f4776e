#include "progress.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>

namespace pipeline {
inline namespace v0 {

using Clock = std::chrono::steady_clock;

ProgressBoard::ProgressBoard(bool interactive, std::chrono::milliseconds period)
    : interactive_(interactive), period_(period), thread_([this] { loop(); }) {}

ProgressBoard::~ProgressBoard() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    clear_locked();
  }
  wake_.notify_all();
  thread_.join();
}

void ProgressBoard::start(const std::string& stage) {
  std::lock_guard<std::mutex> lock(mutex_);
  running_[stage] = Entry{Clock::now(), Clock::now(), -1, {}, EtaEstimator()};
}

void ProgressBoard::update(const std::string& stage, double fraction, std::string note) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = running_.find(stage);
  if (it == running_.end()) return;
  it->second.fraction = std::min(1.0, std::max(0.0, fraction));
  it->second.note = std::move(note);
  it->second.eta.observe(std::chrono::duration<double>(Clock::now() - it->second.started).count(), it->second.fraction);
}

void ProgressBoard::finish(const std::string& stage) {
  std::lock_guard<std::mutex> lock(mutex_);
  running_.erase(stage);
  if (interactive_) {
    clear_locked();
    draw_locked();
  }
}

void ProgressBoard::write_line(const std::string& line) {
  std::lock_guard<std::mutex> lock(mutex_);
  clear_locked();
  std::fputs(line.c_str(), stderr);
  if (interactive_) draw_locked();
}

void ProgressBoard::clear_locked() {
  if (drawn_) std::fputs("\r\033[K", stderr);
  drawn_ = false;
}

// " ETA 1m20s", or " ETA ~1m20s" while the estimate is a guess.
static std::string eta_text(const EtaEstimator& eta, double elapsed) {
  const auto remaining = eta.remaining(elapsed);
  if (!remaining) return "";
  const char* guess = eta.is_guess() ? "~" : "";
  if (*remaining < 60) return fmt::format(" ETA {}{:.0f}s", guess, *remaining);
  return fmt::format(" ETA {}{:.0f}m{:02.0f}s", guess, std::floor(*remaining / 60), std::fmod(*remaining, 60.0));
}

void ProgressBoard::draw_locked() {
  std::string line;
  const auto now = Clock::now();
  for (const auto& [stage, e] : running_) {
    if (e.fraction < 0) continue;
    const double elapsed = std::chrono::duration<double>(now - e.started).count();
    const int filled = static_cast<int>(e.fraction * 20);
    line += fmt::format("{}{} [{}{}] {:3.0f}%{}{}", line.empty() ? "" : "  ", stage, std::string(static_cast<size_t>(filled), '#'),
                        std::string(static_cast<size_t>(20 - filled), '.'), e.fraction * 100, eta_text(e.eta, elapsed),
                        e.note.empty() ? "" : " " + e.note);
  }
  if (line.empty()) return;
  std::fputs(line.c_str(), stderr);
  std::fflush(stderr);
  drawn_ = true;
}

void ProgressBoard::loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stop_) {
    wake_.wait_for(lock, interactive_ ? std::chrono::milliseconds(200) : period_);
    if (stop_) break;
    if (interactive_) {
      clear_locked();
      draw_locked();
      continue;
    }
    const auto now = Clock::now();
    for (auto& [stage, e] : running_) {
      if (e.fraction < 0 || now - e.last_printed < period_) continue;
      e.last_printed = now;
      const double elapsed = std::chrono::duration<double>(now - e.started).count();
      std::fputs(fmt::format("[progress] {}: {:.0f}%{}{}\n", stage, e.fraction * 100, eta_text(e.eta, elapsed),
                             e.note.empty() ? "" : " (" + e.note + ")")
                     .c_str(),
                 stderr);
    }
  }
}

void ConsoleSink::sink_it_(const spdlog::details::log_msg& msg) {
  spdlog::memory_buf_t formatted;
  formatter_->format(msg, formatted);
  board_->write_line(fmt::to_string(formatted));
}

}  // namespace v0
}  // namespace pipeline
