#include "tu_learner.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <random>
#include <set>

namespace pipeline::grammar {
namespace {

double xl(double n) { return n > 0 ? n * std::log(n) : 0.0; }

// Gains closer than this count as equal (notes, section 10).
bool same(double a, double b) { return std::fabs(a - b) <= 1e-9 * std::max(1.0, std::max(std::fabs(a), std::fabs(b))); }

enum class Kind { Terminal, And, Or };

struct Symbol {
  Kind kind = Kind::Terminal;
  std::string name;
  std::vector<int> children;   // And: [left Or, right Or]; Or: alternatives in id order
  std::vector<double> weights; // Or: raw counts
  int and_parent = -1;         // Or: its And node
  int slot = -1;               // Or: 0 = left, 1 = right
  std::vector<int> or_parents; // the Or nodes this symbol is a child of, in attach order
};

struct Instance {
  int type = 0;
  int start = 0, end = 0;
  int parent = -1;
  int left = -1, right = -1;  // children of reduced instances
  int sample = 0;
};

struct Appearance {
  int sample = 0;
  size_t position = 0;  // of the left element in the sample's top-level sequence
  int context = 0;
};

struct Cell {
  std::vector<Appearance> appearances;
  std::map<int, int> contexts;  // context id -> appearances with it
};

struct Bicluster {
  std::vector<int> rows, cols;  // sorted ids
  double gain = 0;
  double size = 0;  // S, the number of appearances
  bool operator<(const Bicluster& o) const { return std::tie(rows, cols) < std::tie(o.rows, o.cols); }
};

// jAOG's comparator for "smaller" biclusters: fewer columns, column ids, fewer rows, row ids.
bool smaller(const Bicluster& a, const Bicluster& b) {
  if (a.cols.size() != b.cols.size()) return a.cols.size() < b.cols.size();
  if (a.cols != b.cols) return a.cols < b.cols;
  if (a.rows.size() != b.rows.size()) return a.rows.size() < b.rows.size();
  return a.rows < b.rows;
}

// The candidate ranking of section 10: gain, then more appearances, then fewer symbols, then ids.
bool better(const Bicluster& a, const Bicluster& b) {
  if (!same(a.gain, b.gain)) return a.gain > b.gain;
  if (a.size != b.size) return a.size > b.size;
  const size_t sa = a.rows.size() + a.cols.size(), sb = b.rows.size() + b.cols.size();
  if (sa != sb) return sa < sb;
  return std::tie(a.rows, a.cols) < std::tie(b.rows, b.cols);
}

bool contains(const std::vector<int>& sorted, int v) { return std::binary_search(sorted.begin(), sorted.end(), v); }

class Learner {
 public:
  Learner(const Corpus& corpus, const TuLearnerOptions& options) : options_(options) {
    if (options.context_range < 0) throw Error("grammar induction: context_range must be >= 0");
    for (const std::string& s : corpus.symbols) symbols_.push_back(Symbol{Kind::Terminal, s, {}, {}, -1, -1, {}});
    for (size_t s = 0; s < corpus.sentences.size(); ++s) {
      if (corpus.sentences[s].empty()) throw Error(fmt::format("grammar induction: sentence {} is empty", s + 1));
      std::vector<int> top;
      for (size_t i = 0; i < corpus.sentences[s].size(); ++i) {
        top.push_back(static_cast<int>(instances_.size()));
        instances_.push_back(Instance{corpus.sentences[s][i], static_cast<int>(i), static_cast<int>(i), -1, -1, -1,
                                      static_cast<int>(s)});
      }
      top_.push_back(std::move(top));
    }
  }

  TuLearnerResult run() {
    while (step()) {
    }
    return finish();
  }

  // The grammar of the current state, as if learning stopped here.
  TuLearnerResult result() const { return Learner(*this).finish(); }
  int rounds() const { return rounds_; }

  // One round: finds the candidates and learns the best. False when learning has stopped.
  bool step() { return step_with(0); }

  // One round learning the `rank`-th best candidate (0 = the best); false when there is none.
  bool step_with(size_t rank) {
    if (done_ || rounds_ >= options_.max_rounds) return done_ = true, false;
    if (!ranked_) rank_candidates();
    if (rank >= ranked_->size()) return false;
    const Bicluster chosen = (*ranked_)[rank];
    previous_.clear();
    for (const Bicluster& b : all_found_)
      if (b.rows != chosen.rows || b.cols != chosen.cols) previous_.push_back(b);
    ranked_.reset();
    ++rounds_;
    learn(chosen);
    return true;
  }

  // How many candidates of this round gain enough to be learned.
  size_t options_this_round() {
    if (done_ || rounds_ >= options_.max_rounds) return 0;
    if (!ranked_) rank_candidates();
    if (ranked_->empty()) done_ = true;
    return ranked_->size();
  }

  double total() const { return total_; }

