// Where something is in a graph file, and the errors found there. Every configuration error
// carries file:line:column so the user can jump to it.
#pragma once

#include <string>
#include <vector>

namespace pipeline {
inline namespace v0 {

struct Mark {
  std::string file;  // a path, or "<command line>"
  int line = 0;      // 1-based; 0 when unknown
  int column = 0;    // 1-based
  std::string str() const;
};

struct Diagnostic {
  Mark mark;
  std::string message;
  std::string str() const;  // "file:line:column: error: message"
};

class Diagnostics {
 public:
  // The same error at the same place is kept once: a matrix stage's elements share their marks.
  void error(Mark mark, std::string message);
  bool empty() const { return items_.empty(); }
  size_t size() const { return items_.size(); }
  const std::vector<Diagnostic>& items() const { return items_; }
  std::string str() const;  // one line per error
  void append(const Diagnostics& other) { items_.insert(items_.end(), other.items_.begin(), other.items_.end()); }

 private:
  std::vector<Diagnostic> items_;
};

// Thrown when a graph cannot be built; carries every error found, not only the first.
class ConfigError : public std::exception {
 public:
  explicit ConfigError(Diagnostics diagnostics);
  const char* what() const noexcept override { return text_.c_str(); }
  const Diagnostics& diagnostics() const { return diagnostics_; }

 private:
  Diagnostics diagnostics_;
  std::string text_;
};

// The candidate nearest to `name` by edit distance, or "" when none is close enough.
std::string nearest(const std::string& name, const std::vector<std::string>& candidates);
// " (did you mean 'x'?)" or "".
std::string did_you_mean(const std::string& name, const std::vector<std::string>& candidates);

}  // namespace v0
}  // namespace pipeline
