#include "report_html.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <type_traits>
#include <variant>
#include <vector>

namespace pipeline {
inline namespace v0 {

std::string html_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  return out;
}

std::string base64(std::string_view bytes) {
  static const char alphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 | static_cast<unsigned char>(bytes[i + 1]) << 8 |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += {alphabet[v >> 18], alphabet[v >> 12 & 63], alphabet[v >> 6 & 63], alphabet[v & 63]};
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    out += {alphabet[v >> 18], alphabet[v >> 12 & 63], '=', '='};
  } else if (i + 2 == bytes.size()) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 | static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += {alphabet[v >> 18], alphabet[v >> 12 & 63], alphabet[v >> 6 & 63], '='};
  }
  return out;
}

std::string data_uri(std::string_view mime, std::string_view bytes) {
  return fmt::format("data:{};base64,{}", mime, base64(bytes));
}

std::string url_path(std::string_view path) {
  std::string out;
  for (char c : path) {
    const auto u = static_cast<unsigned char>(c);
    if (std::isalnum(u) || c == '-' || c == '.' || c == '_' || c == '~' || c == '/')
      out += c;
    else
      out += fmt::format("%{:02X}", u);
  }
  return out;
}

std::string duration_text(double seconds) {
  if (seconds < 1) return fmt::format("{:.0f} ms", seconds * 1000);
  if (seconds < 60) return fmt::format("{:.2f} s", seconds);
  const long whole = static_cast<long>(seconds + 0.5);
  return fmt::format("{} min {:02} s", whole / 60, whole % 60);
}

namespace {

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t\r") - first + 1);
}

bool starts_with(std::string_view s, std::string_view prefix) { return s.substr(0, prefix.size()) == prefix; }

// The cells of a pipe-table row: outer pipes optional, "\|" is a literal pipe.
std::vector<std::string> table_cells(std::string_view line) {
  line = trim(line);
  if (starts_with(line, "|")) line.remove_prefix(1);
  if (!line.empty() && line.back() == '|' && !(line.size() >= 2 && line[line.size() - 2] == '\\')) line.remove_suffix(1);
  std::vector<std::string> cells;
  std::string cell;
  for (size_t i = 0; i < line.size(); ++i) {
    if (line[i] == '\\' && i + 1 < line.size() && line[i + 1] == '|') {
      cell += '|';
      ++i;
    } else if (line[i] == '|') {
      cells.emplace_back(trim(cell));
      cell.clear();
    } else {
      cell += line[i];
    }
  }
  cells.emplace_back(trim(cell));
  return cells;
}

enum class Align { None, Left, Center, Right };

// The delimiter row under a table header ("|---|:--:|--:|"), as one alignment per column;
// empty when the line is not one.
std::vector<Align> delimiter_row(std::string_view line) {
  std::vector<Align> aligns;
  for (const std::string& cell : table_cells(line)) {
    std::string_view c = cell;
    const bool left = starts_with(c, ":"), right = !c.empty() && c.back() == ':';
    if (left) c.remove_prefix(1);
    if (right && !c.empty()) c.remove_suffix(1);
    if (c.empty() || c.find_first_not_of('-') != std::string_view::npos) return {};
    aligns.push_back(left && right ? Align::Center : right ? Align::Right : left ? Align::Left : Align::None);
  }
  return aligns;
}

const char* align_class(Align a) {
  switch (a) {
    case Align::Left: return " class=\"l\"";
    case Align::Center: return " class=\"c\"";
    case Align::Right: return " class=\"r\"";
    case Align::None: break;
  }
  return "";
}

std::string table_row(const std::vector<std::string>& cells, const std::vector<Align>& aligns, const char* tag) {
  std::string out = "<tr>";
  for (size_t c = 0; c < aligns.size(); ++c)
    out += fmt::format("<{}{}>{}</{}>", tag, align_class(aligns[c]), c < cells.size() ? html_escape(cells[c]) : "", tag);
  return out + "</tr>\n";
}

}  // namespace

std::string markdown_to_html(std::string_view markdown) {
  std::vector<std::string_view> lines;
  for (size_t start = 0; start <= markdown.size();) {
    size_t end = markdown.find('\n', start);
    if (end == std::string_view::npos) end = markdown.size();
    lines.push_back(markdown.substr(start, end - start));
    start = end + 1;
  }

  std::string out, paragraph, list;
  auto flush = [&] {
    if (!paragraph.empty()) out += "<p>" + paragraph + "</p>\n";
    if (!list.empty()) out += "<ul>\n" + list + "</ul>\n";
    paragraph.clear();
    list.clear();
  };
  for (size_t i = 0; i < lines.size();) {
    const std::string_view line = trim(lines[i]);
    const size_t hashes = line.find_first_not_of('#');
    std::vector<Align> aligns;
    if (line.empty()) {
      flush();
      ++i;
    } else if (hashes >= 1 && hashes <= 6 && hashes != std::string_view::npos && line[hashes] == ' ') {
      flush();
      const size_t level = std::min<size_t>(hashes + 3, 6);
      out += fmt::format("<h{}>{}</h{}>\n", level, html_escape(trim(line.substr(hashes))), level);
      ++i;
    } else if (line.find('|') != std::string_view::npos && i + 1 < lines.size() &&
               !(aligns = delimiter_row(trim(lines[i + 1]))).empty() && aligns.size() == table_cells(line).size()) {
      flush();
      out += "<table>\n<thead>" + table_row(table_cells(line), aligns, "th") + "</thead>\n<tbody>\n";
      // As in GitHub's Markdown, the rows go on to a blank line (or a heading), pipes or not.
      for (i += 2; i < lines.size() && !trim(lines[i]).empty() && !starts_with(trim(lines[i]), "#"); ++i)
        out += table_row(table_cells(lines[i]), aligns, "td");
      out += "</tbody>\n</table>\n";
    } else if (starts_with(line, "- ") || starts_with(line, "* ")) {
      if (!paragraph.empty()) flush();
      list += "<li>" + html_escape(trim(line.substr(2))) + "</li>\n";
      ++i;
    } else {
      if (!list.empty()) flush();
      paragraph += (paragraph.empty() ? "" : "\n") + html_escape(line);
      ++i;
    }
  }
  flush();
  return out;
}

std::string table_to_html(const Table& table) {
  std::string out = "<table>\n<thead><tr>";
  for (size_t c = 0; c < table.names.size(); ++c) {
    const bool numeric = std::holds_alternative<std::vector<double>>(table.columns[c]);
    out += fmt::format("<th{}>{}</th>", numeric ? " class=\"r\"" : "", html_escape(table.names[c]));
  }
  out += "</tr></thead>\n<tbody>\n";
  for (size_t r = 0; r < table.rows(); ++r) {
    out += "<tr>";
    for (const auto& column : table.columns)
      std::visit(
          [&](const auto& values) {
            if constexpr (std::is_same_v<std::decay_t<decltype(values)>, std::vector<double>>)
              out += fmt::format("<td class=\"r\">{:.6g}</td>", values[r]);
            else
              out += "<td>" + html_escape(values[r]) + "</td>";
          },
          column);
    out += "</tr>\n";
  }
  return out + "</tbody>\n</table>\n";
}

}  // namespace v0
}  // namespace pipeline