  // Score_B of the current state (notes, section 9.2): the Or counts and the reduced corpus as
  // they stand, the objective that jAOG's gains only estimate.
  double objective() const {
    const StateCounts n = counts();
    double length = 0;
    for (const std::vector<int>& top : top_) length += static_cast<double>(top.size());
    return n.likelihood - options_.alpha * (options_.dl1 * n.or_children + options_.dl2 * length);
  }

  // The papers' posterior (feeling-the-force eq. 6, mirroring eq. 6, thesis eq. 5.1) of the grammar
  // this state outputs: ln p(X|G) - alpha ||G||, with ||G|| the size of that grammar (Score_A's
  // ||G||_A: every node's children once, so identical reduced sentences share one sentence node)
  // and the likelihood of the learner's own derivation of X (its Or counts). Score_B instead
  // charges the reduced corpus per sentence token, a size that grows with every repeated
  // demonstration, so its prior outweighs likelihood losses that this posterior does not accept.
  double posterior() const {
    const StateCounts n = counts();
    double or_children = n.or_children, and_children = 0;
    for (const Symbol& sym : symbols_)
      if (sym.kind == Kind::And) and_children += static_cast<double>(sym.children.size());
    for (const auto& [types, count] : reduced_sentences()) {
      or_children += 1;  // the start Or's alternative
      if (types.size() > 1) and_children += static_cast<double>(types.size());  // its sentence-level And node
    }
    return n.likelihood - options_.alpha * (options_.dl1 * or_children + options_.dl2 * and_children);
  }

  bool done() const { return done_; }
  // Identity of the learning state, to merge beam entries that reached the same corpus rewrite.
  std::string state_key() const {
    std::string key;
    for (const std::vector<int>& top : top_) {
      for (int i : top) key += std::to_string(instances_[static_cast<size_t>(i)].type) + ",";
      key += ";";
    }
    return key;
  }

 private:
  // The distinct reduced sentences (as symbol types) and how many sentences reduce to each.
  std::map<std::vector<int>, double> reduced_sentences() const {
    std::map<std::vector<int>, double> sentences;
    for (const std::vector<int>& top : top_) {
      std::vector<int> types;
      for (int i : top) types.push_back(instances_[static_cast<size_t>(i)].type);
      sentences[types] += 1;
    }
    return sentences;
  }

  // The derivation's log-likelihood (learned Or nodes and the start Or over the distinct reduced
  // sentences) and the learned Or nodes' children.
  struct StateCounts {
    double likelihood = 0, or_children = 0;
  };
  StateCounts counts() const {
    StateCounts n;
    for (const Symbol& sym : symbols_) {
      if (sym.kind != Kind::Or) continue;
      double w = 0;
      for (double c : sym.weights) {
        n.likelihood += xl(c);
        w += c;
      }
      n.likelihood -= xl(w);
      n.or_children += static_cast<double>(sym.children.size());
    }
    for (const auto& [types, count] : reduced_sentences()) n.likelihood += xl(count);
    n.likelihood -= xl(static_cast<double>(top_.size()));
    return n;
  }

  void rank_candidates() {
    rebuild_matrix();
    all_found_ = candidates(previous_);
    std::vector<Bicluster> ok;
    for (const Bicluster& b : all_found_)
      if (b.gain >= options_.min_gain || same(b.gain, options_.min_gain)) ok.push_back(b);
    std::sort(ok.begin(), ok.end(), better);
    ranked_ = std::move(ok);
  }


  // ---- corpus and contexts -------------------------------------------------------------
  int context_id(std::vector<int> signature) {
    auto it = context_ids_.find(signature);
    if (it != context_ids_.end()) return it->second;
    const int id = static_cast<int>(context_ids_.size());
    context_ids_.emplace(std::move(signature), id);
    return id;
  }

  // The K types left of position `first` and right of position `last` in `units`, nearest first.
  int context_around(const std::vector<int>& units, size_t first, size_t last) {
    std::vector<int> signature;
    const size_t k = static_cast<size_t>(options_.context_range);
    for (size_t d = 1; d <= k && d <= first; ++d) signature.push_back(instances_[static_cast<size_t>(units[first - d])].type);
    signature.push_back(-1);
    for (size_t d = 1; d <= k && last + d < units.size(); ++d)
      signature.push_back(instances_[static_cast<size_t>(units[last + d])].type);
    return context_id(std::move(signature));
  }

  // Context of any instance, nested ones included (notes, section 2.4): expand the top-level
  // sequence along the path down to the instance, keeping the siblings on the path whole.
  int instance_context(int inst) {
    std::vector<int> path;
    for (int p = inst; p >= 0; p = instances_[static_cast<size_t>(p)].parent) path.push_back(p);
    std::vector<int> units = top_[static_cast<size_t>(instances_[static_cast<size_t>(inst)].sample)];
    for (size_t step = path.size() - 1; step > 0; --step) {
      const int node = path[step];
      auto it = std::find(units.begin(), units.end(), node);
      const Instance& n = instances_[static_cast<size_t>(node)];
      *it = n.right;
      units.insert(it, n.left);
    }
    const size_t at = static_cast<size_t>(std::find(units.begin(), units.end(), inst) - units.begin());
    return context_around(units, at, at);
  }

