// The grammar plugin's stages. Each is a thin shell over the library: it reads its ports and
// parameters, calls the algorithm, and reports what it did.
#pragma once

#include <pipe/stage.h>
#include <pipe/types.h>
#include <pipe/vocab/grammar.h>
#include <pipe/vocab/grammar_update.h>
#include <pipe/vocab/hoi.h>
#include <pipe/vocab/planning.h>

#include <filesystem>
#include <string>
#include <vector>

namespace pipeline::grammar {

struct ReadCorpusStage : Stage {
  ReadCorpusStage();
  Output<Corpus> corpus = output<Corpus>("corpus", "The sentences, with their vocabulary in file order.");
  Param<std::filesystem::path> path =
      param("path", std::filesystem::path(), "The corpus file.").required().existing();
  Param<std::string> format = param("format", "jaog",
                                    "jaog: jAOG's sentences.txt (counts, terminal list, 'index [start end]' tokens); "
                                    "text: one sentence a line, words separated by spaces.")
                                  .choices({"jaog", "text"});
  Param<std::filesystem::path> mapping = param(
      "mapping", std::filesystem::path(),
      "Optional 'name,id' file (annotation_mapping.txt) renaming numeric terminals: terminal k becomes the name of id k + mapping_offset.")
          .existing();
  Param<int64_t> mapping_offset = param<int64_t>("mapping_offset", 1, "Added to a numeric terminal to find its id in the mapping.").range(-1000, 1000);
  void run(Context& ctx) const override;
};

struct CorpusFromHoiStage : Stage {
  CorpusFromHoiStage();
  Input<HoiSequences> hoi = input<HoiSequences>("hoi", "Hoi-unit sequences, one per demonstration.");
  Output<Corpus> corpus = output<Corpus>("corpus", "One sentence per demonstration; terminals are the hoi units (s<pre>_f<type>_s<post>).");
  void run(Context& ctx) const override;
};

struct HoiFromSentencesStage : Stage {
  HoiFromSentencesStage();
  Input<Corpus> sentences = input<Corpus>("sentences", "Sentences over hoi terminals, e.g. grammar.sample's parse trees.");
  Input<HoiSequences> hoi = input<HoiSequences>("hoi", "The demonstrations' hoi sequences: F_k and the states' values.");
  Output<HoiSequences> parse = output<HoiSequences>("parse", "One hoi sequence per sentence, named sample_<i>.");
  void run(Context& ctx) const override;
};

struct LoadStage : Stage {
  LoadStage();
  Output<AndOrGrammar> grammar = output<AndOrGrammar>("grammar", "The grammar as a T-AOG.");
  Param<std::filesystem::path> path = param("path", std::filesystem::path(), "The grammar file.").required().existing();
  Param<std::string> format = param("format", "jaog",
                                    "jaog: jAOG's grammar.txt; pcfg: 'lhs -> rhs ... [p]' rules (earley_parser_input.txt).")
                                  .choices({"jaog", "pcfg"});
  Param<std::filesystem::path> mapping = param("mapping", std::filesystem::path(),
                                               "Optional 'name,id' file renaming numeric terminals (as in grammar.read_corpus).")
                                               .existing();
  Param<int64_t> mapping_offset = param<int64_t>("mapping_offset", 1, "Added to a numeric terminal to find its id in the mapping.").range(-1000, 1000);
  Param<bool> normalise = param("normalise", false,
                                "pcfg: rescale a left side's rules that do not sum to one (otherwise the file is refused at that line).");
  void run(Context& ctx) const override;
};

struct InduceStage : Stage {
  InduceStage();
  Input<Corpus> corpus = input<Corpus>("corpus", "Training sentences.");
  Output<AndOrGrammar> grammar = output<AndOrGrammar>("grammar", "The induced T-AOG.");
  Output<Json> report = output<Json>("report", "Learner trace, total gain, and Score_A / Score_B of the result and of the memorising grammar.");
  Param<std::string> learner = param("learner", "tu",
                                     "tu: Tu et al. (NIPS 2013) bicluster learner as jAOG runs it; "
                                     "adios: ADIOS as published (Solan et al., PNAS 2005): MEX with its significance test, "
                                     "generalisation and bootstrapping; adios_style: the earlier ADIOS-style learner whose "
                                     "candidates are chosen by the eq. 6 posterior gain (uses alpha, dl1, dl2).")
                                   .choices({"tu", "adios", "adios_style"});
  Param<double> alpha = param("alpha", 0.5, "Prior weight alpha in p(G|X) ~ exp(-alpha ||G||) prod p(x|G).").range(0, 100);
  Param<double> dl1 = param("dl1", 2.0, "Description length of one Or-node child.").range(0, 100);
  Param<double> dl2 = param("dl2", 3.0, "Description length of one And-node child.").range(0, 100);
  Param<double> dl3 = param("dl3", 0.0, "tu: weight of the bicluster area |R||C| (0 in jAOG).").range(0, 100);
  Param<int64_t> context_range = param<int64_t>("context_range", 5, "tu: symbols on each side that form a context (K).").range(0, 100);
  Param<int64_t> beam_size = param<int64_t>("beam_size", 8, "tu: learners kept in the learner beam; 1 is jAOG's default greedy search.").range(1, 64);
  Param<bool> charge_and_node = param("charge_and_node", false, "tu: charge the new And node's own two child slots in the prior (jAOG does not).");
  Param<int64_t> restarts = param<int64_t>("restarts", 0,
                                           "tu: seeded random restarts after the beam search; each learns one of the "
                                           "restart_choices best fragments per round; every grammar they pass competes by the posterior. 0: off.")
                                .range(0, 10000);
  Param<int64_t> discrepancy_choices = param<int64_t>("discrepancy_choices", 3,
                                                      "tu: deterministic limited discrepancy search over the fragment choices "
                                                      "(a departure learns one of this many best fragments); 0: off.")
                                           .range(0, 100);
  Param<int64_t> discrepancies = param<int64_t>("discrepancies", 1,
                                                "tu: departures from the current path the search tries at most (2: about "
                                                "3 s of CPU on the 65 shared sentences against about 1 s).")
                                     .range(1, 4);
  Param<int64_t> restart_choices = param<int64_t>("restart_choices", 3, "tu: fragments a restart picks from (uniformly) in each round.").range(1, 100);
  Param<double> adios_eta = param("adios_eta", 0.9, "adios: MEX cut-off eta: a pattern ends where the drop ratios D_R and D_L fall below it.").range(0, 1);
  Param<double> adios_alpha = param("adios_alpha", 0.01, "adios: significance level of the binomial test on each drop (not the prior alpha).").range(0, 1);
  Param<int64_t> adios_context = param<int64_t>("adios_context", 5, "adios: L, the generalisation window (its two ends fixed, one inner slot free).").range(3, 50);
  Param<double> adios_overlap = param("adios_overlap", 0.65, "adios: omega, the share of an existing class seen in a window position that bootstraps it there.").range(0, 1);
  Param<double> style_eta = param("style_eta", 0.65, "adios_style: minimum P_R and P_L inside a pattern; maximum continuation ratio at its ends.").range(0, 1);
  Param<int64_t> style_min_count = param<int64_t>("style_min_count", 2, "adios_style: occurrences a pattern or window needs.").range(1, 1000000);
  Param<int64_t> style_max_length = param<int64_t>("style_max_length", 4, "adios_style: longest pattern or generalisation window.").range(2, 50);
  void run(Context& ctx) const override;
};

struct EvaluateStage : Stage {
  EvaluateStage();
  Input<AndOrGrammar> grammar = optional_input<AndOrGrammar>(
      "grammar", "The grammar to score (needed with learner: fixed; otherwise the learner's grammar of the whole corpus is scored).");
  Input<Corpus> corpus = input<Corpus>("corpus", "Sentences to score it on.");
  Output<Json> report = output<Json>("report", "Coverage, marginal and Viterbi log-likelihood, Score_A and Score_B; with folds, "
                                               "held-out coverage and log-likelihood per fold and in total.");
  Output<Table> sentences = output<Table>("sentences", "Per sentence: its words, ln p(x|G) (-inf if unparsed), Viterbi ln p.");
  Param<double> alpha = param("alpha", 0.5, "Prior weight alpha of the scores.").range(0, 100);
  Param<double> dl1 = param("dl1", 2.0, "Description length of one Or-node child.").range(0, 100);
  Param<double> dl2 = param("dl2", 3.0, "Description length of one And-node child.").range(0, 100);
  Param<int64_t> folds = param<int64_t>("folds", 0,
                                        "Cross-validation folds (shuffled with the stage RNG); 0: none; the sentence count "
                                        "or more: leave-one-out.")
                             .range(0, 1000000);
  Param<std::string> learner = param("learner", "fixed",
                                     "Each fold's grammar: fixed: the input grammar with its Or counts re-estimated on the "
                                     "training folds; memorise: the memorising grammar of the training folds; tu, adios, adios_style: "
                                     "that learner re-induced on the training folds (grammar.induce's defaults).")
                                   .choices({"fixed", "memorise", "tu", "adios", "adios_style"});
  Param<int64_t> beam_size = param<int64_t>("beam_size", 8, "tu: learner beam (as grammar.induce).").range(1, 64);
  Param<int64_t> restarts = param<int64_t>("restarts", 0, "tu: seeded random restarts (as grammar.induce).").range(0, 10000);
  Param<int64_t> restart_choices = param<int64_t>("restart_choices", 3, "tu: fragments a restart picks from.").range(1, 100);
  Param<int64_t> discrepancy_choices = param<int64_t>("discrepancy_choices", 3, "tu: discrepancy search (as grammar.induce); 0: off.").range(0, 100);
  Param<int64_t> discrepancies = param<int64_t>("discrepancies", 1, "tu: departures the discrepancy search tries (as grammar.induce).").range(1, 4);
  void run(Context& ctx) const override;
};

struct SampleStage : Stage {
  SampleStage();
  Input<AndOrGrammar> grammar = input<AndOrGrammar>("grammar", "The grammar to sample.");
  Output<ParseTrees> trees = output<ParseTrees>("trees", "The sampled parse trees.");
  Output<Corpus> sentences = output<Corpus>("sentences", "Their sentences (the trees' leaves).");
  Param<int64_t> count = param<int64_t>("count", 10, "Number of parse trees.").range(1, 1000000);
  Param<int64_t> max_length = param<int64_t>("max_length", 100, "Length guard: draws longer than this are redrawn.").range(1, 1000000);
  Param<int64_t> max_attempts = param<int64_t>("max_attempts", 1000, "Draws allowed per tree before giving up.").range(1, 1000000000);
  void run(Context& ctx) const override;
};

struct PredictNextStage : Stage {
  PredictNextStage();
  Input<AndOrGrammar> grammar = input<AndOrGrammar>("grammar", "The grammar.");
  Output<Distribution> next = output<Distribution>("next", "p(next action | prefix) over the vocabulary and 'end'.");
  Param<std::string> prefix = param("prefix", "", "The actions so far, space separated (empty: the first action).");
  void run(Context& ctx) const override;
};

struct PredictCorpusStage : Stage {
  PredictCorpusStage();
  Input<AndOrGrammar> grammar = input<AndOrGrammar>("grammar", "The grammar.");
  Input<Corpus> corpus = input<Corpus>("corpus", "The sentences whose every prefix is predicted.");
  Output<Table> predictions = output<Table>(
      "predictions",
      "One row per prefix of every sentence (the empty one included): `sentence`, `length` of the prefix, `actual` (the "
      "word that follows, or 'end'), `p_actual`, `predicted` (the most probable next word), and `p(w)` for every "
      "terminal w and `p(end)`. A sentence whose next word the grammar gives probability 0 stops at that prefix.");
  void run(Context& ctx) const override;
};

struct TopDownStage : Stage {
  TopDownStage();
  Input<AndOrGrammar> grammar = input<AndOrGrammar>("grammar", "The grammar.");
  Output<TopDownTerm> term = output<TopDownTerm>("term", "p(pg_k+1 | pg_k) from Earley prefix probabilities.");
  void run(Context& ctx) const override;
};

struct OnlineStage : Stage {
  OnlineStage();
  Input<AndOrGrammar> grammar = input<AndOrGrammar>("grammar", "The grammar learnt from the demonstrations.");
  Input<Corpus> training = optional_input<Corpus>("training", "The corpus it was induced from (needed to re-induce).");
  Output<GrammarUpdate> update = output<GrammarUpdate>("update", "What the robot's execution loop calls after each success.");
  Param<double> weight = param("weight", 1.0, "Count added to each Or branch an executed sequence's Viterbi parse uses.").range(1e-12, 1e12);
  Param<bool> reinduce = param("reinduce", false, "Always re-induce from training + executed sequences instead of adding counts.");
  Param<std::string> counts = param("counts", "grammar",
                                    "The counts a success adds to: grammar: the grammar's own Or counts (induced and jAOG "
                                    "grammars keep raw counts); training: recounted on the training corpus (a grammar read "
                                    "as probabilities); prior: its probabilities times prior_weight.")
                                  .choices({"grammar", "training", "prior"});
  Param<double> prior_weight = param("prior_weight", 0.0, "counts: prior: the pseudo-count total of every Or node.").range(0, 1e12);
  Param<int64_t> beam_size = param<int64_t>("beam_size", 8, "Learner beam when re-inducing (as grammar.induce).").range(1, 64);
  Param<int64_t> restarts = param<int64_t>("restarts", 0, "Seeded restarts when re-inducing (as grammar.induce).").range(0, 10000);
  Param<int64_t> discrepancy_choices = param<int64_t>("discrepancy_choices", 3, "Discrepancy search when re-inducing (as grammar.induce); 0: off.").range(0, 100);
  void run(Context& ctx) const override;
};

struct UpdateStage : Stage {
  UpdateStage();
  Input<AndOrGrammar> grammar = input<AndOrGrammar>("grammar", "The current grammar.");
  Input<Corpus> executed = input<Corpus>("executed", "Successfully executed action sequences.");
  Input<Corpus> training = optional_input<Corpus>("training", "The corpus the grammar was induced from (needed to re-induce).");
  Output<AndOrGrammar> updated = output<AndOrGrammar>("grammar", "The grammar with updated Or counts (or re-induced).");
  Param<double> weight = param("weight", 1.0, "Count added to each Or branch a sequence's Viterbi parse uses.").range(1e-12, 1e12);
  Param<bool> reinduce = param("reinduce", false, "Re-induce from training + executed sequences instead of updating counts.");
  Param<int64_t> beam_size = param<int64_t>("beam_size", 8, "Learner beam when re-inducing (as grammar.induce).").range(1, 64);
  Param<int64_t> restarts = param<int64_t>("restarts", 0, "Seeded restarts when re-inducing (as grammar.induce).").range(0, 10000);
  Param<int64_t> discrepancy_choices = param<int64_t>("discrepancy_choices", 3, "Discrepancy search when re-inducing (as grammar.induce); 0: off.").range(0, 100);
  void run(Context& ctx) const override;
};

struct ExportStage : Stage {
  ExportStage();
  Input<AndOrGrammar> grammar = input<AndOrGrammar>("grammar", "The grammar to write.");
  Output<Path> file = output<Path>("file", "The file written.");
  Param<std::string> format = param("format", "dot",
                                    "dot: Graphviz; svg: Graphviz rendered with `dot -Tsvg`; pcfg: 'lhs -> rhs [p]' rules; jaog: jAOG grammar.txt.")
                                  .choices({"dot", "svg", "pcfg", "jaog"});
  Param<std::filesystem::path> path = param("path", std::filesystem::path(),
                                            "Where to write; empty: grammar.<format> in the stage's artifact directory.");
  void run(Context& ctx) const override;
};

struct LearningCurveStage : Stage {
  LearningCurveStage();
  Input<Corpus> corpus = input<Corpus>("corpus", "All demonstrations.");
  Output<Table> curve = output<Table>("curve", "Per training size: grammar size, training and held-out log-likelihood, held-out coverage.");
  Param<std::vector<int64_t>> sizes = param<std::vector<int64_t>>("sizes", {1, 5, 36, 65}, "Numbers of training sentences (the papers' Fig. 6 uses 1, 5, 36, 65).").range(1, 1000000);
  Param<int64_t> repeats = param<int64_t>("repeats", 5, "Random training subsets (or left-out sentences, for the full corpus) per size.").range(1, 1000);
  Param<int64_t> beam_size = param<int64_t>("beam_size", 1, "Learner beam.").range(1, 64);
  void run(Context& ctx) const override;
};

}  // namespace pipeline::grammar
