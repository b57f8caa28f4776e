#include "earley.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <cmath>
#include <limits>

namespace pipeline::grammar {

EarleyParser::EarleyParser(std::shared_ptr<const GrammarRules> rules) : rules_(std::move(rules)) {
  const std::vector<Rule>& all = rules_->rules();
  for (size_t r = 0; r < all.size(); ++r) {
    base_.push_back(static_cast<int>(dotted_rule_.size()));
    for (size_t dot = 1; dot <= all[r].rhs.size(); ++dot) {
      dotted_rule_.push_back(static_cast<int>(r));
      const bool complete = dot == all[r].rhs.size();
      dotted_next_.push_back(complete ? kNone : all[r].rhs[dot]);
      dotted_completer_.push_back(complete && !all[r].unit());
    }
  }
  start_open_ = static_cast<int>(dotted_rule_.size());
  dotted_rule_.push_back(-1);
  dotted_next_.push_back(rules_->start());
  dotted_completer_.push_back(0);
  start_done_ = static_cast<int>(dotted_rule_.size());
  dotted_rule_.push_back(-1);
  dotted_next_.push_back(kNone);
  dotted_completer_.push_back(0);

  const size_t nt = rules_->nonterminals(), t = rules_->terminals();
  rules_first_terminal_.resize(t);
  rules_first_nonterminal_.resize(nt);
  for (size_t r = 0; r < all.size(); ++r) {
    const Symbol first = all[r].rhs[0];
    if (is_terminal_symbol(first)) rules_first_terminal_[static_cast<size_t>(terminal_of(first))].push_back(static_cast<int>(r));
    else rules_first_nonterminal_[static_cast<size_t>(first)].push_back(static_cast<int>(r));
  }
  unit_into_.resize(nt);
  left_corner_rows_.resize(nt);
  const Eigen::MatrixXd& ru = rules_->unit_closure();
  const Eigen::MatrixXd& rl = rules_->left_corner();
  for (size_t z = 0; z < nt; ++z)
    for (size_t y = 0; y < nt; ++y) {
      const auto zi = static_cast<Eigen::Index>(z), yi = static_cast<Eigen::Index>(y);
      if (ru(zi, yi) > 0) unit_into_[y].emplace_back(static_cast<int>(z), ru(zi, yi));
      if (rl(zi, yi) > 0) left_corner_rows_[z].emplace_back(static_cast<int>(y), rl(zi, yi));
    }
}

EarleyChart::EarleyChart(std::shared_ptr<const EarleyParser> parser) : parser_(std::move(parser)) { reset(); }

EarleyChart::Position& EarleyChart::new_position() {
  if (used_ == positions_.size()) positions_.emplace_back();
  Position& p = positions_[used_++];
  p.states.clear();
  p.waiting_nonterminal.assign(parser_->rules().nonterminals(), -1);
  p.waiting_terminal.assign(parser_->rules().terminals(), -1);
  p.prediction.assign(parser_->rules().nonterminals(), 0.0);
  p.end = 0;
  // Keys are dotted * stride + origin with origin <= position.
  if (stride_ < used_) {
    stride_ = std::max<size_t>(16, 2 * used_);
    slot_.assign(parser_->dotted_rule_.size() * stride_, -1);
    touched_.clear();
  }
  return p;
}

void EarleyChart::reset() {
  used_ = 0;
  words_.clear();
  log_prefix_ = 0;
  Position& p = new_position();
  p.states.push_back(State{parser_->start_open_, 0, 1.0, 1.0, -1});
  predict(0);
}

void EarleyChart::add(Position& at, int dotted, int origin, double alpha, double gamma) {
  if (dotted == parser_->start_done_) {
    at.end += alpha;
    return;
  }
  const size_t key = static_cast<size_t>(dotted) * stride_ + static_cast<size_t>(origin);
  int& slot = slot_[key];
  if (slot >= 0) {
    State& s = at.states[static_cast<size_t>(slot)];
    s.alpha += alpha;
    s.gamma += gamma;
    return;
  }
  slot = static_cast<int>(at.states.size());
  touched_.push_back(key);
  at.states.push_back(State{dotted, origin, alpha, gamma, -1});
  if (parser_->dotted_completer_[static_cast<size_t>(dotted)]) buckets_[static_cast<size_t>(origin)].push_back(slot);
}

void EarleyChart::complete(size_t k) {
  const EarleyParser& p = *parser_;
  const std::vector<Rule>& rules = p.rules().rules();
  Position& here = positions_[k];
  // Completers are processed by decreasing origin: a completed state only receives
  // contributions from completers with a later origin, so it is final when its turn comes.
  for (size_t j = k; j-- > 0;) {
    for (size_t b = 0; b < buckets_[j].size(); ++b) {
      const State done = here.states[static_cast<size_t>(buckets_[j][b])];
      const int y = rules[static_cast<size_t>(p.dotted_rule_[static_cast<size_t>(done.dotted)])].lhs;
      const Position& there = positions_[j];
      for (const auto& [z, ru] : p.unit_into_[static_cast<size_t>(y)]) {
        const double g = ru * done.gamma;
        for (int w = there.waiting_nonterminal[static_cast<size_t>(z)]; w >= 0;) {
          const State& s = there.states[static_cast<size_t>(w)];
          add(here, s.dotted + 1, s.origin, s.alpha * g, s.gamma * g);
          w = s.next_waiting;
        }
        for (int r : p.rules_first_nonterminal_[static_cast<size_t>(z)]) {
          const Rule& rule = rules[static_cast<size_t>(r)];
          const double e = there.prediction[static_cast<size_t>(rule.lhs)];
          if (e == 0) continue;
          add(here, p.base_[static_cast<size_t>(r)], static_cast<int>(j), e * rule.probability * g, rule.probability * g);
        }
      }
    }
    buckets_[j].clear();
  }
}

void EarleyChart::predict(size_t k) {
  const EarleyParser& p = *parser_;
  Position& here = positions_[k];
  for (size_t key : touched_) slot_[key] = -1;
  touched_.clear();
  // Waiting lists, and A_Z = the forward mass waiting on each nonterminal Z.
  std::vector<double>& e = here.prediction;
  for (size_t i = here.states.size(); i-- > 0;) {
    State& s = here.states[i];
    const Symbol next = p.dotted_next_[static_cast<size_t>(s.dotted)];
    if (next == EarleyParser::kNone) continue;
    if (is_terminal_symbol(next)) {
      int& head = here.waiting_terminal[static_cast<size_t>(terminal_of(next))];
      s.next_waiting = head;
      head = static_cast<int>(i);
    } else {
      int& head = here.waiting_nonterminal[static_cast<size_t>(next)];
      s.next_waiting = head;
      head = static_cast<int>(i);
    }
  }
  const size_t nt = p.rules().nonterminals();
  for (size_t z = 0; z < nt; ++z) {
    double a = 0;
    for (int w = here.waiting_nonterminal[z]; w >= 0; w = here.states[static_cast<size_t>(w)].next_waiting)
      a += here.states[static_cast<size_t>(w)].alpha;
    if (a == 0) continue;
    for (const auto& [y, rl] : p.left_corner_rows_[z]) e[static_cast<size_t>(y)] += a * rl;
  }
}

void EarleyChart::next(std::vector<double>& terminals, double& end) const {
  const EarleyParser& p = *parser_;
  const Position& here = positions_[used_ - 1];
  const std::vector<Rule>& rules = p.rules().rules();
  terminals.assign(p.rules().terminals(), 0.0);
  for (size_t t = 0; t < terminals.size(); ++t) {
    double sum = 0;
    for (int w = here.waiting_terminal[t]; w >= 0; w = here.states[static_cast<size_t>(w)].next_waiting)
      sum += here.states[static_cast<size_t>(w)].alpha;
    for (int r : p.rules_first_terminal_[t]) {
      const Rule& rule = rules[static_cast<size_t>(r)];
      sum += here.prediction[static_cast<size_t>(rule.lhs)] * rule.probability;
    }
    terminals[t] = sum;
  }
  end = here.end;
}

double EarleyChart::scan(int terminal) {
  const EarleyParser& p = *parser_;
  const std::vector<Rule>& rules = p.rules().rules();
  const size_t k = used_ - 1;
  const size_t t = static_cast<size_t>(terminal);
  {
    const Position& here = positions_[k];
    double c = 0;
    for (int w = here.waiting_terminal[t]; w >= 0; w = here.states[static_cast<size_t>(w)].next_waiting)
      c += here.states[static_cast<size_t>(w)].alpha;
    for (int r : p.rules_first_terminal_[t])
      c += here.prediction[static_cast<size_t>(rules[static_cast<size_t>(r)].lhs)] * rules[static_cast<size_t>(r)].probability;
    if (!(c > 0)) return 0;
    if (buckets_.size() < k + 1) buckets_.resize(k + 1);
    Position& next = new_position();
    const Position& prev = positions_[k];  // new_position may have grown positions_
    const double scale = 1 / c;
    for (int w = prev.waiting_terminal[t]; w >= 0;) {
      const State& s = prev.states[static_cast<size_t>(w)];
      add(next, s.dotted + 1, s.origin, s.alpha * scale, s.gamma * scale);
      w = s.next_waiting;
    }
    for (int r : p.rules_first_terminal_[t]) {
      const Rule& rule = rules[static_cast<size_t>(r)];
      const double e = prev.prediction[static_cast<size_t>(rule.lhs)];
      if (e == 0) continue;
      add(next, p.base_[static_cast<size_t>(r)], static_cast<int>(k), e * rule.probability * scale,
          rule.probability * scale);
    }
    log_prefix_ += std::log(c);
    words_.push_back(terminal);
    complete(k + 1);
    predict(k + 1);
    return c;
  }
}

double EarleyChart::log_sentence_probability() const {
  const double end = end_probability();
  if (!(end > 0) || words_.empty()) return -std::numeric_limits<double>::infinity();
  return log_prefix_ + std::log(end);
}

}  // namespace pipeline::grammar

namespace pipeline::grammar {

NextSymbols predict_next(const EarleyParser& parser, const std::vector<std::string>& prefix) {
  const std::vector<int> words = parser.rules().encode(prefix);
  // The chart keeps a shared_ptr to its parser; this one outlives the call.
  EarleyChart chart(std::shared_ptr<const EarleyParser>(&parser, [](const EarleyParser*) {}));
  for (size_t i = 0; i < words.size(); ++i)
    if (chart.scan(words[i]) == 0) {
      std::string so_far;
      for (size_t k = 0; k < i; ++k) so_far += (k ? " " : "") + prefix[k];
      throw Error(fmt::format("the prefix has probability zero: '{}' cannot follow '{}' in this grammar", prefix[i],
                              so_far.empty() ? "the start" : so_far));
    }
  NextSymbols out;
  out.symbols = parser.rules().terminal_names();
  chart.next(out.probability, out.end);
  out.log_prefix_probability = chart.log_prefix_probability();
  return out;
}

}  // namespace pipeline::grammar
