#include "seed_tables.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace pipeline {
inline namespace v0 {
namespace {

// "method (text), rate (numeric)": a table's columns, to compare and to quote.
std::string columns_text(const Table& t) {
  std::vector<std::string> parts;
  for (size_t c = 0; c < t.names.size(); ++c)
    parts.push_back(fmt::format("{} ({})", t.names[c], std::holds_alternative<std::vector<double>>(t.columns[c]) ? "numeric" : "text"));
  return parts.empty() ? "none" : fmt::format("{}", fmt::join(parts, ", "));
}

// A row's key: its text cells and which of the rows with those cells it is (0 for the first).
using Key = std::pair<std::vector<std::string>, size_t>;

std::vector<Key> keys_of(const Table& t) {
  std::vector<Key> keys;
  std::map<std::vector<std::string>, size_t> seen;
  for (size_t r = 0; r < t.rows(); ++r) {
    std::vector<std::string> text;
    for (const auto& column : t.columns)
      if (const auto* s = std::get_if<std::vector<std::string>>(&column)) text.push_back((*s)[r]);
    keys.emplace_back(text, seen[text]++);
  }
  return keys;
}

struct Summary {
  double mean = std::numeric_limits<double>::quiet_NaN(), sd = mean, min = mean, max = mean;
};

Summary summarise(const std::vector<double>& values) {
  std::vector<double> x;
  for (double v : values)
    if (!std::isnan(v)) x.push_back(v);
  Summary s;
  if (x.empty()) return s;
  double sum = 0;
  for (double v : x) sum += v;
  s.mean = sum / static_cast<double>(x.size());
  if (x.size() > 1) {
    double squares = 0;
    for (double v : x) squares += (v - s.mean) * (v - s.mean);
    s.sd = std::sqrt(squares / static_cast<double>(x.size() - 1));
  }
  s.min = *std::min_element(x.begin(), x.end());
  s.max = *std::max_element(x.begin(), x.end());
  // Equal values have no spread: not the 1e-16 that summing them and dividing leaves.
  if (s.min == s.max) s.mean = s.min, s.sd = x.size() > 1 ? 0 : s.sd;
  return s;
}

// The aggregate of tables whose columns agree in name and kind.
SeedTables aggregate_matched(const std::string& name, const std::vector<uint64_t>& seeds, const std::vector<const Table*>& tables) {
  const Table& first = *tables.front();
  SeedTables out;
  out.name = name;
  out.seeds = seeds;
  std::vector<size_t> text_columns, numeric_columns;
  for (size_t c = 0; c < first.names.size(); ++c)
    (std::holds_alternative<std::vector<double>>(first.columns[c]) ? numeric_columns : text_columns).push_back(c);
  for (size_t c : numeric_columns) out.numeric.push_back(first.names[c]);

  // Rows in the order they first appear, seed by seed; per row, the (seed, row) pairs that have it.
  std::vector<Key> order;
  std::map<Key, std::vector<std::pair<size_t, size_t>>> where;
  bool repeated = false;
  for (size_t k = 0; k < tables.size(); ++k) {
    const std::vector<Key> keys = keys_of(*tables[k]);
    for (size_t r = 0; r < keys.size(); ++r) {
      auto& at = where[keys[r]];
      if (at.empty()) order.push_back(keys[r]);
      at.emplace_back(k, r);
      repeated |= keys[r].second > 0;
    }
  }

  for (size_t t = 0; t < text_columns.size(); ++t) {
    std::vector<std::string> cells;
    for (const Key& key : order) cells.push_back(key.first[t]);
    out.aggregate.add(first.names[text_columns[t]], std::move(cells));
  }
  if (repeated || text_columns.empty()) {
    std::vector<double> occurrence;
    for (const Key& key : order) occurrence.push_back(static_cast<double>(key.second + 1));
    out.aggregate.add(text_columns.empty() ? "row" : "occurrence", std::move(occurrence));
  }
  std::vector<double> count;
  for (const Key& key : order) count.push_back(static_cast<double>(where[key].size()));
  out.aggregate.add("seeds", std::move(count));
  for (size_t c : numeric_columns) {
    std::vector<double> mean, sd, min, max;
    for (const Key& key : order) {
      std::vector<double> values;
      for (const auto& [k, r] : where[key]) values.push_back(std::get<std::vector<double>>(tables[k]->columns[c])[r]);
      const Summary s = summarise(values);
      mean.push_back(s.mean), sd.push_back(s.sd), min.push_back(s.min), max.push_back(s.max);
    }
    const std::string& column = first.names[c];
    out.aggregate.add(column + "_mean", std::move(mean)).add(column + "_sd", std::move(sd));
    out.aggregate.add(column + "_min", std::move(min)).add(column + "_max", std::move(max));
  }

  // Text, so that a seed past 2^53 is written exactly.
  std::vector<std::string> seed_column;
  for (size_t k = 0; k < tables.size(); ++k) seed_column.insert(seed_column.end(), tables[k]->rows(), std::to_string(seeds[k]));
  out.per_seed.add("seed", std::move(seed_column));
  for (size_t c = 0; c < first.names.size(); ++c)
    std::visit(
        [&](const auto& column) {
          std::decay_t<decltype(column)> stacked;
          for (const Table* t : tables) {
            const auto& part = std::get<std::decay_t<decltype(column)>>(t->columns[c]);
            stacked.insert(stacked.end(), part.begin(), part.end());
          }
          out.per_seed.add(first.names[c], std::move(stacked));
        },
        first.columns[c]);
  return out;
}

}  // namespace

SeedTables aggregate_over_seeds(const std::string& name, const std::vector<uint64_t>& seeds, const std::vector<const Table*>& tables) {
  if (seeds.size() != tables.size() || tables.empty())
    throw Error(fmt::format("tables of '{}' over seeds: {} tables for {} seeds", name, tables.size(), seeds.size()));
  for (size_t k = 1; k < tables.size(); ++k)
    if (tables[k]->names != tables.front()->names)
      throw Error(fmt::format("the tables of '{}' cannot be aggregated over seeds: seed {}'s has the columns {}, but seed {}'s {}",
                              name, seeds.front(), columns_text(*tables.front()), seeds[k], columns_text(*tables[k])));
  // A column is text when it is text in any seed's table: a Table file of format version 1 (which
  // the codec still reads) wrote a text column of numerals (bottle "1", "2") bare, so it reads
  // back as numbers and differs in kind from a fresh table. The numbers are printed as the CSV
  // writer prints them, so such a "1" reads "1" again and the rows match.
  std::vector<Table> normalised;
  for (const Table* t : tables) normalised.push_back(*t);
  for (size_t c = 0; c < normalised.front().names.size(); ++c) {
    const bool text = std::any_of(normalised.begin(), normalised.end(),
                                  [&](const Table& t) { return std::holds_alternative<std::vector<std::string>>(t.columns[c]); });
    for (Table& t : normalised)
      if (const auto* numbers = std::get_if<std::vector<double>>(&t.columns[c]); text && numbers) {
        std::vector<std::string> cells;
        for (double v : *numbers) cells.push_back(fmt::format("{}", v));
        t.columns[c] = std::move(cells);
      }
  }
  std::vector<const Table*> same;
  for (const Table& t : normalised) same.push_back(&t);
  return aggregate_matched(name, seeds, same);
}

}  // namespace v0
}  // namespace pipeline
