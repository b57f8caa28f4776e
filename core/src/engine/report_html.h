// HTML building blocks of the run report: escaping, data: URIs, and tables from the files stages
// leave in their artifact directories (Markdown pipe tables, CSV). Everything that comes from a
// file goes through html_escape, so an artifact name or a table cell can never become markup.
#pragma once

#include <pipe/types.h>

#include <string>
#include <string_view>

namespace pipeline {
inline namespace v0 {

// Escapes & < > " ' so the text is safe both as element content and inside a quoted attribute.
std::string html_escape(std::string_view text);

// RFC 4648 base64, padded.
std::string base64(std::string_view bytes);

// "data:<mime>;base64,<bytes>", for <img src=...>.
std::string data_uri(std::string_view mime, std::string_view bytes);

// Percent-encodes a relative path for an href, keeping '/' and unreserved characters.
std::string url_path(std::string_view path);

// A duration for people: "35 ms", "2.41 s", "3 min 05 s".
std::string duration_text(double seconds);

// A small, safe subset of Markdown as HTML: '#' headings (rendered three levels down, below the
// report's own headings), GitHub pipe tables with their column alignment, '-'/'*' bullet lists
// and paragraphs. Inline markup is shown as written; all text is escaped.
std::string markdown_to_html(std::string_view markdown);

// A Table as an HTML table: a header row of column names, numeric columns right-aligned and
// printed with six significant digits.
std::string table_to_html(const Table& table);

}  // namespace v0
}  // namespace pipeline
