#include "doc_summary.h"

#include <array>
#include <cctype>
#include <string_view>

namespace pipeline {
inline namespace v0 {
namespace {

// Lower-case, without the final stop.
constexpr std::array<std::string_view, 14> kAbbreviations = {
    "eq", "eqs", "e.g", "i.e", "fig", "figs", "sec", "cf", "vs", "al", "no", "approx", "resp", "ch"};

bool is_abbreviation(const std::string& doc, size_t stop) {
  size_t begin = stop;
  while (begin > 0 && !std::isspace(static_cast<unsigned char>(doc[begin - 1])) && doc[begin - 1] != '(') --begin;
  std::string word = doc.substr(begin, stop - begin);
  for (char& c : word) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (std::string_view a : kAbbreviations)
    if (word == a) return true;
  return false;
}

size_t first_sentence_end(const std::string& doc) {
  for (size_t stop = doc.find(". "); stop != std::string::npos; stop = doc.find(". ", stop + 1)) {
    size_t next = stop + 1;
    while (next < doc.size() && doc[next] == ' ') ++next;
    if (next < doc.size() && std::isupper(static_cast<unsigned char>(doc[next])) && !is_abbreviation(doc, stop))
      return stop + 1;
  }
  return doc.size();
}

}  // namespace

std::string doc_summary(const std::string& doc, size_t width) {
  std::string s = doc.substr(0, first_sentence_end(doc));
  for (char& c : s)
    if (c == '\n') c = ' ';
  if (s.size() <= width) return s;
  size_t cut = s.rfind(' ', width - 3);
  if (cut == std::string::npos || cut < width / 2) cut = width - 3;
  while (cut > 0 && (s[cut - 1] == ',' || s[cut - 1] == ';' || s[cut - 1] == ':' || s[cut - 1] == ' ')) --cut;
  return s.substr(0, cut) + "...";
}

}  // namespace v0
}  // namespace pipeline
