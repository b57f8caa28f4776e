#include <pipe/error.h>
#include <pipe/io.h>

#include <fmt/format.h>

#include <charconv>
#include <sstream>

namespace pipeline {
inline namespace v0 {
namespace io {
namespace {

std::string quoted(const std::string& cell) {
  if (cell.find_first_of(",\"\n\r") == std::string::npos) return cell;
  std::string out = "\"";
  for (char c : cell) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

// Splits one CSV record (RFC 4180 quoting); `pos` advances past its line end.
std::vector<std::string> parse_record(const std::string& text, size_t& pos, size_t& line, const std::filesystem::path& path) {
  std::vector<std::string> cells(1);
  bool in_quotes = false;
  const size_t start_line = line;
  while (pos < text.size()) {
    char c = text[pos++];
    if (in_quotes) {
      if (c == '"') {
        if (pos < text.size() && text[pos] == '"') {
          cells.back() += '"';
          ++pos;
        } else {
          in_quotes = false;
        }
      } else {
        if (c == '\n') ++line;
        cells.back() += c;
      }
    } else if (c == '"') {
      in_quotes = true;
    } else if (c == ',') {
      cells.emplace_back();
    } else if (c == '\n') {
      ++line;
      break;
    } else if (c != '\r') {
      cells.back() += c;
    }
  }
  if (in_quotes) throw Error(fmt::format("{}:{}: unterminated quoted field", path.string(), start_line));
  return cells;
}

bool parse_number(const std::string& s, double& value) {
  if (s.empty()) return false;
  const char* end = s.data() + s.size();
  auto result = std::from_chars(s.data(), end, value);
  if (result.ec == std::errc() && result.ptr == end) return true;
  if (s == "nan" || s == "NaN") return value = std::numeric_limits<double>::quiet_NaN(), true;
  if (s == "inf" || s == "Infinity") return value = std::numeric_limits<double>::infinity(), true;
  if (s == "-inf" || s == "-Infinity") return value = -std::numeric_limits<double>::infinity(), true;
  return false;
}

}  // namespace

void write_csv(const std::filesystem::path& path, const Table& table) {
  std::string out;
  for (size_t c = 0; c < table.names.size(); ++c) out += (c ? "," : "") + quoted(table.names[c]);
  out += '\n';
  const size_t rows = table.rows();
  for (const auto& column : table.columns)
    if (std::visit([](const auto& v) { return v.size(); }, column) != rows)
      throw Error(fmt::format("{}: table columns differ in length", path.string()));
  for (size_t r = 0; r < rows; ++r) {
    for (size_t c = 0; c < table.columns.size(); ++c) {
      if (c) out += ',';
      if (auto* numbers = std::get_if<std::vector<double>>(&table.columns[c])) {
        out += fmt::format("{}", (*numbers)[r]);  // shortest form that reads back exactly
      } else {
        out += quoted(std::get<std::vector<std::string>>(table.columns[c])[r]);
      }
    }
    out += '\n';
  }
  write_file_atomic(path, out);
}

Table read_csv(const std::filesystem::path& path) {
  const std::string text = read_file(path);
  size_t pos = 0, line = 1;
  if (text.empty()) throw Error(fmt::format("{}: empty file, expected a header row", path.string()));
  std::vector<std::string> header = parse_record(text, pos, line, path);
  std::vector<std::vector<std::string>> cells(header.size());
  while (pos < text.size()) {
    const size_t record_line = line;
    auto record = parse_record(text, pos, line, path);
    if (record.size() == 1 && record[0].empty()) continue;
    if (record.size() != header.size())
      throw Error(fmt::format("{}:{}: {} fields, the header has {}", path.string(), record_line, record.size(), header.size()));
    for (size_t c = 0; c < record.size(); ++c) cells[c].push_back(std::move(record[c]));
  }
  Table table;
  for (size_t c = 0; c < header.size(); ++c) {
    std::vector<double> numbers(cells[c].size());
    bool numeric = true;
    for (size_t r = 0; r < cells[c].size() && numeric; ++r) numeric = parse_number(cells[c][r], numbers[r]);
    if (numeric) table.add(header[c], std::move(numbers));
    else table.add(header[c], std::move(cells[c]));
  }
  return table;
}

}  // namespace io
}  // namespace v0
}  // namespace pipeline