  void rebuild_matrix() {
    matrix_.clear();
    for (size_t s = 0; s < top_.size(); ++s) {
      const std::vector<int>& top = top_[s];
      for (size_t p = 0; p + 1 < top.size(); ++p) {
        const int r = instances_[static_cast<size_t>(top[p])].type, c = instances_[static_cast<size_t>(top[p + 1])].type;
        const int context = context_around(top, p, p + 1);
        Cell& cell = matrix_[{r, c}];
        cell.appearances.push_back(Appearance{static_cast<int>(s), p, context});
        ++cell.contexts[context];
      }
    }
    row_headers_.clear();
    col_headers_.clear();
    for (const auto& [rc, cell] : matrix_) {
      row_headers_.insert(rc.first);
      col_headers_.insert(rc.second);
    }
  }

  const Cell* cell(int r, int c) const {
    auto it = matrix_.find({r, c});
    return it == matrix_.end() ? nullptr : &it->second;
  }

  // ---- the gain of a bicluster (notes, section 4.1) --------------------------------------
  void evaluate(Bicluster& b) const {
    std::map<int, double> rs, cs, kc;
    double s = 0, cm = 0;
    for (int r : b.rows)
      for (int c : b.cols) {
        const Cell* e = cell(r, c);
        if (!e) continue;
        const double a = static_cast<double>(e->appearances.size());
        rs[r] += a;
        cs[c] += a;
        s += a;
        for (const auto& [k, n] : e->contexts) {
          kc[k] += n;
          cm += xl(n);
        }
      }
    double lg = -2 * xl(s) - cm;
    for (const auto& [r, v] : rs) lg += xl(v);
    for (const auto& [c, v] : cs) lg += xl(v);
    for (const auto& [k, v] : kc) lg += xl(v);
    const double nr = static_cast<double>(b.rows.size()), nc = static_cast<double>(b.cols.size());
    double pg = options_.alpha * (options_.dl2 * s + options_.dl3 * nr * nc - options_.dl1 * (nr + nc));
    if (options_.charge_and_node) pg -= options_.alpha * 2 * options_.dl2;
    b.gain = lg + pg;
    b.size = s;
  }

  // Appearances of symbol `v` against the other side of b.
  bool touches(const Bicluster& b, int v, bool as_row) const {
    for (int o : as_row ? b.cols : b.rows)
      if (as_row ? cell(v, o) : cell(o, v)) return true;
    return false;
  }

  // Steepest ascent by toggling one header (notes, sections 4.2 and 10).
  Bicluster climb(Bicluster b) const {
    evaluate(b);
    for (int step = 0; step < options_.max_climb_steps; ++step) {
      bool have = false;
      Bicluster best_move;
      int best_rank = 0;  // 0 remove row, 1 remove col, 2 add row, 3 add col: earlier wins ties
      int best_id = 0;
      auto consider = [&](Bicluster next, int rank, int id) {
        evaluate(next);
        const bool wins = !have || (!same(next.gain, best_move.gain) && next.gain > best_move.gain) ||
                          (same(next.gain, best_move.gain) && std::tie(rank, id) < std::tie(best_rank, best_id));
        if (wins) {
          have = true;
          best_move = std::move(next);
          best_rank = rank;
          best_id = id;
        }
      };
      for (int r : row_headers_) {
        Bicluster next = b;
        if (contains(b.rows, r)) {
          if (b.rows.size() == 1) continue;
          next.rows.erase(std::find(next.rows.begin(), next.rows.end(), r));
          consider(std::move(next), 0, r);
        } else if (touches(b, r, true)) {
          next.rows.insert(std::upper_bound(next.rows.begin(), next.rows.end(), r), r);
          consider(std::move(next), 2, r);
        }
      }
      for (int c : col_headers_) {
        Bicluster next = b;
        if (contains(b.cols, c)) {
          if (b.cols.size() == 1) continue;
          next.cols.erase(std::find(next.cols.begin(), next.cols.end(), c));
          consider(std::move(next), 1, c);
        } else if (touches(b, c, false)) {
          next.cols.insert(std::upper_bound(next.cols.begin(), next.cols.end(), c), c);
          consider(std::move(next), 3, c);
        }
      }
      if (!have) break;
      const bool up = best_move.gain > b.gain && !same(best_move.gain, b.gain);
      const bool tie_shrinks = same(best_move.gain, b.gain) && smaller(best_move, b);
      if (!up && !tie_shrinks) break;
      b = std::move(best_move);
    }
    return b;
  }

