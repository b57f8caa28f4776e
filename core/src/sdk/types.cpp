#include <pipe/error.h>
#include <pipe/types.h>

#include <fmt/format.h>

#include <algorithm>

namespace pipeline {
inline namespace v0 {

Table& Table::add(std::string name, std::vector<double> values) {
  names.push_back(std::move(name));
  columns.emplace_back(std::move(values));
  return *this;
}

Table& Table::add(std::string name, std::vector<std::string> values) {
  names.push_back(std::move(name));
  columns.emplace_back(std::move(values));
  return *this;
}

size_t Table::rows() const {
  if (columns.empty()) return 0;
  return std::visit([](const auto& c) { return c.size(); }, columns.front());
}

bool Table::has(const std::string& name) const { return std::find(names.begin(), names.end(), name) != names.end(); }

namespace {
template <class T>
const std::vector<T>& column_of(const Table& t, const std::string& name, const char* kind) {
  auto it = std::find(t.names.begin(), t.names.end(), name);
  if (it == t.names.end()) throw Error(fmt::format("table has no column '{}'", name));
  const auto& column = t.columns[static_cast<size_t>(it - t.names.begin())];
  if (auto* values = std::get_if<std::vector<T>>(&column)) return *values;
  throw Error(fmt::format("table column '{}' is not {}", name, kind));
}
}  // namespace

const std::vector<double>& Table::numbers(const std::string& name) const {
  return column_of<double>(*this, name, "numeric");
}
const std::vector<std::string>& Table::strings(const std::string& name) const {
  return column_of<std::string>(*this, name, "text");
}

const std::string& Distribution::argmax() const {
  if (probabilities.empty()) throw Error("argmax of an empty distribution");
  auto best = probabilities.begin();
  for (auto it = probabilities.begin(); it != probabilities.end(); ++it)
    if (it->second > best->second) best = it;
  return best->first;
}

}  // namespace v0
}  // namespace pipeline
