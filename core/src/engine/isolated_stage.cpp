#include "isolated_stage.h"

#include "report_html.h"
#include "value_files.h"

#include <pipe/error.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <spdlog/logger.h>
#include <spdlog/sinks/base_sink.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <new>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

namespace pipeline {
inline namespace v0 {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

// The pipe carries frames: a kind ('L' a log line, 'R' the result as JSON), the log level, the
// payload's length (4 bytes, native order: both ends are this program) and the payload.
constexpr char kLog = 'L', kResult = 'R';

void write_all(int fd, const char* data, size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;  // the parent is gone; nothing to tell it
    data += n;
    size -= static_cast<size_t>(n);
  }
}

void send(int fd, char kind, int level, const std::string& payload) {
  std::string frame(6, '\0');
  frame[0] = kind;
  frame[1] = static_cast<char>(level);
  const uint32_t length = static_cast<uint32_t>(payload.size());
  std::memcpy(&frame[2], &length, 4);
  frame += payload;
  write_all(fd, frame.data(), frame.size());
}

// The child's log: every message to the parent, unformatted (the parent's sinks format it).
class PipeSink : public spdlog::sinks::base_sink<std::mutex> {
 public:
  explicit PipeSink(int fd) : fd_(fd) {}

 protected:
  void sink_it_(const spdlog::details::log_msg& msg) override {
    send(fd_, kLog, static_cast<int>(msg.level), std::string(msg.payload.data(), msg.payload.size()));
  }
  void flush_() override {}

 private:
  int fd_;
};

// The process's address space in bytes (VmSize), which RLIMIT_AS bounds.
uint64_t address_space() {
  const char* field = "VmSize:";
  unsigned long kib = 0;
  if (FILE* f = std::fopen("/proc/self/status", "r")) {
    char line[256];
    while (std::fgets(line, sizeof line, f))
      if (std::strncmp(line, field, std::strlen(field)) == 0 && std::sscanf(line + std::strlen(field), "%lu", &kib) == 1) break;
    std::fclose(f);
  }
  return static_cast<uint64_t>(kib) * 1024;
}

// The child: runs the stage, writes its outputs into `dir`, reports, and never returns. It
// touches nothing the parent's other threads may have held locked at the fork (the run's log
// sinks, the progress board): its log goes through the pipe.
// `declared` are the output ports' types, looked up before the fork: the registry's lock may have
// been held by another thread at that moment, so the child asks the registry only about a value
// of another type than its port's (an interface's implementation).
[[noreturn]] void child(const StageInvocation& inv, const StageLimits& limits, const HostRegistry& registry,
                        const std::vector<const ValueType*>& declared, const fs::path& dir, int fd, pid_t parent) {
  ::setpgid(0, 0);  // its own process group: a kill at the deadline takes the processes it started too
  // A killed pipe (kill -9) takes the child with it. The thread that forked waits for the child,
  // so it outlives it: the signal comes only if the whole process dies.
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(5);
  nlohmann::json result;
  int code = 0;
  try {
    if (limits.bytes) {
      const uint64_t baseline = address_space();
      const rlimit limit{static_cast<rlim_t>(baseline + *limits.bytes), static_cast<rlim_t>(baseline + *limits.bytes)};
      if (::setrlimit(RLIMIT_AS, &limit) != 0) throw Error(fmt::format("cannot set the memory limit: {}", std::strerror(errno)));
    }
    StageInvocation own = inv;
    own.sinks = {std::make_shared<PipeSink>(fd)};
    own.progress = nullptr;
    own.cancel = nullptr;  // the parent kills the child instead
    StageOutcome outcome = execute_stage(own);
    const StageSpec& spec = inv.stage->spec();
    nlohmann::json files = nlohmann::json::array();
    for (size_t o = 0; o < spec.outputs.size(); ++o) {
      const Value& value = *outcome.outputs[o];
      const bool as_declared = declared[o] && declared[o]->info.name == value.type_name() && !declared[o]->implemented;
      const ValueType* type = as_declared ? declared[o] : registry.value_type(value.type_name());
      if (!type || !type->info.codec || (!as_declared && !registry.can_write(value)))
        throw Error(fmt::format("output '{}' is a {}, which has no codec to bring it back from the stage's process",
                                spec.outputs[o].name, outcome.outputs[o]->type_name()));
      const std::string file = payload_name(spec.outputs[o].name, *type->info.codec);
      write_value(value, *type, dir / file, dir / ".tmp");
      files.push_back(file);
    }
    result = {{"files", files}, {"warnings", outcome.warnings}};
  } catch (const std::bad_alloc&) {
    result = {{"memory", true}};
    code = 3;
  } catch (const std::exception& e) {
    result = {{"error", e.what()}};
    code = 1;
  } catch (...) {
    result = {{"error", "threw an exception that is not a std::exception"}};
    code = 1;
  }
  try {
    send(fd, kResult, 0, result.dump());
  } catch (...) {
    code = 4;  // out of memory even for the report: the parent sees no result
  }
  ::_exit(code);  // no atexit handlers, no static destructors: they belong to the parent
}

// Reads what the child sent so far, logging its lines; keeps the result frame.
class FrameReader {
 public:
  explicit FrameReader(const StageInvocation& inv) : log_(inv.id, inv.sinks.begin(), inv.sinks.end()) { log_.set_level(inv.level); }

