#include "text_lines.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace pipeline::grammar {

TextLines::TextLines(std::string source, const std::string& text) : source_(std::move(source)) {
  size_t begin = 0;
  while (begin < text.size()) {
    size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(begin, end - begin);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines_.push_back(std::move(line));
    begin = end + 1;
  }
}

const std::string& TextLines::take(const std::string& expected) {
  if (done()) throw Error(fmt::format("{}: line {}: the file ends, expected {}", source_, lines_.size() + 1, expected));
  return lines_[next_++];
}

void TextLines::skip_blank() {
  while (!done() && trim(lines_[next_]).empty()) ++next_;
}

void TextLines::fail(const std::string& what) const { throw Error(fmt::format("{}: line {}: {}", source_, line(), what)); }

std::vector<std::string> split_words(const std::string& line) {
  std::vector<std::string> words;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t') ++j;
    if (j > i) words.push_back(line.substr(i, j - i));
    i = j;
  }
  return words;
}

std::string trim(const std::string& s) {
  const char* ws = " \t\r\n";
  const size_t b = s.find_first_not_of(ws);
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(ws) - b + 1);
}

bool parse_int(const std::string& s, long& value) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  value = std::strtol(s.c_str(), &end, 10);
  return errno == 0 && end == s.c_str() + s.size();
}

bool parse_double(const std::string& s, double& value) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  value = std::strtod(s.c_str(), &end);
  return errno == 0 && end == s.c_str() + s.size() && std::isfinite(value);
}

}  // namespace pipeline::grammar