  // All local optima of this round: warm starts from last round, then cell seeds by size.
  std::vector<Bicluster> candidates(const std::vector<Bicluster>& previous) const {
    std::set<Bicluster> found;
    auto add = [&](const Bicluster& b) { found.insert(b); };
    for (const Bicluster& old : previous) {
      Bicluster b;
      for (int r : old.rows)
        if (row_headers_.count(r)) b.rows.push_back(r);
      for (int c : old.cols)
        if (col_headers_.count(c)) b.cols.push_back(c);
      if (!b.rows.empty() && !b.cols.empty()) add(climb(b));
    }
    std::vector<std::pair<int, int>> seeds;
    for (const auto& [rc, c] : matrix_) seeds.push_back(rc);
    std::stable_sort(seeds.begin(), seeds.end(), [&](const auto& a, const auto& b) {
      return matrix_.at(a).appearances.size() > matrix_.at(b).appearances.size();
    });
    for (const auto& [r, c] : seeds) {
      if (!options_.climb_from_every_cell) {
        bool covered = false;
        for (const Bicluster& b : found) covered = covered || (contains(b.rows, r) && contains(b.cols, c));
        if (covered) continue;
      }
      add(climb(Bicluster{{r}, {c}, 0, 0}));
    }
    return {found.begin(), found.end()};
  }

  // ---- grammar growth (notes, section 5) -------------------------------------------------
  int new_symbol(Symbol s) {
    symbols_.push_back(std::move(s));
    return static_cast<int>(symbols_.size()) - 1;
  }

  void add_child(int orn, int child, double weight) {
    Symbol& o = symbols_[static_cast<size_t>(orn)];
    auto it = std::find(o.children.begin(), o.children.end(), child);
    if (it != o.children.end()) {
      o.weights[static_cast<size_t>(it - o.children.begin())] += weight;
      return;
    }
    o.children.push_back(child);
    o.weights.push_back(weight);
    symbols_[static_cast<size_t>(child)].or_parents.push_back(orn);
  }

  double& weight(int orn, int child) {
    Symbol& o = symbols_[static_cast<size_t>(orn)];
    auto it = std::find(o.children.begin(), o.children.end(), child);
    return o.weights[static_cast<size_t>(it - o.children.begin())];
  }

  // One count less for a conflicting appearance; a child whose count reaches 0 is removed.
  void decrement(int orn, int child) {
    double& w = weight(orn, child);
    if ((w -= 1) > 0) return;
    Symbol& o = symbols_[static_cast<size_t>(orn)];
    const size_t k = static_cast<size_t>(std::find(o.children.begin(), o.children.end(), child) - o.children.begin());
    o.children.erase(o.children.begin() + static_cast<long>(k));
    o.weights.erase(o.weights.begin() + static_cast<long>(k));
    auto& parents = symbols_[static_cast<size_t>(child)].or_parents;
    parents.erase(std::find(parents.begin(), parents.end(), orn));
  }

  // Replaces the top-level pair at `position` of `sample` by one instance of `type`.
  int reduce(int sample, size_t position, int type) {
    std::vector<int>& top = top_[static_cast<size_t>(sample)];
    const int x = top[position], y = top[position + 1];
    const int z = static_cast<int>(instances_.size());
    instances_.push_back(Instance{type, instances_[static_cast<size_t>(x)].start, instances_[static_cast<size_t>(y)].end, -1,
                                  x, y, sample});
    instances_[static_cast<size_t>(x)].parent = z;
    instances_[static_cast<size_t>(y)].parent = z;
    top[position] = z;
    top.erase(top.begin() + static_cast<long>(position) + 1);
    and_instances_[type].push_back(z);
    return z;
  }

  // Reduces every top-level pair (x, y) with type(x) in `left` and type(y) in `right` into an
  // instance of `and_node`, each sample left to right, taking the leftmost non-overlapping pairs.
  // An overlapping pair costs its Or counts one (notes, sections 5.2 and 10).
  std::vector<int> reduce_all(const std::vector<int>& left, const std::vector<int>& right, int and_node, int left_or,
                              int right_or) {
    std::vector<int> created;
    for (size_t s = 0; s < top_.size(); ++s) {
      std::vector<std::pair<int, int>> pairs;
      const std::vector<int>& top = top_[s];
      for (size_t p = 0; p + 1 < top.size(); ++p)
        if (contains(left, instances_[static_cast<size_t>(top[p])].type) &&
            contains(right, instances_[static_cast<size_t>(top[p + 1])].type))
          pairs.emplace_back(top[p], top[p + 1]);
      std::set<int> consumed;
      for (const auto& [x, y] : pairs) {
        if (consumed.count(x) || consumed.count(y)) {
          decrement(left_or, instances_[static_cast<size_t>(x)].type);
          decrement(right_or, instances_[static_cast<size_t>(y)].type);
          continue;
        }
        const size_t pos = static_cast<size_t>(std::find(top_[s].begin(), top_[s].end(), x) - top_[s].begin());
        created.push_back(reduce(static_cast<int>(s), pos, and_node));
        consumed.insert(x);
        consumed.insert(y);
      }
    }
    rebuild_matrix();
    return created;
  }

