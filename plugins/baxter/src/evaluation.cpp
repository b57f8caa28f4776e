#include "evaluation.h"

#include "paper_tables.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace pipeline::baxter {

const char* outcome_name(Outcome o) {
  switch (o) {
    case Outcome::Success: return "success";
    case Outcome::SuccessExtra: return "success (extra actions)";
    case Outcome::SuccessWrong: return "success (wrong actions)";
    case Outcome::FailureAction: return "failure (action)";
    case Outcome::FailureExecution: return "failure (execution)";
  }
  return "";
}

Demonstrations read_demonstrations(const std::filesystem::path& dir) {
  const auto mapping_path = dir / "annotation_mapping.txt", sentences_path = dir / "sentences.txt";
  std::ifstream mapping(mapping_path);
  if (!mapping) throw Error(fmt::format("{}: cannot open", mapping_path.string()));
  std::map<int, std::string> names;
  std::string line;
  for (size_t n = 1; std::getline(mapping, line); ++n) {
    if (line.empty()) continue;
    const auto comma = line.find(',');
    if (comma == std::string::npos) throw Error(fmt::format("{}: line {} is not 'name,id'", mapping_path.string(), n));
    try {
      names[std::stoi(line.substr(comma + 1)) - 1] = line.substr(0, comma);  // terminals are ids - 1
    } catch (const std::exception&) {
      throw Error(fmt::format("{}: line {} has no numeric id", mapping_path.string(), n));
    }
  }
  std::ifstream in(sentences_path);
  if (!in) throw Error(fmt::format("{}: cannot open", sentences_path.string()));
  std::vector<std::string> lines;
  while (std::getline(in, line)) lines.push_back(line);
  // Terminal count and ids, a blank line, the sentence count, then one sentence a line.
  size_t i = 0;
  while (i < lines.size() && !lines[i].empty()) ++i;
  i += 2;
  Demonstrations demos;
  for (; i < lines.size(); ++i) {
    if (lines[i].find('[') == std::string::npos) continue;
    std::stringstream ss(lines[i]);
    std::vector<std::string> seq;
    std::string token;
    while (ss >> token) {
      if (token.front() == '[' || token.back() == ']') continue;
      int id = 0;
      try {
        id = std::stoi(token);
      } catch (const std::exception&) {
        throw Error(fmt::format("{}: line {}: '{}' is not a terminal id", sentences_path.string(), i + 1, token));
      }
      if (!names.count(id)) throw Error(fmt::format("{}: line {}: terminal {} has no name", sentences_path.string(), i + 1, id));
      seq.push_back(names[id]);
    }
    if (!seq.empty()) demos.insert(seq);
  }
  if (demos.empty()) throw Error(fmt::format("{}: no sentences", sentences_path.string()));
  return demos;
}

std::set<std::string> wrong_actions(LockType lock) {
  switch (lock) {
    case LockType::None: return {"push", "neutral", "pinch", "unpinch"};
    case LockType::PushAndTwist: return {"pinch", "unpinch"};
    case LockType::PinchAndTwist: return {"push", "neutral"};
  }
  return {};
}

bool demonstrates(const std::vector<std::string>& sequence, LockType lock) {
  const auto uses = [&](const char* action) { return std::find(sequence.begin(), sequence.end(), action) != sequence.end(); };
  const bool push = uses("push"), pinch = uses("pinch");
  switch (lock) {
    case LockType::None: return !push && !pinch;
    case LockType::PushAndTwist: return push && !pinch;
    case LockType::PinchAndTwist: return pinch && !push;
  }
  return false;
}

Outcome classify(const TrialRecord& t, LockType lock, const Demonstrations& demos) {
  if (!t.opened) return t.opens_nominally ? Outcome::FailureExecution : Outcome::FailureAction;
  if (demos.count(t.actions) && demonstrates(t.actions, lock)) return Outcome::Success;
  const auto wrong = wrong_actions(lock);
  for (const auto& a : t.actions)
    if (wrong.count(a)) return Outcome::SuccessWrong;
  return Outcome::SuccessExtra;
}

