#include "stage_limits.h"

#include "host_registry.h"

#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <cstdlib>

namespace pipeline {
inline namespace v0 {
namespace {

// The positive finite number `text` starts with and the unit after it; false if there is none.
bool split(const std::string& text, double& number, std::string& unit) {
  if (text.empty() || !(std::isdigit(static_cast<unsigned char>(text[0])) || text[0] == '.')) return false;
  char* end = nullptr;
  number = std::strtod(text.c_str(), &end);
  unit = end;
  return end != text.c_str() && std::isfinite(number) && number > 0;
}

}  // namespace

std::optional<double> parse_time_limit(const std::string& text, std::string& problem) {
  double number = 0;
  std::string unit;
  const double scale = !split(text, number, unit) ? 0 : unit == "s" ? 1 : unit == "m" ? 60 : unit == "h" ? 3600 : 0;
  if (scale == 0) {
    problem = fmt::format("time limit '{}' is not a positive number with a unit s, m or h (such as 90s, 10m, 1.5h)", text);
    return std::nullopt;
  }
  return number * scale;
}

std::optional<uint64_t> parse_memory_limit(const std::string& text, std::string& problem) {
  double number = 0;
  std::string unit;
  const double scale = !split(text, number, unit) ? 0 : unit == "K" ? 0x1p10 : unit == "M" ? 0x1p20 : unit == "G" ? 0x1p30 : 0;
  // Below a page, or beyond what 64 bits count, no process could keep to it.
  if (scale == 0 || number * scale < 4096 || number * scale >= 0x1p63) {
    problem = fmt::format("memory limit '{}' is not a number of at least 4K with a unit K, M or G (such as 512M, 8G)", text);
    return std::nullopt;
  }
  return static_cast<uint64_t>(number * scale);
}

std::string bytes_text(uint64_t bytes) {
  const double b = static_cast<double>(bytes);
  if (b >= 0x1p30) return fmt::format("{:.1f}G", b / 0x1p30);
  if (b >= 0x1p20) return fmt::format("{:.0f}M", b / 0x1p20);
  if (b >= 0x1p10) return fmt::format("{:.0f}K", b / 0x1p10);
  return fmt::format("{} B", bytes);
}

std::string limits_problem(const StageSpec& spec, const HostRegistry& registry) {
  for (const auto& out : spec.outputs)
    if (const HostRegistry::TypeFacts t = registry.value_type_facts(out.type); t.known && !t.codec)
      return fmt::format("output '{}' is a {}, which has no codec", out.name, out.type);
  return "";
}

}  // namespace v0
}  // namespace pipeline