  void learn(const Bicluster& b) {
    std::map<int, double> rs, cs;
    for (int r : b.rows)
      for (int c : b.cols)
        if (const Cell* e = cell(r, c)) {
          rs[r] += static_cast<double>(e->appearances.size());
          cs[c] += static_cast<double>(e->appearances.size());
        }
    const int left = new_symbol(Symbol{Kind::Or, "", {}, {}, -1, 0, {}});
    const int right = new_symbol(Symbol{Kind::Or, "", {}, {}, -1, 1, {}});
    const int n = new_symbol(Symbol{Kind::And, "", {left, right}, {}, -1, -1, {}});
    symbols_[static_cast<size_t>(left)].and_parent = n;
    symbols_[static_cast<size_t>(right)].and_parent = n;
    for (int r : b.rows)
      if (rs[r] > 0) add_child(left, r, rs[r]);
    for (int c : b.cols)
      if (cs[c] > 0) add_child(right, c, cs[c]);
    total_ += b.gain;
    ++fragments_;
    trace_.push_back(fmt::format("fragment And{} = ({}) x ({}): gain {:.6f} over {} appearances", n, names(b.rows),
                                 names(b.cols), b.gain, b.size));
    reduce_all(b.rows, b.cols, n, left, right);
    attach(n);
  }

  std::string names(const std::vector<int>& ids) const {
    std::string out;
    for (int i : ids) out += (out.empty() ? "" : " | ") + display(i);
    return out;
  }
  std::string display(int i) const {
    const Symbol& s = symbols_[static_cast<size_t>(i)];
    return s.kind == Kind::Terminal ? s.name : fmt::format("{}{}", s.kind == Kind::And ? "And" : "Or", i);
  }

  // Section 5.3: offer N to the Or nodes next to it.
  void attach(int n) {
    std::set<int> targets;
    for (const auto& [rc, c] : matrix_) {
      if (rc.first == n)
        for (int q : symbols_[static_cast<size_t>(rc.second)].or_parents) targets.insert(q);
      if (rc.second == n)
        for (int q : symbols_[static_cast<size_t>(rc.first)].or_parents) targets.insert(q);
    }
    for (int q : targets) try_attach(n, q);
  }

  void try_attach(int n, int q) {
    const Symbol& qs = symbols_[static_cast<size_t>(q)];
    if (qs.and_parent < 0) return;
    const int parent = qs.and_parent;
    const int other = symbols_[static_cast<size_t>(parent)].children[qs.slot == 0 ? 1 : 0];
    const bool n_left = qs.slot == 1;  // Q is the right slot: N would join the left one
    const std::vector<int>& other_children = symbols_[static_cast<size_t>(other)].children;
    if (std::find(other_children.begin(), other_children.end(), n) != other_children.end()) return;
    const std::vector<int> qchildren = qs.children;
    const std::vector<double> qweights = qs.weights;
    std::vector<double> a(qchildren.size(), 0.0);
    double s = 0, w_total = 0, cm = 0;
    std::map<int, double> h;
    for (size_t k = 0; k < qchildren.size(); ++k) {
      w_total += qweights[k];
      const Cell* e = n_left ? cell(n, qchildren[k]) : cell(qchildren[k], n);
      if (!e) continue;
      a[k] = static_cast<double>(e->appearances.size());
      s += a[k];
      for (const auto& [ctx, count] : e->contexts) {
        h[ctx] += count;
        cm += xl(count);
      }
    }
    if (s == 0) return;
    double lhg1 = xl(s) + 2 * xl(w_total) - 2 * xl(w_total + s);
    for (size_t k = 0; k < qchildren.size(); ++k)
      if (a[k] > 0) lhg1 += xl(qweights[k] + a[k]) - xl(qweights[k]);
    std::map<int, double> h0;
    for (int inst : and_instances_[parent]) h0[instance_context(inst)] += 1;
    double lhg2 = -cm;
    for (const auto& [ctx, count] : h) lhg2 += xl(h0[ctx] + count) - xl(h0[ctx]);
    const double prior =
        options_.alpha * (-options_.dl1 + options_.dl2 * s + options_.dl3 * static_cast<double>(qchildren.size()));
    const double g = lhg1 + lhg2 + prior;
    if (g < options_.min_gain && !same(g, options_.min_gain)) return;

    add_child(other, n, s);
    for (size_t k = 0; k < qchildren.size(); ++k)
      if (a[k] > 0) weight(q, qchildren[k]) += a[k];
    total_ += g;
    ++attachments_;
    trace_.push_back(fmt::format("attach And{} to Or{} of And{}: gain {:.6f} over {} appearances", n, other, parent, g, s));
    const std::vector<int> left = n_left ? std::vector<int>{n} : qchildren;
    const std::vector<int> right = n_left ? qchildren : std::vector<int>{n};
    std::vector<int> sorted_left = left, sorted_right = right;
    std::sort(sorted_left.begin(), sorted_left.end());
    std::sort(sorted_right.begin(), sorted_right.end());
    const std::vector<int> created = reduce_all(sorted_left, sorted_right, parent, n_left ? other : q, n_left ? q : other);
    follow_up(created);
  }

