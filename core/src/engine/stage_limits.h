// A stage's wall-time and memory budget, from `limits: {time: 10m, memory: 8G}` in a graph file.
// A stage with limits runs in a process of its own (isolated_stage.h), where exceeding either
// fails that stage alone; limits never enter the cache key, since they change no result.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace pipeline {
inline namespace v0 {

struct StageLimits {
  std::optional<double> seconds;   // wall time from the stage's start
  std::optional<uint64_t> bytes;   // address space the stage may add to what the process had
  std::string time_text, memory_text;  // as written, for messages ("10m", "8G")
  bool any() const { return seconds || bytes; }
};

// "90s", "10m", "1.5h" in seconds; a positive number and a unit (s, m or h). Empty optional and
// the reason in `problem` otherwise.
std::optional<double> parse_time_limit(const std::string& text, std::string& problem);
// "512M", "8G" in bytes (K, M, G are powers of 1024); a positive number and a unit.
std::optional<uint64_t> parse_memory_limit(const std::string& text, std::string& problem);

// "1.2G", "340M", "12K", "512 B": for messages about memory.
std::string bytes_text(uint64_t bytes);

struct StageSpec;
class HostRegistry;
// Why a stage of this type cannot run under limits ("output 'x' is a T, which has no codec");
// empty when it can.
std::string limits_problem(const StageSpec& spec, const HostRegistry& registry);

}  // namespace v0
}  // namespace pipeline
