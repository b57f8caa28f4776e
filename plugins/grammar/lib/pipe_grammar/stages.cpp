#include "stages.h"

#include "adios_learner.h"
#include "adios_style_learner.h"
#include "cross_validation.h"
#include "dot_format.h"
#include "earley.h"
#include "jaog_format.h"
#include "pcfg_format.h"
#include "rules.h"
#include "sample_update.h"
#include "scores.h"
#include "span_chart.h"
#include "text_lines.h"
#include "top_down_term.h"
#include "tu_learner.h"

#include <pipe/context.h>
#include <pipe/io.h>
#include <pipe/process.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numeric>

namespace pipeline::grammar {
namespace {

std::vector<std::string> words_of(const std::string& text) { return split_words(text); }

Corpus parse_text_corpus(const std::string& text, const std::string& source) {
  TextLines in(source, text);
  Corpus c;
  while (!in.done()) {
    const std::vector<std::string> words = split_words(in.take("a sentence"));
    if (words.empty()) continue;
    std::vector<int> s;
    for (const std::string& w : words) {
      int id = c.symbol(w);
      if (id < 0) {
        id = static_cast<int>(c.symbols.size());
        c.symbols.push_back(w);
      }
      s.push_back(id);
    }
    c.sentences.push_back(std::move(s));
  }
  if (c.sentences.empty()) throw Error(fmt::format("{}: no sentences", source));
  return c;
}

// Terminal symbols named like hoi units carry them.
void attach_hoi(AndOrGrammar& g) {
  for (GrammarNode& n : g.nodes) {
    if (!n.is_terminal()) continue;
    int pre = 0, type = 0, post = 0;
    char tail = 0;
    if (std::sscanf(n.name.c_str(), "s%d_f%d_s%d%c", &pre, &type, &post, &tail) == 3) n.hoi = HoiUnit{pre, type, post};
  }
}

TuLearnerOptions tu_options(Context& ctx, const InduceStage& s) {
  TuLearnerOptions o;
  o.alpha = ctx.param(s.alpha);
  o.dl1 = ctx.param(s.dl1);
  o.dl2 = ctx.param(s.dl2);
  o.dl3 = ctx.param(s.dl3);
  o.context_range = static_cast<int>(ctx.param(s.context_range));
  o.beam_size = static_cast<int>(ctx.param(s.beam_size));
  o.charge_and_node = ctx.param(s.charge_and_node);
  o.restarts = static_cast<int>(ctx.param(s.restarts));
  o.restart_choices = static_cast<int>(ctx.param(s.restart_choices));
  o.discrepancy_choices = static_cast<int>(ctx.param(s.discrepancy_choices));
  o.discrepancies = static_cast<int>(ctx.param(s.discrepancies));
  o.seed = ctx.rng()();
  return o;
}

// Copies the corpus' hoi units onto the grammar's terminals of the same symbol.
void carry_hoi(const Corpus& corpus, AndOrGrammar& g) {
  attach_hoi(g);
  if (corpus.hoi.empty()) return;
  for (GrammarNode& n : g.nodes) {
    const int s = n.is_terminal() ? corpus.symbol(n.name) : -1;
    if (s >= 0 && corpus.hoi[static_cast<size_t>(s)]) n.hoi = corpus.hoi[static_cast<size_t>(s)];
  }
}

// One learner run, as grammar.induce and grammar.evaluate's cross-validation make it.
TuLearnerResult induce(const Corpus& c, const std::string& learner, const TuLearnerOptions& o, const AdiosOptions& a,
                       const AdiosStyleOptions& style) {
  if (learner == "tu") return learn_tu(c, o);
  TuLearnerResult r;
  if (learner == "memorise") {
    r.grammar = memorising_grammar(c);
    return r;
  }
  if (learner == "adios") {
    AdiosResult ar = learn_adios(c, a);
    r.grammar = std::move(ar.grammar);
    r.fragments = ar.patterns + ar.classes;
    r.trace = std::move(ar.trace);
    r.trace.push_back(fmt::format("{} patterns, {} equivalence classes, {} passes", ar.patterns, ar.classes, ar.passes));
    return r;
  }
  AdiosStyleResult ar = learn_adios_style(c, style);
  r.grammar = std::move(ar.grammar);
  r.total_gain = ar.total_gain;
  r.fragments = ar.patterns + ar.classes;
  r.trace.push_back(fmt::format("{} patterns, {} equivalence classes", ar.patterns, ar.classes));
  return r;
}

nlohmann::json held_out_json(const HeldOut& h) {
  return {{"sentences", h.sentences},
          {"covered", h.covered},
          {"coverage", h.coverage()},
          {"log_likelihood", h.log_likelihood},
          {"mean_log_likelihood", h.mean_log_likelihood()}};
}

nlohmann::json scores_json(const GrammarScores& s) {
  auto finite = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  return {{"sentences", s.sentences},
          {"unparsed", s.unparsed},
          {"coverage", s.sentences ? 1.0 - static_cast<double>(s.unparsed) / static_cast<double>(s.sentences) : 0.0},
          {"log_likelihood", s.log_likelihood},
          {"viterbi_log_likelihood", s.viterbi_log_likelihood},
          {"size_a", s.size_a},
          {"score_a", finite(s.score_a)},
          {"recount_log_likelihood", s.recount_log_likelihood},
          {"size_b", s.size_b},
          {"score_b", finite(s.score_b)}};
}


}  // namespace

ReadCorpusStage::ReadCorpusStage()
    : Stage("grammar.read_corpus",
            "Reads a corpus of action sequences: jAOG's sentences.txt or plain text (one sentence a line). Numeric "
            "terminals can be renamed through an annotation mapping such as OpenBottle's annotation_mapping.txt.") {}

void ReadCorpusStage::run(Context& ctx) const {
  const std::filesystem::path file = ctx.param(path);
  const std::string text = io::read_file(file);
  Corpus c = ctx.param(format) == "jaog" ? parse_jaog_corpus(text, file.string()) : parse_text_corpus(text, file.string());
  const std::filesystem::path map = ctx.param(mapping);
  if (!map.empty()) rename_symbols(c, read_symbol_mapping(map), ctx.param(mapping_offset), file.string());
  ctx.log().info("{}: {} sentences over {} symbols", file.string(), c.sentences.size(), c.symbols.size());
  ctx.set(corpus, std::move(c));
}

CorpusFromHoiStage::CorpusFromHoiStage()
    : Stage("grammar.corpus_from_hoi",
            "Turns hoi-unit sequences (mirroring paper, section 3.1) into a corpus whose terminals are the hoi units, "
            "so that the T-AOG induced from it carries pre-state, force type and post-state on every terminal.") {}

void CorpusFromHoiStage::run(Context& ctx) const {
  const auto h = ctx.get(hoi);
  Corpus c;
  for (const std::vector<HoiUnit>& seq : h->sequences) {
    std::vector<int> s;
    for (const HoiUnit& u : seq) {
      int id = c.symbol(u.symbol());
      if (id < 0) {
        id = static_cast<int>(c.symbols.size());
        c.symbols.push_back(u.symbol());
        c.hoi.push_back(u);
      }
      s.push_back(id);
    }
    if (s.empty()) throw Error(fmt::format("input 'hoi': demonstration {} has no hoi units", c.sentences.size() + 1));
    c.sentences.push_back(std::move(s));
  }
  if (c.sentences.empty()) throw Error("input 'hoi': no sequences");
  ctx.set(corpus, std::move(c));
}

LoadStage::LoadStage()
    : Stage("grammar.load",
            "Loads a stochastic And-Or grammar from jAOG's grammar.txt or from a probabilistic CFG in the "
            "'lhs -> rhs ... [p]' format of earley_parser_input.txt (Or counts become the normalised rule probabilities).") {}

void LoadStage::run(Context& ctx) const {
  const std::filesystem::path file = ctx.param(path);
  PcfgReadOptions pcfg;
  pcfg.normalise = ctx.param(normalise);
  AndOrGrammar g = ctx.param(format) == "jaog" ? read_jaog_grammar(file) : read_pcfg(file, pcfg);
  const std::filesystem::path map = ctx.param(mapping);
  if (!map.empty()) rename_symbols(g, read_symbol_mapping(map), ctx.param(mapping_offset), file.string());
  attach_hoi(g);
  GrammarRules check(g);  // refuses grammars without finite derivations
  ctx.log().info("{}: {} terminals, {} And nodes, {} Or nodes", file.string(), g.count(GrammarNodeKind::Terminal),
                 g.count(GrammarNodeKind::And), g.count(GrammarNodeKind::Or));
  ctx.set(grammar, std::move(g));
}

InduceStage::InduceStage()
    : Stage("grammar.induce",
            "Induces a T-AOG from a corpus with the learner of Tu et al. (NIPS 2013) that both papers use "
            "(feeling-the-force eq. 6, mirroring eq. 6), as the learning notes specify it: greedy And-Or fragments from "
            "biclusters of the bigram matrix, corpus rewriting, attachment to earlier Or nodes, deterministic tie rules, "
            "both orders scored, jAOG's learner beam, then a deterministic limited discrepancy search over the "
            "fragment choices (or, when asked, seeded random restarts) that keeps, of every grammar it visits, the one of highest posterior (the papers' eq. 6, Score_A's size); or with ADIOS as published (learner: adios; Solan et al., PNAS 2005), or the earlier ADIOS-style learner (adios_style). Reports Score_A and Score_B of the result and of "
            "the memorising grammar.") {}

void InduceStage::run(Context& ctx) const {
  const auto c = ctx.get(corpus);
  const TuLearnerOptions o = tu_options(ctx, *this);
  AdiosOptions a;
  a.eta = ctx.param(adios_eta);
  a.alpha = ctx.param(adios_alpha);
  a.context = static_cast<int>(ctx.param(adios_context));
  a.overlap = ctx.param(adios_overlap);
  a.seed = o.seed;
  AdiosStyleOptions style;
  style.alpha = o.alpha;
  style.dl1 = o.dl1;
  style.dl2 = o.dl2;
  style.eta = ctx.param(style_eta);
  style.min_count = static_cast<int>(ctx.param(style_min_count));
  style.max_length = static_cast<int>(ctx.param(style_max_length));
  TuLearnerResult r = induce(*c, ctx.param(learner), o, a, style);
  carry_hoi(*c, r.grammar);
  const ScoreWeights w{o.alpha, o.dl1, o.dl2};
  const GrammarScores learned = score_grammar(r.grammar, *c, w);
  const GrammarScores memo = score_grammar(memorising_grammar(*c), *c, w);
  ctx.log().info("{} fragments, {} attachments, total gain {:.4f}; Score_B {:.3f} (memorising {:.3f}), Score_A {:.3f} (memorising {:.3f})",
                 r.fragments, r.attachments, r.total_gain, learned.score_b, memo.score_b, learned.score_a, memo.score_a);
  ctx.set(report, Json(nlohmann::json{{"learner", ctx.param(learner)},
                                      {"fragments", r.fragments},
                                      {"attachments", r.attachments},
                                      {"winning_restart", r.restart},
                                      {"discrepancy_passes", r.passes},
                                      {"path", r.path},
                                      {"total_gain", r.total_gain},
                                      {"trace", r.trace},
                                      {"scores", scores_json(learned)},
                                      {"memorising_scores", scores_json(memo)}}));
  ctx.set(grammar, std::move(r.grammar));
}

EvaluateStage::EvaluateStage()
    : Stage("grammar.evaluate",
            "Scores a grammar on a corpus: coverage, marginal (inside) and Viterbi log-likelihood, and the learning notes' "
            "Score_A (canonical posterior) and Score_B (jAOG's objective, by Viterbi recount), with the same alpha, dl1, dl2.") {}

void EvaluateStage::run(Context& ctx) const {
  const auto c = ctx.get(corpus);
  const std::string fit = ctx.param(learner);
  const ScoreWeights weights{ctx.param(alpha), ctx.param(dl1), ctx.param(dl2)};
  if (fit == "fixed" && !ctx.has(grammar)) throw Error("learner: fixed scores the input 'grammar', which is not connected");
  const uint64_t fold_seed = ctx.rng()();
  TuLearnerOptions o;
  o.alpha = weights.alpha;
  o.dl1 = weights.dl1;
  o.dl2 = weights.dl2;
  o.beam_size = static_cast<int>(ctx.param(beam_size));
  o.restarts = static_cast<int>(ctx.param(restarts));
  o.restart_choices = static_cast<int>(ctx.param(restart_choices));
  o.discrepancy_choices = static_cast<int>(ctx.param(discrepancy_choices));
  o.discrepancies = static_cast<int>(ctx.param(discrepancies));
  o.seed = ctx.rng()();
  AdiosOptions a;
  a.seed = o.seed;
  AdiosStyleOptions style;
  style.alpha = weights.alpha;
  style.dl1 = weights.dl1;
  style.dl2 = weights.dl2;
  const AndOrGrammar g = ctx.has(grammar) ? *ctx.get(grammar) : induce(*c, fit, o, a, style).grammar;
  const GrammarScores s = score_grammar(g, *c, weights);
  const GrammarRules rules(g);
  std::vector<std::string> text;
  std::vector<double> lp, vp;
  for (size_t i = 0; i < c->sentences.size(); ++i) {
    const std::vector<std::string> w = c->words(i);
    std::string t;
    for (const std::string& x : w) t += (t.empty() ? "" : " ") + x;
    text.push_back(t);
    const auto enc = rules.try_encode(w);
    const auto tree = enc ? viterbi_parse(rules, *enc) : std::nullopt;
    lp.push_back(tree ? inside_log_probability(rules, *enc) : -std::numeric_limits<double>::infinity());
    vp.push_back(tree ? tree->log_probability : -std::numeric_limits<double>::infinity());
  }
  Table t;
  t.add("sentence", text).add("log_probability", lp).add("viterbi_log_probability", vp);
  ctx.log().info("coverage {}/{}, ln L {:.3f}, Score_A {:.3f}, Score_B {:.3f}", s.sentences - s.unparsed, s.sentences,
                 s.log_likelihood, s.score_a, s.score_b);
  nlohmann::json out = scores_json(s);
  const size_t k = static_cast<size_t>(ctx.param(folds));
  if (k > 0) {
    const std::vector<std::vector<size_t>> split = make_folds(c->sentences.size(), k, fold_seed);
    size_t done = 0;
    const CrossValidation cv = cross_validate(*c, split, [&](const Corpus& train) {
      ctx.check_cancelled();
      AndOrGrammar fold = fit == "fixed" ? refit_counts(g, train) : induce(train, fit, o, a, style).grammar;
      ctx.progress(static_cast<double>(++done) / static_cast<double>(split.size()));
      return fold;
    });
    nlohmann::json per_fold = nlohmann::json::array();
    for (const HeldOut& h : cv.folds) per_fold.push_back(held_out_json(h));
    out["cross_validation"] = held_out_json(cv.total);
    out["cross_validation"]["folds"] = split.size();
    out["cross_validation"]["learner"] = fit;
    out["cross_validation"]["per_fold"] = per_fold;
    ctx.log().info("{} folds ({}): held-out coverage {}/{}, ln p per covered sentence {:.3f}", split.size(), fit,
                   cv.total.covered, cv.total.sentences, cv.total.mean_log_likelihood());
  }
  ctx.set(report, Json(std::move(out)));
  ctx.set(sentences, std::move(t));
}

SampleStage::SampleStage()
    : Stage("grammar.sample",
            "Samples parse trees from a T-AOG (mirroring paper, section 3.2): every And node decomposed in order, one "
            "branch drawn at every Or node by its probability, with the stage RNG. A length guard redraws derivations of "
            "recursive grammars that grow past max_length.") {}

void SampleStage::run(Context& ctx) const {
  const auto g = ctx.get(grammar);
  ParseTrees out;
  Corpus sentences_out;
  sentences_out.symbols = g->terminal_symbols();
  // Terminals standing for hoi units keep them, so the samples can be planned for.
  bool any_hoi = false;
  for (const std::string& w : sentences_out.symbols) {
    sentences_out.hoi.push_back(g->nodes[static_cast<size_t>(g->terminal(w))].hoi);
    any_hoi = any_hoi || sentences_out.hoi.back().has_value();
  }
  if (!any_hoi) sentences_out.hoi.clear();
  const size_t n = static_cast<size_t>(ctx.param(count));
  for (size_t i = 0; i < n; ++i) {
    ctx.check_cancelled();
    std::optional<ParseTree> tree;
    for (int64_t attempt = 0; attempt < ctx.param(max_attempts) && !tree; ++attempt)
      tree = sample_tree(*g, ctx.rng(), static_cast<size_t>(ctx.param(max_length)));
    if (!tree)
      throw Error(fmt::format("no derivation of at most {} terminals in {} draws; raise max_length or max_attempts",
                              ctx.param(max_length), ctx.param(max_attempts)));
    std::vector<int> s;
    for (const std::string& w : tree_words(*g, *tree)) s.push_back(sentences_out.symbol(w));
    sentences_out.sentences.push_back(std::move(s));
    out.trees.push_back(std::move(*tree));
    ctx.progress(static_cast<double>(i + 1) / static_cast<double>(n));
  }
  ctx.set(trees, std::move(out));
  ctx.set(sentences, std::move(sentences_out));
}

PredictNextStage::PredictNextStage()
    : Stage("grammar.predict_next",
            "The next-action distribution after a prefix, p(a | prefix) = p(prefix a ...) / p(prefix ...), from Stolcke's "
            "probabilistic Earley parser (feeling-the-force paper, eq. 7), including the probability that the sentence ends.") {}

void PredictNextStage::run(Context& ctx) const {
  const auto g = ctx.get(grammar);
  Distribution d = make_top_down_term(*g)->next(words_of(ctx.param(prefix)));
  std::vector<std::pair<double, std::string>> ranked;
  for (const auto& [a, p] : d.probabilities)
    if (p > 0) ranked.emplace_back(-p, a);
  std::sort(ranked.begin(), ranked.end());
  std::string line;
  for (const auto& [p, a] : ranked) line += fmt::format("{}{} {:.4f}", line.empty() ? "" : ", ", a, -p);
  ctx.log().info("after '{}': {}", ctx.param(prefix), line);
  ctx.set(next, std::move(d));
}

PredictCorpusStage::PredictCorpusStage()
    : Stage("grammar.predict_corpus",
            "The next-action distribution after every prefix of every sentence of a corpus, from one incremental pass "
            "of Stolcke's Earley parser per sentence: how well a grammar predicts held-out demonstrations action by action "
            "(the top-down term's accuracy), and the workload of bench/grammar/compare_stolcke.py.") {}

void PredictCorpusStage::run(Context& ctx) const {
  const auto g = ctx.get(grammar);
  const auto c = ctx.get(corpus);
  const auto parser = std::make_shared<EarleyParser>(std::make_shared<GrammarRules>(*g));
  const GrammarRules& rules = parser->rules();
  const std::vector<std::string>& terminals = rules.terminal_names();

  std::vector<double> sentence_col, length_col, p_actual;
  std::vector<std::string> actual_col, predicted_col;
  std::vector<std::vector<double>> p(terminals.size() + 1);  // the terminals', then end's
  EarleyChart chart(parser);
  std::vector<double> next;
  double end = 0, log_actual = 0;
  size_t hits = 0, stopped = 0, scored = 0;
  for (size_t s = 0; s < c->sentences.size(); ++s) {
    const std::vector<std::string> words = c->words(s);
    chart.reset();
    for (size_t k = 0;; ++k) {
      chart.next(next, end);
      const bool at_end = k == words.size();
      const int word = at_end ? -1 : rules.terminal_index(words[k]);
      const double pa = at_end ? end : word < 0 ? 0.0 : next[static_cast<size_t>(word)];
      size_t best = terminals.size();  // end, unless a terminal is more probable
      for (size_t t = 0; t < terminals.size(); ++t)
        if (next[t] > (best == terminals.size() ? end : next[best])) best = t;
      sentence_col.push_back(static_cast<double>(s));
      length_col.push_back(static_cast<double>(k));
      actual_col.push_back(at_end ? "end" : words[k]);
      p_actual.push_back(pa);
      predicted_col.push_back(best == terminals.size() ? "end" : terminals[best]);
      for (size_t t = 0; t < terminals.size(); ++t) p[t].push_back(next[t]);
      p.back().push_back(end);
      if (predicted_col.back() == actual_col.back()) ++hits;
      if (pa == 0) {
        if (!at_end) ++stopped;
        break;
      }
      log_actual += std::log(pa);
      ++scored;
      if (at_end) break;
      chart.scan(word);
    }
    ctx.progress(static_cast<double>(s + 1) / static_cast<double>(c->sentences.size()));
  }
  const size_t rows = sentence_col.size();
  Table out;
  out.add("sentence", std::move(sentence_col)).add("length", std::move(length_col)).add("actual", std::move(actual_col));
  out.add("p_actual", std::move(p_actual)).add("predicted", std::move(predicted_col));
  for (size_t t = 0; t < terminals.size(); ++t) out.add("p(" + terminals[t] + ")", std::move(p[t]));
  out.add("p(end)", std::move(p.back()));
  ctx.log().info("{} prefixes of {} sentences: the most probable next word follows in {:.1f} %, mean log p(actual) {:.4f}; "
                 "{} sentences leave the grammar",
                 rows, c->sentences.size(), rows ? 100.0 * static_cast<double>(hits) / static_cast<double>(rows) : 0.0,
                 scored ? log_actual / static_cast<double>(scored) : 0.0, stopped);
  ctx.set(predictions, std::move(out));
}

TopDownStage::TopDownStage()
    : Stage("grammar.top_down",
            "Makes the compatibility planner's top-down term p(pg_k+1 | pg_k) (feeling-the-force paper, eq. 4 and 7) from a "
            "grammar: an incremental-free Earley parser answering next-action distributions for any prefix.") {}

void TopDownStage::run(Context& ctx) const {
  const auto g = ctx.get(grammar);
  ctx.set(term, make_top_down_term(*g));
}

UpdateStage::UpdateStage()
    : Stage("grammar.update",
            "Online update after successful robot executions (thesis, section 6.2): Viterbi-parse each executed sequence and "
            "add its Or branches to the counts, or re-induce the grammar from the training corpus plus the executed sequences.") {}

void UpdateStage::run(Context& ctx) const {
  const auto g = ctx.get(grammar);
  const auto e = ctx.get(executed);
  if (!ctx.param(reinduce)) {
    std::vector<std::vector<std::string>> seqs;
    for (size_t i = 0; i < e->sentences.size(); ++i) seqs.push_back(e->words(i));
    UpdateResult r = update_counts(*g, seqs, ctx.param(weight));
    ctx.log().info("{} sequences, {} Or-branch counts added", seqs.size(), r.branches_counted);
    ctx.set(updated, std::move(r.grammar));
    return;
  }
  if (!ctx.has(training)) throw Error("reinduce=true needs the 'training' input (the corpus the grammar came from)");
  Corpus all = *ctx.get(training);
  std::vector<std::vector<std::string>> seqs;
  for (size_t i = 0; i < e->sentences.size(); ++i) seqs.push_back(e->words(i));
  append_sentences(all, seqs, e.get());
  TuLearnerOptions o;
  o.beam_size = static_cast<int>(ctx.param(beam_size));
  o.restarts = static_cast<int>(ctx.param(restarts));
  o.discrepancy_choices = static_cast<int>(ctx.param(discrepancy_choices));
  o.seed = ctx.rng()();
  TuLearnerResult r = learn_tu(all, o);
  carry_hoi(all, r.grammar);
  ctx.set(updated, std::move(r.grammar));
}

ExportStage::ExportStage()
    : Stage("grammar.export",
            "Writes a grammar as Graphviz DOT (And children left to right in temporal order, Or edges with probabilities), "
            "as SVG rendered by Graphviz, as PCFG rules, or as jAOG's grammar.txt.") {}

void ExportStage::run(Context& ctx) const {
  const auto g = ctx.get(grammar);
  const std::string f = ctx.param(format);
  std::filesystem::path out = ctx.param(path);
  if (out.empty()) out = ctx.artifacts() / ("grammar." + (f == "jaog" ? std::string("txt") : f));
  if (f == "pcfg") {
    io::write_file_atomic(out, format_pcfg(*g) + "\n");
  } else if (f == "jaog") {
    io::write_file_atomic(out, format_jaog_grammar(*g));
  } else if (f == "dot") {
    io::write_file_atomic(out, format_dot(*g));
  } else {
    // Absolute, so that no file name can be read as one of dot's options.
    const std::filesystem::path svg = std::filesystem::absolute(out), dot = svg.string() + ".dot";
    io::write_file_atomic(dot, format_dot(*g));
    try {
      // A cap only against a hung dot: a grammar of the papers' size renders in well under a second.
      run_process_checked({"dot", "-Tsvg", dot.string(), "-o", svg.string()}, {}, std::chrono::minutes(5),
                          fmt::format("Graphviz (dot -Tsvg, Debian package 'graphviz') rendering {}", out.string()));
    } catch (...) {
      std::error_code ignored;
      std::filesystem::remove(dot, ignored);
      throw;
    }
    std::filesystem::remove(dot);
  }
  ctx.log().info("wrote {}", out.string());
  ctx.set(file, Path(out));
}

LearningCurveStage::LearningCurveStage()
    : Stage("grammar.learning_curve",
            "The papers' grammars from 1, 5, 36 and 65 demonstrations (feeling-the-force Fig. 6, thesis Fig. 5.1) as numbers: "
            "for each training size, the induced grammar's size and its log-likelihood on the training sentences and on "
            "left-out sentences (random subsets drawn with the stage RNG; for the whole corpus, leave-one-out).") {}

void LearningCurveStage::run(Context& ctx) const {
  const auto c = ctx.get(corpus);
  const size_t total = c->sentences.size();
  std::vector<double> col_n, col_and, col_or, col_size, col_train, col_cov, col_held, col_held_n;
  TuLearnerOptions o;
  o.beam_size = static_cast<int>(ctx.param(beam_size));
  const std::vector<int64_t> wanted = ctx.param(sizes);
  for (size_t k = 0; k < wanted.size(); ++k) {
    const size_t n = std::min(static_cast<size_t>(wanted[k]), total);
    double and_nodes = 0, or_nodes = 0, size_a = 0, train_ll = 0, covered = 0, held_ll = 0, held = 0;
    const size_t reps = static_cast<size_t>(ctx.param(repeats));
    for (size_t rep = 0; rep < reps; ++rep) {
      ctx.check_cancelled();
      std::vector<size_t> order(total);
      std::iota(order.begin(), order.end(), 0);
      std::shuffle(order.begin(), order.end(), ctx.rng());
      // The whole corpus leaves one sentence out; smaller sizes leave out everything not drawn.
      const size_t train_n = n < total ? n : total - 1;
      Corpus train, test;
      train.symbols = test.symbols = c->symbols;
      for (size_t i = 0; i < total; ++i)
        (i < train_n ? train : test).sentences.push_back(c->sentences[order[i]]);
      const AndOrGrammar g = learn_tu(train, o).grammar;
      const GrammarScores tr = score_grammar(g, train);
      and_nodes += static_cast<double>(g.count(GrammarNodeKind::And));
      or_nodes += static_cast<double>(g.count(GrammarNodeKind::Or));
      size_a += tr.size_a;
      train_ll += tr.log_likelihood / static_cast<double>(train.sentences.size());
      std::vector<size_t> all_test(test.sentences.size());
      std::iota(all_test.begin(), all_test.end(), 0);
      const HeldOut h = held_out(g, test, all_test);
      held += static_cast<double>(h.sentences);
      covered += static_cast<double>(h.covered);
      held_ll += h.log_likelihood;
      ctx.progress((static_cast<double>(k) + static_cast<double>(rep + 1) / static_cast<double>(reps)) / static_cast<double>(wanted.size()));
    }
    const double r = static_cast<double>(reps);
    col_n.push_back(static_cast<double>(n));
    col_and.push_back(and_nodes / r);
    col_or.push_back(or_nodes / r);
    col_size.push_back(size_a / r);
    col_train.push_back(train_ll / r);
    col_cov.push_back(held > 0 ? covered / held : 0.0);
    col_held.push_back(covered > 0 ? held_ll / covered : std::nan(""));
    col_held_n.push_back(held / r);
    ctx.log().info("{} sentences: {:.1f} And, {:.1f} Or nodes; held-out coverage {:.2f}, ln p per covered sentence {:.3f}", n,
                   col_and.back(), col_or.back(), col_cov.back(), col_held.back());
  }
  Table t;
  t.add("training_sentences", col_n)
      .add("and_nodes", col_and)
      .add("or_nodes", col_or)
      .add("size_a", col_size)
      .add("train_log_likelihood_per_sentence", col_train)
      .add("held_out_sentences", col_held_n)
      .add("held_out_coverage", col_cov)
      .add("held_out_log_likelihood_per_covered_sentence", col_held);
  ctx.set(curve, std::move(t));
}

}  // namespace pipeline::grammar