  // Section 5.4: re-parse upward with the rules learned earlier.
  void follow_up(std::vector<int> queue) {
    for (size_t i = 0; i < queue.size(); ++i) {
      const int u = queue[i];
      if (instances_[static_cast<size_t>(u)].parent >= 0) continue;
      std::vector<int>& top = top_[static_cast<size_t>(instances_[static_cast<size_t>(u)].sample)];
      const size_t pos = static_cast<size_t>(std::find(top.begin(), top.end(), u) - top.begin());
      const std::vector<int> parents = symbols_[static_cast<size_t>(instances_[static_cast<size_t>(u)].type)].or_parents;
      for (int p : parents) {
        const Symbol& ps = symbols_[static_cast<size_t>(p)];
        if (ps.and_parent < 0) continue;
        const int and2 = ps.and_parent;
        const int other = symbols_[static_cast<size_t>(and2)].children[ps.slot == 0 ? 1 : 0];
        const bool u_left = ps.slot == 0;
        if (u_left ? pos + 1 >= top.size() : pos == 0) continue;
        const int v = top[u_left ? pos + 1 : pos - 1];
        const int vt = instances_[static_cast<size_t>(v)].type;
        const std::vector<int>& oc = symbols_[static_cast<size_t>(other)].children;
        if (std::find(oc.begin(), oc.end(), vt) == oc.end()) continue;
        weight(p, instances_[static_cast<size_t>(u)].type) += 1;
        weight(other, vt) += 1;
        total_ += options_.alpha * options_.dl2;
        trace_.push_back(fmt::format("follow-up reduction into And{}", and2));
        queue.push_back(reduce(instances_[static_cast<size_t>(u)].sample, u_left ? pos : pos - 1, and2));
        break;
      }
    }
    rebuild_matrix();
  }

  // ---- output (notes, section 6) ----------------------------------------------------------
  TuLearnerResult finish() {
    // Sentence-level And nodes, shared between identical reduced sentences.
    std::map<std::vector<int>, int> sentence_nodes;
    std::vector<int> top_symbol;
    for (const std::vector<int>& top : top_) {
      std::vector<int> types;
      for (int i : top) types.push_back(instances_[static_cast<size_t>(i)].type);
      if (types.size() == 1) {
        top_symbol.push_back(types[0]);
        continue;
      }
      auto it = sentence_nodes.find(types);
      if (it == sentence_nodes.end()) {
        const int id = new_symbol(Symbol{Kind::And, "", types, {}, -1, -1, {}});
        it = sentence_nodes.emplace(types, id).first;
      }
      top_symbol.push_back(it->second);
    }
    std::map<int, double> start_counts;
    for (int s : top_symbol) start_counts[s] += 1;

    // Final numbering: terminals, And nodes, Or nodes (each in creation order), the start last.
    std::vector<int> index(symbols_.size(), -1);
    AndOrGrammar g;
    for (Kind kind : {Kind::Terminal, Kind::And, Kind::Or})
      for (size_t i = 0; i < symbols_.size(); ++i)
        if (symbols_[i].kind == kind) {
          index[i] = static_cast<int>(g.nodes.size());
          GrammarNode node;
          node.kind = kind == Kind::Terminal ? GrammarNodeKind::Terminal : kind == Kind::And ? GrammarNodeKind::And : GrammarNodeKind::Or;
          if (kind == Kind::Terminal) node.name = symbols_[i].name;
          g.nodes.push_back(std::move(node));
        }
    for (size_t i = 0; i < symbols_.size(); ++i) {
      GrammarNode& node = g.nodes[static_cast<size_t>(index[i])];
      for (int c : symbols_[i].children) node.children.push_back(index[static_cast<size_t>(c)]);
      node.counts = symbols_[i].weights;
    }
    GrammarNode start;
    start.kind = GrammarNodeKind::Or;
    std::vector<std::pair<int, double>> alternatives;
    for (const auto& [s, count] : start_counts) alternatives.emplace_back(index[static_cast<size_t>(s)], count);
    std::sort(alternatives.begin(), alternatives.end());
    for (const auto& [node, count] : alternatives) {
      start.children.push_back(node);
      start.counts.push_back(count);
    }
    g.start = static_cast<int>(g.nodes.size());
    g.nodes.push_back(std::move(start));
    g.validate();
    TuLearnerResult result;
    result.grammar = std::move(g);
    result.total_gain = total_;
    result.fragments = fragments_;
    result.attachments = attachments_;
    result.trace = std::move(trace_);
    return result;
  }

