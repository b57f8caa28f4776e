#include "identifier.h"

#include <fmt/format.h>

namespace pipeline {
inline namespace v0 {
namespace {

bool ascii_letter(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'); }
bool ascii_digit(char c) { return c >= '0' && c <= '9'; }

}  // namespace

std::string identifier_part_problem(const std::string& name) {
  if (name.empty()) return "is empty";
  if (name.size() > kMaxIdentifierLength) return fmt::format("is {} characters long, more than {}", name.size(), kMaxIdentifierLength);
  for (char c : name)
    if (!ascii_letter(c) && !ascii_digit(c) && c != '_' && c != '-')
      return fmt::format("contains {}; only letters, digits, '_' and '-' are allowed",
                         c >= ' ' && c < 0x7f ? fmt::format("'{}'", c) : fmt::format("byte 0x{:02x}", static_cast<unsigned char>(c)));
  return "";
}

std::string identifier_problem(const std::string& name) {
  const std::string problem = identifier_part_problem(name);
  // The length is named before the first character, as it always was.
  if (!name.empty() && name.size() <= kMaxIdentifierLength && !ascii_letter(name[0]) && name[0] != '_')
    return "must start with a letter or '_'";
  return problem;
}

}  // namespace v0
}  // namespace pipeline
