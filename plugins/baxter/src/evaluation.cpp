#include "evaluation.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <map>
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

Outcome classify(const TrialRecord& t, LockType lock, const Demonstrations& demos) {
  if (!t.opened) return t.opens_nominally ? Outcome::FailureExecution : Outcome::FailureAction;
  if (demos.count(t.actions)) return Outcome::Success;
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

std::string cell(size_t k, size_t n) {
  const Proportion p = wilson(k, n);
  return fmt::format("{:.1f}% [{:.1f}, {:.1f}] (n={})", 100 * p.rate, 100 * p.low, 100 * p.high, n);
}

const std::map<std::string, std::string> kTitles = {
    {"baseline", "Mirroring paper, Table 1: B (trajectory baseline)"},
    {"mirroring", "Mirroring paper, Table 1: M (mirroring)"},
    {"top_down", "Compatibility paper, Table I: top-down only planning"},
    {"bottom_up", "Compatibility paper, Table II: bottom-up only planning"},
    {"combined", "Compatibility paper, Table III: top-down and bottom-up planning"},
    {"online", "Thesis, Table 7.2: online learning"},
};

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
  std::vector<double> count, n, rate, low, high;
  std::string md;
  for (const auto& [m, per_bottle] : counts) {
    const bool mirroring_paper = m == "baseline" || m == "mirroring";
    const bool thesis = m == "online";
    std::vector<Outcome> classes;
    if (mirroring_paper)
      classes = {Outcome::Success};
    else if (thesis)
      classes = {Outcome::Success, Outcome::SuccessExtra, Outcome::SuccessWrong, Outcome::FailureAction, Outcome::FailureExecution};
    else
      classes = {Outcome::Success, Outcome::SuccessExtra, Outcome::FailureAction, Outcome::FailureExecution};
    auto title = kTitles.count(m) ? kTitles.at(m) : "Method " + m;
    md += "### " + title + "\n\n| |";
    std::vector<std::string> ids;
    for (const auto& [id, _] : per_bottle) ids.push_back(id);
    for (const auto& id : ids) md += " " + fmt::format("Bottle {}", world.bottle(id).number) + " |";
    md += "\n|---|";
    for (size_t i = 0; i < ids.size(); ++i) md += "---|";
    md += "\n";
    for (Outcome c : classes) {
      std::string label = outcome_name(c);
      if (!thesis && !mirroring_paper && c == Outcome::SuccessExtra) label = "success (extra/wrong)";
      if (mirroring_paper) label = "success rate";
      md += "| " + label + " |";
      for (const auto& id : ids) {
        size_t k = per_bottle.at(id).count(c) ? per_bottle.at(id).at(c) : 0;
        if (!thesis && !mirroring_paper && c == Outcome::SuccessExtra && per_bottle.at(id).count(Outcome::SuccessWrong))
          k += per_bottle.at(id).at(Outcome::SuccessWrong);
        if (mirroring_paper)
          for (Outcome s : {Outcome::SuccessExtra, Outcome::SuccessWrong})
            if (per_bottle.at(id).count(s)) k += per_bottle.at(id).at(s);
        const size_t total = totals[m][id];
        md += " " + cell(k, total) + " |";
        const Proportion p = wilson(k, total);
        method.push_back(m);
        bottle.push_back(id);
        outcome.push_back(label);
        count.push_back(static_cast<double>(k));
        n.push_back(static_cast<double>(total));
        rate.push_back(p.rate);
        low.push_back(p.low);
        high.push_back(p.high);
      }
      md += "\n";
    }
    md += "\nCells: rate [95% Wilson interval] (number of trials).\n\n";
  }
  out.cells.add("method", method).add("bottle", bottle).add("outcome", outcome).add("count", count).add("trials", n);
  out.cells.add("rate", rate).add("ci_low", low).add("ci_high", high);
  out.markdown = md;
  return out;
}

}  // namespace pipeline::baxter