  TuLearnerOptions options_;
  std::vector<Symbol> symbols_;
  std::vector<Instance> instances_;
  std::vector<std::vector<int>> top_;
  std::map<std::pair<int, int>, Cell> matrix_;
  std::set<int> row_headers_, col_headers_;
  std::map<std::vector<int>, int> context_ids_;
  std::map<int, std::vector<int>> and_instances_;
  double total_ = 0;
  int fragments_ = 0, attachments_ = 0;
  std::vector<std::string> trace_;
  std::vector<Bicluster> previous_, all_found_;
  std::optional<std::vector<Bicluster>> ranked_;
  int rounds_ = 0;
  bool done_ = false;
};

// jAOG's learner beam (notes, section 7): every unfinished learner forks one copy per fragment
// among its `beam` best; the beam keeps the `beam` learners with the best objective. jAOG ranks by
// its summed gain estimates instead; we rank by Score_B itself, which those gains approximate.
// Returns the best learner where learning stopped.
Learner learn_with_beam(const Corpus& corpus, const TuLearnerOptions& options) {
  std::vector<Learner> beam{Learner(corpus, options)};
  for (int round = 0; round < options.max_rounds; ++round) {
    std::vector<Learner> next;
    bool grew = false;
    for (Learner& l : beam) {
      const size_t n = std::min(l.options_this_round(), static_cast<size_t>(options.beam_size));
      if (n == 0) {
        next.push_back(std::move(l));
        continue;
      }
      for (size_t k = 0; k < n; ++k) {
        Learner fork = k + 1 < n ? Learner(l) : Learner(std::move(l));
        fork.step_with(k);
        next.push_back(std::move(fork));
        grew = true;
      }
    }
    if (!grew) {
      beam = std::move(next);
      break;
    }
    // Best objective first; ties keep the earlier (better-ranked) fork. Equal rewrites merge.
    std::stable_sort(next.begin(), next.end(), [](const Learner& a, const Learner& b) {
      return !same(a.objective(), b.objective()) && a.objective() > b.objective();
    });
    beam.clear();
    std::set<std::string> seen;
    for (Learner& l : next) {
      if (beam.size() >= static_cast<size_t>(options.beam_size)) break;
      if (seen.insert(l.state_key()).second) beam.push_back(std::move(l));
    }
  }
  Learner best = std::move(beam.front());
  while (best.step()) {
  }
  return best;
}

// The search's incumbent: the learner state of highest posterior (Learner::posterior, the papers'
// eq. 6) among every state offered, with the fragment ranks that led to it. Strictly better wins,
// so ties keep the earlier state.
class BestState {
 public:
  explicit BestState(Learner first) : state_(std::move(first)), score_(state_.posterior()) {}

  bool offer(const Learner& l, const std::vector<int>& path, int restart = -1) {
    const double p = l.posterior();
    if (!(p > score_) || same(p, score_)) return false;
    state_ = l;
    score_ = p;
    path_ = path;
    restart_ = restart;
    return true;
  }
  const Learner& state() const { return state_; }
  const std::vector<int>& path() const { return path_; }
  int restart() const { return restart_; }

 private:
  Learner state_;
  double score_;
  std::vector<int> path_;
  int restart_ = -1;
};

// Learns the best fragment in every round until learning stops, offering every state on the way.
bool follow_greedy(Learner learner, std::vector<int> path, BestState& best) {
  bool improved = false;
  for (;;) {
    improved = best.offer(learner, path) || improved;
    if (learner.options_this_round() == 0) return improved;
    learner.step_with(0);
    path.push_back(0);
  }
}

// Restarts of the greedy search along randomly chosen near-best fragments; every state they pass
// competes for `best`.
void learn_with_restarts(const Corpus& corpus, const TuLearnerOptions& options, BestState& best) {
  std::mt19937_64 rng(options.seed);
  for (int r = 0; r < options.restarts; ++r) {
    Learner learner(corpus, options);
    std::vector<int> path;
    best.offer(learner, path, r);
    for (size_t n; (n = learner.options_this_round()) > 0;) {
      const size_t k = std::min(n, static_cast<size_t>(options.restart_choices));
      path.push_back(static_cast<int>(std::uniform_int_distribution<size_t>(0, k - 1)(rng)));
      learner.step_with(static_cast<size_t>(path.back()));
      best.offer(learner, path, r);
    }
  }
}

// Completes a learner along `path` (the rank of the fragment to learn in each round; rounds
// past the path learn the best), recording the state before every round.
struct Walk {
  std::vector<Learner> before;  // before[r]: the state before round r; the last: where learning stopped
  std::vector<int> path;        // the ranks actually learned
};

Walk walk(Learner learner, const std::vector<int>& path) {
  Walk w;
  for (size_t r = 0;; ++r) {
    const size_t n = learner.options_this_round();
    if (n == 0) break;
    w.before.push_back(learner);
    const size_t rank = r < path.size() ? std::min(static_cast<size_t>(path[r]), n - 1) : 0;
    learner.step_with(rank);
    w.path.push_back(static_cast<int>(rank));
  }
  w.before.push_back(std::move(learner));
  return w;
}

// Offers every state of `w`; `prefix` holds the ranks of the rounds before it.
bool offer_walk(const Walk& w, const std::vector<int>& prefix, BestState& best) {
  bool improved = false;
  std::vector<int> path = prefix;
  for (size_t r = 0; r < w.before.size(); ++r) {
    improved = best.offer(w.before[r], path) || improved;
    if (r < w.path.size()) path.push_back(w.path[r]);
  }
  return improved;
}

// Limited discrepancy search over fragment choices, repeated from the best state found.
class DiscrepancySearch {
 public:
  DiscrepancySearch(const Corpus& corpus, const TuLearnerOptions& options, BestState& best)
      : corpus_(corpus), options_(options), best_(best) {}

