#include "vicon_sections.h"

#include <pipe/error.h>
#include <pipe/io.h>

#include <fmt/format.h>

#include <charconv>
#include <sstream>

namespace pipeline::mocap {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  for (char c : line) {
    if (c == ',') {
      cells.push_back(trim(cell));
      cell.clear();
    } else if (c != '\r' && c != '"') {
      cell += c;
    }
  }
  cells.push_back(trim(cell));
  return cells;
}

bool blank(const std::string& line) { return line.find_first_not_of(" \t\r,") == std::string::npos; }

}  // namespace

bool vicon_name_matches(const std::string& written, const std::string& wanted) {
  if (written == wanted) return true;
  const auto colon = written.find(':');
  return colon != std::string::npos && (written.substr(0, colon) == wanted || written.substr(colon + 1) == wanted);
}

std::vector<ViconSection> read_vicon_sections(const std::filesystem::path& path) {
  const std::string file = path.string();
  if (!std::filesystem::is_regular_file(path)) throw Error(fmt::format("{}: no such file", file));
  std::istringstream in(io::read_file(path));
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);

  std::vector<ViconSection> sections;
  size_t i = 0;
  while (i < lines.size()) {
    if (blank(lines[i])) {
      ++i;
      continue;
    }
    ViconSection s;
    s.line = i + 1;
    s.name = split(lines[i])[0];
    if (i + 4 >= lines.size())
      throw Error(fmt::format("{}:{}: section '{}' ends inside its 5-line header (name, rate, names, columns, units)",
                              file, s.line, s.name));
    const std::string rate = split(lines[i + 1])[0];
    const auto r = std::from_chars(rate.data(), rate.data() + rate.size(), s.rate);
    if (rate.empty() || r.ec != std::errc() || r.ptr != rate.data() + rate.size() || !(s.rate > 0))
      throw Error(fmt::format("{}:{}: expected the capture rate of section '{}' in Hz, found '{}'", file, s.line + 1,
                              s.name, trim(lines[i + 1])));
    const std::vector<std::string> names = split(lines[i + 2]);
    s.columns = split(lines[i + 3]);
    s.units = split(lines[i + 4]);
    if (s.columns.size() < 2 || s.columns[0] != "Frame" || s.columns[1] != "Sub Frame")
      throw Error(fmt::format("{}:{}: expected the column line 'Frame,Sub Frame,...' of section '{}'", file, s.line + 3,
                              s.name));
    // Exports pad lines with commas to the widest section; a block ends where the next begins or
    // where the column names end.
    while (s.columns.size() > 2 && s.columns.back().empty()) s.columns.pop_back();
    s.units.resize(s.columns.size());
    for (size_t c = 2; c < names.size() && c < s.columns.size(); ++c) {
      if (names[c].empty()) continue;
      if (!s.blocks.empty()) s.blocks.back().width = c - s.blocks.back().first;
      s.blocks.push_back({names[c], c, 0});
    }
    if (!s.blocks.empty()) s.blocks.back().width = s.columns.size() - s.blocks.back().first;
    for (i += 5; i < lines.size() && !blank(lines[i]); ++i) {
      std::vector<std::string> cells = split(lines[i]);
      while (cells.size() > s.columns.size() && cells.back().empty()) cells.pop_back();
      s.rows.push_back({i + 1, std::move(cells)});
    }
    sections.push_back(std::move(s));
  }
  if (sections.empty()) throw Error(fmt::format("{}: empty file, a Vicon export has at least one section", file));
  return sections;
}

}  // namespace pipeline::mocap