  enum class Got { Data, Nothing, End };
  // Reads once: a child that logs without pause must not keep the parent from its clock. End
  // when every writer closed the pipe.
  Got read(int fd) {
    char chunk[1 << 14];
    ssize_t n;
    do n = ::read(fd, chunk, sizeof chunk);
    while (n < 0 && errno == EINTR);
    if (n == 0) return Got::End;
    if (n < 0) return Got::Nothing;  // EAGAIN
    buffer_.append(chunk, static_cast<size_t>(n));
    parse();
    return Got::Data;
  }
  // After the child ended: what it left in the pipe.
  void drain(int fd) {
    while (read(fd) == Got::Data) {
    }
  }
  const std::string& result() const { return result_; }
  void flush() { log_.flush(); }

 private:
  void parse() {
    size_t at = 0;
    while (buffer_.size() - at >= 6) {
      uint32_t length;
      std::memcpy(&length, buffer_.data() + at + 2, 4);
      if (buffer_.size() - at - 6 < length) break;
      const std::string payload = buffer_.substr(at + 6, length);
      if (buffer_[at] == kLog) log_.log(static_cast<spdlog::level::level_enum>(buffer_[at + 1]), "{}", payload);
      else if (buffer_[at] == kResult) result_ = payload;
      at += 6 + length;
    }
    buffer_.erase(0, at);
  }

  spdlog::logger log_;
  std::string buffer_, result_;
};

std::string signal_text(int signal) {
  const char* name = ::strsignal(signal);
  return fmt::format("signal {} ({})", signal, name ? name : "unknown");
}

}  // namespace

StageOutcome execute_isolated(const StageInvocation& inv, const StageLimits& limits, const HostRegistry& registry,
                              const fs::path& scratch) {
  fs::create_directories(scratch);
  struct Cleanup {
    const fs::path& dir;
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(dir, ec);
    }
  } cleanup{scratch};
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw Error(fmt::format("cannot make a pipe for stage '{}': {}", inv.id, std::strerror(errno)));
  std::vector<const ValueType*> declared;
  for (const PortSpec& port : inv.stage->spec().outputs) declared.push_back(registry.value_type(port.type));
  const auto started = Clock::now();
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int error = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    throw Error(fmt::format("cannot start a process for stage '{}': {}", inv.id, std::strerror(error)));
  }
  if (pid == 0) {
    ::close(fds[0]);
    child(inv, limits, registry, declared, scratch, fds[1], parent);
  }
  ::close(fds[1]);
  ::setpgid(pid, pid);  // also here, so that a kill right after the fork finds the group
  ::fcntl(fds[0], F_SETFL, O_NONBLOCK);

  FrameReader reader(inv);
  const auto deadline = limits.seconds ? started + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(*limits.seconds))
                                       : Clock::time_point::max();
  bool open = true, out_of_time = false, cancelled = false;
  int status = 0;
  rusage usage{};
  for (;;) {
    const pid_t done = ::wait4(pid, &status, WNOHANG, &usage);
    if (done == pid) break;
    if (done < 0 && errno == ECHILD) break;  // reaped elsewhere (SIGCHLD ignored): the result frame tells
    const auto now = Clock::now();
    if (!out_of_time && !cancelled && (now >= deadline || (inv.cancel && inv.cancel->load()))) {
      (now >= deadline ? out_of_time : cancelled) = true;
      ::kill(-pid, SIGKILL);
    }
    // Waits on the pipe, and wakes at least every 50 ms to reap the child and watch the clock;
    // the pipe alone cannot say the child ended (a sibling forked meanwhile may hold it open).
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now).count();
    const int timeout = static_cast<int>(std::max<long long>(1, std::min<long long>(50, left)));
    if (open) {
      pollfd p{fds[0], POLLIN, 0};
      if (::poll(&p, 1, timeout) > 0) open = reader.read(fds[0]) != FrameReader::Got::End;
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(timeout));
    }
  }
  if (open) reader.drain(fds[0]);
  ::close(fds[0]);
  reader.flush();
  const double seconds = std::chrono::duration<double>(Clock::now() - started).count();
  const std::string peak = bytes_text(static_cast<uint64_t>(usage.ru_maxrss) * 1024);

  if (out_of_time)
    throw Error(fmt::format("stage '{}' exceeded its time limit of {}: stopped after {}", inv.id, limits.time_text, duration_text(seconds)));
  if (cancelled) throw Cancelled();
  nlohmann::json result;
  try {
    if (!reader.result().empty()) result = nlohmann::json::parse(reader.result());
  } catch (const std::exception&) {
  }
  if (result.contains("memory"))
    throw Error(fmt::format("stage '{}' exceeded its memory limit of {}: an allocation beyond it failed (peak resident {} after {})",
                            inv.id, limits.memory_text, peak, duration_text(seconds)));
  if (result.contains("error")) throw Error(result["error"].get<std::string>());
  if (!result.contains("files")) {
    const std::string how = WIFSIGNALED(status) ? "was ended by " + signal_text(WTERMSIG(status))
                                                : fmt::format("exited with status {}", WEXITSTATUS(status));
    throw Error(fmt::format("stage '{}' {} in the process it ran in under its limits, without a result (peak resident {}{})", inv.id,
                            how, peak, limits.bytes ? ", memory limit " + limits.memory_text : ""));
  }
  StageOutcome outcome;
  const StageSpec& spec = inv.stage->spec();
  for (size_t o = 0; o < spec.outputs.size(); ++o)
    outcome.outputs.push_back(read_value(scratch / result["files"].at(o).get<std::string>(), spec.outputs[o].type, registry));
  outcome.warnings = result["warnings"].get<std::vector<std::string>>();
  outcome.artifacts_used = fs::exists(inv.artifacts);
  return outcome;
}

}  // namespace v0
}  // namespace pipeline