Proportion wilson(size_t k, size_t n) {
  if (n == 0) return {};
  const double z = 1.959963984540054, p = static_cast<double>(k) / static_cast<double>(n), nn = static_cast<double>(n);
  const double centre = (p + z * z / (2 * nn)) / (1 + z * z / nn);
  const double half = z * std::sqrt(p * (1 - p) / nn + z * z / (4 * nn * nn)) / (1 + z * z / nn);
  return {p, std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

namespace {

// A row of a paper's table: its label and the outcome classes it counts.
struct Row {
  std::string label;
  std::vector<Outcome> classes;
};

// A method's rows in a paper's table. Methods whose tables share a title share one table, each
// row named by the method's label, as the mirroring paper's Table 1 has rows B and M.
struct Shape {
  std::string title;
  std::vector<Row> rows;
  std::string method_label;  // empty: the table is this method's alone
};

Shape shape(const std::string& method) {
  const Row success{"success", {Outcome::Success}}, failure_action{"failure (action)", {Outcome::FailureAction}},
      failure_execution{"failure (execution)", {Outcome::FailureExecution}};
  const std::vector<Row> four{success, {"success (extra/wrong)", {Outcome::SuccessExtra, Outcome::SuccessWrong}},
                              failure_action, failure_execution};
  const std::vector<Row> five{success, {"success (extra actions)", {Outcome::SuccessExtra}},
                              {"success (wrong actions)", {Outcome::SuccessWrong}}, failure_action, failure_execution};
  const Row rate{"success rate", {Outcome::Success, Outcome::SuccessExtra, Outcome::SuccessWrong}};
  const std::string table1 = "Mirroring paper, Table 1: success rate, B the trajectory baseline, M mirroring";
  if (method == "baseline") return {table1, {rate}, "B"};
  if (method == "mirroring") return {table1, {rate}, "M"};
  if (method == "top_down") return {"Compatibility paper, Table I: top-down only planning", four, ""};
  if (method == "bottom_up") return {"Compatibility paper, Table II: bottom-up only planning", four, ""};
  if (method == "combined") return {"Compatibility paper, Table III: top-down and bottom-up planning", four, ""};
  if (method == "sampling") return {"Thesis, Table 7.1: sampling sequences from the T-AOG", five, ""};
  if (method == "online") return {"Thesis, Table 7.2: online learning", five, ""};
  return {"Method " + method, four, ""};
}

std::string percent(double p) { return fmt::format("{:.1f}%", 100 * p); }

}  // namespace

Tables make_tables(const TrialRecords& trials, const BottleWorld& world, const Demonstrations& demos) {
  // method -> bottle id -> outcome -> count
  std::map<std::string, std::map<std::string, std::map<Outcome, size_t>>> counts;
  std::map<std::string, std::map<std::string, size_t>> totals;
  for (const auto& t : trials.trials) {
    const BottleSpec& b = world.bottle(t.bottle);
    ++counts[t.method][t.bottle][classify(t, b.lock, demos)];
    ++totals[t.method][t.bottle];
  }
  Tables out;
  std::vector<std::string> method, bottle, outcome;
  std::vector<double> count, n, rate, low, high, paper, inside;
  std::string md;
  // The papers' order: mirroring Table 1, compatibility Tables I-III, thesis 7.1-7.2, then others.
  std::vector<std::string> order{"baseline", "mirroring", "top_down", "bottom_up", "combined", "sampling", "online"};
  for (const auto& [m, _] : counts)
    if (std::find(order.begin(), order.end(), m) == order.end()) order.push_back(m);
  std::vector<std::string> present;
  for (const std::string& m : order)
    if (counts.count(m)) present.push_back(m);
  for (size_t first = 0; first < present.size();) {
    // The methods of one table, and the bottles any of them ran.
    const std::string title = shape(present[first]).title;
    size_t last = first;
    std::set<std::string> bottle_ids;
    for (; last < present.size() && shape(present[last]).title == title; ++last)
      for (const auto& [id, _] : counts.at(present[last])) bottle_ids.insert(id);
    size_t table_cells = 0, table_inside = 0;
    md += "### " + title + "\n\n| |";
    for (const std::string& id : bottle_ids) md += fmt::format(" Bottle {} |", world.bottle(id).number);
    md += "\n|---|";
    for (size_t i = 0; i < bottle_ids.size(); ++i) md += "---|";
    md += "\n";
    for (size_t t = first; t < last; ++t) {
      const std::string& m = present[t];
      const Shape table = shape(m);
      for (const Row& row : table.rows) {
        md += "| " + (table.method_label.empty() ? row.label : table.method_label) + " |";
        for (const std::string& id : bottle_ids) {
          const auto classes = counts.at(m).find(id);
          if (classes == counts.at(m).end()) {
            md += " |";
            continue;
          }
          size_t k = 0;
          for (Outcome c : row.classes) k += classes->second.count(c) ? classes->second.at(c) : 0;
          const size_t total = totals[m][id];
          const Proportion p = wilson(k, total);
          const auto reported = paper_value(m, row.label, world.bottle(id).number);
          md += fmt::format(" {} [{:.1f}, {:.1f}] ({}/{})", percent(p.rate), 100 * p.low, 100 * p.high, k, total);
          double in = std::nan("");
          if (reported) {
            in = *reported >= p.low - 1e-9 && *reported <= p.high + 1e-9;
            ++table_cells;
            table_inside += in > 0;
            md += fmt::format("; paper {} {}", percent(*reported), in > 0 ? "(in)" : "(out)");
          }
          md += " |";
          method.push_back(m);
          bottle.push_back(id);
          outcome.push_back(row.label);
          count.push_back(static_cast<double>(k));
          n.push_back(static_cast<double>(total));
          rate.push_back(p.rate);
          low.push_back(p.low);
          high.push_back(p.high);
          paper.push_back(reported ? *reported : std::nan(""));
          inside.push_back(in);
        }
        md += "\n";
      }
    }
    md += "\nCells: rate [95% Wilson interval] (count/trials); the paper's value, in or out of the interval.";
    if (table_cells) md += fmt::format(" The paper's value lies inside the interval in {} of {} cells.", table_inside, table_cells);
    md += "\n\n";
    out.paper_cells += table_cells;
    out.paper_inside += table_inside;
    first = last;
  }
  if (out.paper_cells)
    md += fmt::format("In all: the paper's value lies inside the 95% interval in {} of {} cells.\n", out.paper_inside,
                      out.paper_cells);
  out.cells.add("method", method).add("bottle", bottle).add("outcome", outcome).add("count", count).add("trials", n);
  out.cells.add("rate", rate).add("ci_low", low).add("ci_high", high).add("paper", paper).add("paper_inside", inside);
  out.markdown = md;
  return out;
}

}  // namespace pipeline::baxter
