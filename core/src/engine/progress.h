// The progress display: a bar with ETA per running stage on a terminal, plain periodic lines
// otherwise (CI logs), and a console log sink that never garbles the bar.
#pragma once

#include "eta.h"

#include <spdlog/sinks/base_sink.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

namespace pipeline {
inline namespace v0 {

class ProgressBoard {
 public:
  // `interactive`: draw a bar on stderr; otherwise print a line per stage at most every `period`.
  ProgressBoard(bool interactive, std::chrono::milliseconds period);
  ~ProgressBoard();
  ProgressBoard(const ProgressBoard&) = delete;
  ProgressBoard& operator=(const ProgressBoard&) = delete;

  void start(const std::string& stage);
  void update(const std::string& stage, double fraction, std::string note);
  void finish(const std::string& stage);

  // Writes a log line, clearing and redrawing the bar around it.
  void write_line(const std::string& line);

 private:
  struct Entry {
    std::chrono::steady_clock::time_point started;
    std::chrono::steady_clock::time_point last_printed;
    double fraction = -1;
    std::string note;
    EtaEstimator eta;
  };
  void loop();
  void draw_locked();
  void clear_locked();

  bool interactive_;
  std::chrono::milliseconds period_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::map<std::string, Entry> running_;
  bool drawn_ = false;
  bool stop_ = false;
  std::thread thread_;
};

// spdlog sink for the terminal that goes through the progress board.
class ConsoleSink : public spdlog::sinks::base_sink<std::mutex> {
 public:
  explicit ConsoleSink(std::shared_ptr<ProgressBoard> board) : board_(std::move(board)) {}

 protected:
  void sink_it_(const spdlog::details::log_msg& msg) override;
  void flush_() override {}

 private:
  std::shared_ptr<ProgressBoard> board_;
};

}  // namespace v0
}  // namespace pipeline
