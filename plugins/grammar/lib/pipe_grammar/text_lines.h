// Line-by-line reading of text formats, with errors that name the file, the line and what was
// expected there.
#pragma once

#include <pipe/error.h>

#include <fmt/format.h>

#include <string>
#include <vector>

namespace pipeline::grammar {

class TextLines {
 public:
  // `source` names the text in errors (usually the file path).
  TextLines(std::string source, const std::string& text);

  bool done() const { return next_ >= lines_.size(); }
  // The next line (without its line break) and advances; throws at the end of the text.
  const std::string& take(const std::string& expected);
  const std::string& peek() const { return lines_.at(next_); }
  // Line number (1-based) of the line last taken.
  size_t line() const { return next_; }
  // Lines not yet taken: a bound on how many entries a count in a header can truly announce.
  size_t remaining() const { return lines_.size() - next_; }
  // Skips lines that are empty or only whitespace.
  void skip_blank();

  [[noreturn]] void fail(const std::string& what) const;
  const std::string& source() const { return source_; }

 private:
  std::string source_;
  std::vector<std::string> lines_;
  size_t next_ = 0;
};

// Splits on runs of spaces and tabs.
std::vector<std::string> split_words(const std::string& line);
std::string trim(const std::string& s);
// Parses a whole string as a number, or returns false.
bool parse_int(const std::string& s, long& value);
bool parse_double(const std::string& s, double& value);

}  // namespace pipeline::grammar