  // Returns the passes that improved.
  int run() {
    std::vector<int> path;
    int passes = 0;
    // One departure at a time while that improves (cheap); more only where one no longer does.
    int depth = 1;
    while (passes < options_.discrepancy_passes) {
      const Walk current = walk(Learner(corpus_, options_), path);
      bool improved = offer_walk(current, {}, best_);
      improved = explore(current, 0, {}, depth) || improved;
      if (!improved) {
        if (depth >= options_.discrepancies) break;
        ++depth;
        continue;
      }
      path = best_.path();
      ++passes;
      depth = 1;
    }
    return passes;
  }

 private:
  // Every path that leaves `w` at one round from `from` on, then learns the best fragments, with
  // up to `depth - 1` further departures; `prefix` holds the ranks of the rounds before `w`.
  bool explore(const Walk& w, size_t from, const std::vector<int>& prefix, int depth) {
    bool improved = false;
    for (size_t r = from; r + 1 < w.before.size(); ++r) {
      Learner at = w.before[r];
      const size_t n = std::min(at.options_this_round(), static_cast<size_t>(options_.discrepancy_choices));
      for (size_t k = 0; k < n; ++k) {
        if (static_cast<int>(k) == w.path[r]) continue;
        std::vector<int> path = prefix;
        path.insert(path.end(), w.path.begin(), w.path.begin() + static_cast<std::ptrdiff_t>(r));
        path.push_back(static_cast<int>(k));
        Learner fork = at;
        fork.step_with(k);
        if (depth <= 1) {
          improved = follow_greedy(std::move(fork), path, best_) || improved;
          continue;
        }
        const Walk tail = walk(std::move(fork), {});
        improved = offer_walk(tail, path, best_) || improved;
        improved = explore(tail, 0, path, depth - 1) || improved;
      }
    }
    return improved;
  }

  const Corpus& corpus_;
  TuLearnerOptions options_;
  BestState& best_;
};

}  // namespace

TuLearnerResult learn_tu(const Corpus& corpus, const TuLearnerOptions& options) {
  if (corpus.sentences.empty()) throw Error("grammar induction: the corpus has no sentences");
  if (options.beam_size < 1) throw Error("grammar induction: beam_size must be at least 1");
  if (options.restarts < 0) throw Error("grammar induction: restarts must be >= 0");
  if (options.restart_choices < 1) throw Error("grammar induction: restart_choices must be at least 1");
  if (options.discrepancy_choices < 0 || options.discrepancy_passes < 0 || options.discrepancies < 1)
    throw Error("grammar induction: discrepancy_choices and discrepancy_passes must be >= 0, discrepancies >= 1");
  Learner searched = options.beam_size > 1 ? learn_with_beam(corpus, options) : Learner(corpus, options);
  if (options.beam_size <= 1)
    while (searched.step()) {
    }
  // jAOG's search alone: the grammar where its gains stop.
  if (options.restarts == 0 && options.discrepancy_choices < 2) return searched.result();
  // The search: every grammar it visits competes by the papers' posterior, including the states
  // before jAOG's gains stop, since those gains estimate Score_B, not that posterior.
  BestState best(std::move(searched));
  if (options.restarts > 0) learn_with_restarts(corpus, options, best);
  int passes = 0;
  if (options.discrepancy_choices >= 2) passes = DiscrepancySearch(corpus, options, best).run();
  TuLearnerResult result = best.state().result();
  result.path = best.path();
  result.restart = best.restart();
  result.passes = passes;
  return result;
}

AndOrGrammar memorising_grammar(const Corpus& corpus) {
  TuLearnerOptions none;
  none.max_rounds = 0;
  if (corpus.sentences.empty()) throw Error("grammar induction: the corpus has no sentences");
  return Learner(corpus, none).run().grammar;
}

}  // namespace pipeline::grammar
