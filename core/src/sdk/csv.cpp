#include <pipe/error.h>
#include <pipe/io.h>

#include <fmt/compile.h>
#include <fmt/format.h>

#include <charconv>
#include <iterator>
#include <sstream>

namespace pipeline {
inline namespace v0 {
namespace io {
namespace {

bool parse_number(const std::string& s, double& value);

// A text cell as CSV: in quotes when it holds a separator, a quote or a line end, or when it
// would read back as a number.
std::string quoted(const std::string& cell) {
  double number = 0;
  if (cell.find_first_of(",\"\n\r") == std::string::npos && !parse_number(cell, number)) return cell;
  std::string out = "\"";
  for (char c : cell) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

// Splits one CSV record (RFC 4180 quoting); `pos` advances past its line end. `quoted` gets, per
// cell, whether any of it was in quotes.
std::vector<std::string> parse_record(const std::string& text, size_t& pos, size_t& line, const std::filesystem::path& path,
                                      std::vector<bool>& quoted) {
  std::vector<std::string> cells(1);
  quoted.assign(1, false);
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
      quoted.back() = true;
    } else if (c == ',') {
      cells.emplace_back();
      quoted.push_back(false);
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
        // The shortest form that reads back exactly, formatted in place: a temporary string per
        // cell made writing a table of 10 million numbers take most of a run.
        fmt::format_to(std::back_inserter(out), FMT_COMPILE("{}"), (*numbers)[r]);
      } else {
        const std::string& cell = std::get<std::vector<std::string>>(table.columns[c])[r];
        // An empty cell alone on its line would be a blank line, which readers skip.
        out += cell.empty() && table.columns.size() == 1 ? "\"\"" : quoted(cell);
      }
    }
    out += '\n';
  }
  write_file_atomic(path, out);
}

namespace {

Table read_csv_file(const std::filesystem::path& path, bool quoted_is_text) {
  const std::string text = read_file(path);
  size_t pos = 0, line = 1;
  if (text.empty()) throw Error(fmt::format("{}: empty file, expected a header row", path.string()));
  std::vector<bool> quoted;
  std::vector<std::string> header = parse_record(text, pos, line, path, quoted);
  std::vector<std::vector<std::string>> cells(header.size());
  std::vector<bool> any_quoted(header.size(), false);
  while (pos < text.size()) {
    const size_t record_line = line;
    auto record = parse_record(text, pos, line, path, quoted);
    if (record.size() == 1 && record[0].empty() && !quoted[0]) continue;
    if (record.size() != header.size())
      throw Error(fmt::format("{}:{}: {} fields, the header has {}", path.string(), record_line, record.size(), header.size()));
    for (size_t c = 0; c < record.size(); ++c) {
      cells[c].push_back(std::move(record[c]));
      any_quoted[c] = any_quoted[c] || quoted[c];
    }
  }
  Table table;
  for (size_t c = 0; c < header.size(); ++c) {
    std::vector<double> numbers(cells[c].size());
    bool numeric = !(quoted_is_text && any_quoted[c]);
    for (size_t r = 0; r < cells[c].size() && numeric; ++r) numeric = parse_number(cells[c][r], numbers[r]);
    if (numeric) table.add(header[c], std::move(numbers));
    else table.add(header[c], std::move(cells[c]));
  }
  return table;
}

}  // namespace

Table read_csv(const std::filesystem::path& path) { return read_csv_file(path, false); }
Table read_csv_keeping_quoted_text(const std::filesystem::path& path) { return read_csv_file(path, true); }

}  // namespace io
}  // namespace v0
}  // namespace pipeline
