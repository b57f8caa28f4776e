#include "diagnostics.h"

#include <fmt/format.h>

#include <algorithm>

namespace pipeline {
inline namespace v0 {

std::string Mark::str() const {
  if (line <= 0) return file;
  return fmt::format("{}:{}:{}", file, line, column);
}

std::string Diagnostic::str() const { return fmt::format("{}: error: {}", mark.str(), message); }

void Diagnostics::error(Mark mark, std::string message) {
  for (const auto& d : items_)
    if (d.message == message && d.mark.file == mark.file && d.mark.line == mark.line && d.mark.column == mark.column) return;
  items_.push_back({std::move(mark), std::move(message)});
}

std::string Diagnostics::str() const {
  std::string out;
  for (const auto& d : items_) out += d.str() + "\n";
  return out;
}

ConfigError::ConfigError(Diagnostics diagnostics) : diagnostics_(std::move(diagnostics)), text_(diagnostics_.str()) {}

namespace {
size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}
}  // namespace

std::string nearest(const std::string& name, const std::vector<std::string>& candidates) {
  std::string best;
  size_t best_distance = std::max<size_t>(2, name.size() / 3) + 1;
  for (const auto& c : candidates) {
    size_t d = edit_distance(name, c);
    // A candidate that ends with the name ("kmeans" for "cluster.kmeans") is close too.
    if (c.size() > name.size() && c.compare(c.size() - name.size(), name.size(), name) == 0) d = std::min<size_t>(d, 1);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  return best;
}

std::string did_you_mean(const std::string& name, const std::vector<std::string>& candidates) {
  std::string n = nearest(name, candidates);
  return n.empty() ? std::string() : fmt::format(" (did you mean '{}'?)", n);
}

}  // namespace v0
}  // namespace pipeline
