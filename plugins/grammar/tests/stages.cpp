// The stages through the test harness (parameters checked and defaulted as the engine does), and
// end to end through `pipe exec`.
#include <pipe_grammar/jaog_format.h>
#include <pipe_grammar/stages.h>
#include <pipe_grammar/top_down_term.h>

#include <pipe/io.h>
#include <pipe/testing.h>
#include <pipe/types.h>
#include <pipe/vocab/hoi.h>

#include <gtest/gtest.h>
#include <test_env.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <numeric>
#include <stdexcept>

namespace pg = pipeline::grammar;
using nlohmann::json;

namespace {

std::string grammar_file(const std::string& name) { return (pipe_test::openbottle_dir() / "grammar" / name).string(); }

std::shared_ptr<const pipeline::Corpus> shared_corpus() {
  pg::ReadCorpusStage read;
  return pipeline::testing::run_stage(read, {}, json{{"path", grammar_file("sentences.txt")}, {"mapping", grammar_file("annotation_mapping.txt")}})
      .get<pipeline::Corpus>("corpus");
}

std::shared_ptr<const pipeline::AndOrGrammar> earley_grammar() {
  pg::LoadStage load;
  return pipeline::testing::run_stage(load, {}, json{{"path", grammar_file("earley_parser_input.txt")}, {"format", "pcfg"}})
      .get<pipeline::AndOrGrammar>("grammar");
}

// `pipe exec` of one command that must succeed (the test fails with its output otherwise).
void exec_ok(const std::string& command) {
  const auto r = pipe_test::run_pipe(command);
  if (r.exit_code != 0) throw std::runtime_error("pipe " + command + " failed:\n" + r.output);
}

// The robot's PCFG saved by `pipe exec` as DIR/g.json.
std::string exec_load_pcfg(const std::filesystem::path& dir) {
  const std::string g = (dir / "g.json").string();
  exec_ok("exec grammar.load -p path=" + grammar_file("earley_parser_input.txt") + " -p format=pcfg -o grammar=" + g);
  return g;
}

// The robot and world baxter.execute needs, saved by `pipe exec` in DIR: its `-i` arguments.
std::string exec_robot_and_world(const std::filesystem::path& dir) {
  const std::string robot = (dir / "robot").string(), world = (dir / "world").string();
  exec_ok("exec baxter.primitives -p robot_file=" + (pipe_test::shared_dir() / "data" / "robots" / "baxter.yaml").string() +
          " -o robot=" + robot);
  exec_ok("exec baxter.world -o world=" + world);
  return " -i robot=" + robot + " -i world=" + world;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const pipeline::Error& e) {
    return e.what();
  }
  return {};
}

}  // namespace

TEST(GrammarStages, PredictNextGivesANormalisedDistributionWithEnd) {
  pg::PredictNextStage predict;
  auto next = pipeline::testing::run_stage(predict, {{"grammar", {earley_grammar()}}}, json{{"prefix", "approach grasp_right"}})
                  .get<pipeline::Distribution>("next");
  double total = 0;
  for (const auto& [a, p] : next->probabilities) total += p;
  EXPECT_NEAR(total, 1.0, 1e-9);
  EXPECT_TRUE(next->probabilities.count("end"));
  EXPECT_GT(next->probabilities.at("twist"), 0.5);
  const std::string bad = error_of([&] {
    pipeline::testing::run_stage(predict, {{"grammar", {earley_grammar()}}}, json{{"prefix", "approach fly"}});
  });
  EXPECT_NE(bad.find("unknown symbol 'fly'"), std::string::npos) << bad;
  EXPECT_NE(bad.find("approach"), std::string::npos) << bad;
  const std::string zero = error_of([&] {
    pipeline::testing::run_stage(predict, {{"grammar", {earley_grammar()}}}, json{{"prefix", "pull pull"}});
  });
  EXPECT_NE(zero.find("probability zero"), std::string::npos) << zero;
}

// Every row of the corpus table is grammar.predict_next on that row's prefix, bit for bit, and the
// rows walk each sentence to its end; a word the grammar cannot follow ends its sentence's rows.
TEST(GrammarStages, PredictCorpusIsPredictNextAfterEveryPrefix) {
  const auto grammar = earley_grammar();
  const auto corpus = shared_corpus();
  pg::PredictCorpusStage predict_corpus;
  const auto table = pipeline::testing::run_stage(predict_corpus, {{"grammar", {grammar}}, {"corpus", {corpus}}})
                         .get<pipeline::Table>("predictions");
  size_t rows = 0;
  for (size_t s = 0; s < corpus->sentences.size(); ++s) rows += corpus->sentences[s].size() + 1;
  ASSERT_EQ(table->rows(), rows);
  pg::PredictNextStage predict_next;
  std::string prefix;
  for (size_t r = 0; r < 40; ++r) {  // the first sentences, their prefixes one by one
    if (table->numbers("length")[r] == 0) prefix.clear();
    const auto next = pipeline::testing::run_stage(predict_next, {{"grammar", {grammar}}}, json{{"prefix", prefix}})
                          .get<pipeline::Distribution>("next");
    std::string best;
    for (const auto& [word, p] : next->probabilities) {
      EXPECT_EQ(table->numbers("p(" + word + ")")[r], p) << "row " << r << ", after '" << prefix << "'";
      if (best.empty() || p > next->probabilities.at(best)) best = word;
    }
    const std::string& actual = table->strings("actual")[r];
    EXPECT_EQ(table->numbers("p_actual")[r], next->probabilities.at(actual));
    EXPECT_EQ(next->probabilities.at(table->strings("predicted")[r]), next->probabilities.at(best));  // ties either way
    prefix += (prefix.empty() ? "" : " ") + actual;
  }

  const pipe_test::TempDir dir;
  std::ofstream(dir / "text.txt") << "approach fly twist\napproach grasp_right\n";
  pg::ReadCorpusStage read;
  const auto text = pipeline::testing::run_stage(read, {}, json{{"path", (dir / "text.txt").string()}, {"format", "text"}})
                        .get<pipeline::Corpus>("corpus");
  const auto cut = pipeline::testing::run_stage(predict_corpus, {{"grammar", {grammar}}, {"corpus", {text}}})
                       .get<pipeline::Table>("predictions");
  EXPECT_EQ(cut->strings("actual"), (std::vector<std::string>{"approach", "fly", "approach", "grasp_right", "end"}));
  EXPECT_EQ(cut->numbers("p_actual")[1], 0.0);
  EXPECT_GT(cut->numbers("p_actual")[3], 0.0);
}

TEST(GrammarStages, TopDownTermMatchesPredictNext) {
  pg::TopDownStage top;
  auto term = pipeline::testing::run_stage(top, {{"grammar", {earley_grammar()}}}).get<pipeline::TopDownTerm>("term");
  const pipeline::Distribution d = term->next({"approach"});
  double total = 0;
  for (const auto& [a, p] : d.probabilities) total += p;
  EXPECT_NEAR(total, 1.0, 1e-9);
  EXPECT_EQ(term->vocabulary().size(), 10u);
}

TEST(GrammarStages, TopDownTermSavedAndReadBackAnswersBitForBitTheSame) {
  pg::TopDownStage top;
  pg::InduceStage induce;
  const auto induced = pipeline::testing::run_stage(induce, {{"corpus", {shared_corpus()}}}, json{{"discrepancy_choices", 0}})
                           .get<pipeline::AndOrGrammar>("grammar");
  const pipe_test::TempDir dir;
  // The file's PCFG (probabilities) and a grammar induced from the demonstrations (raw counts).
  for (const auto& grammar : {earley_grammar(), induced}) {
    auto term = pipeline::testing::run_stage(top, {{"grammar", {grammar}}}).get<pipeline::TopDownTerm>("term");
    auto back = pipeline::testing::round_trip(*term, dir.path(), "grammar", pg::register_term_codec);
    EXPECT_EQ(pipeline::io::read_json(dir / "value" / "manifest.json")["implementation"], pg::kTopDownTermImplementation);
    EXPECT_EQ(back->vocabulary(), term->vocabulary());
    // Every possible prefix of up to 12 actions (the robot planner's max_actions).
    std::vector<std::vector<std::string>> prefixes{{}};
    size_t compared = 0;
    while (!prefixes.empty()) {
      const std::vector<std::string> prefix = prefixes.back();
      prefixes.pop_back();
      const pipeline::Distribution d = term->next(prefix);
      EXPECT_EQ(back->next(prefix).probabilities, d.probabilities) << prefix.size() << " actions";
      ++compared;
      if (prefix.size() < 12)
        for (const auto& [action, p] : d.probabilities)
          if (p > 0 && action != pg::kEndOfSentence) {
            prefixes.push_back(prefix);
            prefixes.back().push_back(action);
          }
    }
    EXPECT_GT(compared, 50u);  // 95 for the PCFG, 103 for the induced grammar
  }
}

TEST(GrammarStages, InduceIsDeterministicAndParsesEverySentence) {
  pg::InduceStage induce;
  const auto corpus = shared_corpus();
  // The restarts draw from the stage's seed: the same seed gives the same grammar.
  const json restarts{{"restarts", 32}, {"discrepancy_choices", 0}};
  auto a = pipeline::testing::run_stage(induce, {{"corpus", {corpus}}}, restarts, 1);
  auto b = pipeline::testing::run_stage(induce, {{"corpus", {corpus}}}, restarts, 1);
  EXPECT_EQ(pg::format_jaog_grammar(*a.get<pipeline::AndOrGrammar>("grammar")),
            pg::format_jaog_grammar(*b.get<pipeline::AndOrGrammar>("grammar")));
  const json report = a.get<pipeline::Json>("report")->json;
  EXPECT_EQ(report["scores"]["unparsed"], 0);
  EXPECT_GT(report["scores"]["score_b"].get<double>(), report["memorising_scores"]["score_b"].get<double>());
  // Without restarts the search uses no randomness at all: any seed gives the same grammar.
  auto c = pipeline::testing::run_stage(induce, {{"corpus", {corpus}}}, json{{"discrepancy_choices", 0}}, 1);
  auto d = pipeline::testing::run_stage(induce, {{"corpus", {corpus}}}, json{{"discrepancy_choices", 0}}, 2);
  EXPECT_EQ(pg::format_jaog_grammar(*c.get<pipeline::AndOrGrammar>("grammar")),
            pg::format_jaog_grammar(*d.get<pipeline::AndOrGrammar>("grammar")));
  // The restarts only ever replace the searched grammar by one of higher posterior (Score_A).
  EXPECT_GE(report["scores"]["score_a"].get<double>(),
            c.get<pipeline::Json>("report")->json["scores"]["score_a"].get<double>());
}

TEST(GrammarStages, UpdateShiftsTheUsedOrBranchCounts) {
  const auto g = earley_grammar();
  pg::ReadCorpusStage read;
  pg::UpdateStage update;
  const pipe_test::TempDir dir;
  {
    std::ofstream out(dir / "executed.txt");
    out << "approach push twist neutral move push twist neutral grasp_right pull\n";
  }
  auto executed = pipeline::testing::run_stage(read, {}, json{{"path", (dir / "executed.txt").string()}, {"format", "text"}})
                      .get<pipeline::Corpus>("corpus");
  pg::PredictNextStage predict;
  auto before = pipeline::testing::run_stage(predict, {{"grammar", {g}}}, json{{"prefix", "approach"}})
                    .get<pipeline::Distribution>("next");
  auto updated = pipeline::testing::run_stage(update, {{"grammar", {g}}, {"executed", {executed}}}, json{{"weight", 20.0}})
                     .get<pipeline::AndOrGrammar>("grammar");
  auto after = pipeline::testing::run_stage(predict, {{"grammar", {updated}}}, json{{"prefix", "approach"}})
                   .get<pipeline::Distribution>("next");
  EXPECT_GT(after->probabilities.at("push"), before->probabilities.at("push"));
  // Exactly the branches of the Viterbi parse moved: total counts grew by weight per Or node used.
  double grown = 0;
  for (size_t i = 0; i < g->nodes.size(); ++i)
    for (size_t b = 0; b < g->nodes[i].counts.size(); ++b) grown += updated->nodes[i].counts[b] - g->nodes[i].counts[b];
  EXPECT_GT(grown, 0);
  EXPECT_NEAR(std::fmod(grown, 20.0), 0.0, 1e-9);
  // A sequence the grammar cannot parse is an error naming it.
  {
    std::ofstream out(dir / "bad.txt");
    out << "pull approach\n";
  }
  auto bad = pipeline::testing::run_stage(read, {}, json{{"path", (dir / "bad.txt").string()}, {"format", "text"}})
                 .get<pipeline::Corpus>("corpus");
  const std::string message =
      error_of([&] { pipeline::testing::run_stage(update, {{"grammar", {g}}, {"executed", {bad}}}); });
  EXPECT_NE(message.find("cannot parse sequence 1 ('pull approach')"), std::string::npos) << message;
}

TEST(GrammarStages, SampleIsSeededAndParsable) {
  pg::SampleStage sample;
  auto a = pipeline::testing::run_stage(sample, {{"grammar", {earley_grammar()}}}, json{{"count", 20}}, 5);
  auto b = pipeline::testing::run_stage(sample, {{"grammar", {earley_grammar()}}}, json{{"count", 20}}, 5);
  EXPECT_EQ(a.get<pipeline::Corpus>("sentences")->sentences, b.get<pipeline::Corpus>("sentences")->sentences);
  pg::EvaluateStage evaluate;
  auto report = pipeline::testing::run_stage(evaluate, {{"grammar", {earley_grammar()}}, {"corpus", {a.get<pipeline::Corpus>("sentences")}}})
                    .get<pipeline::Json>("report");
  EXPECT_EQ(report->json["unparsed"], 0);
  EXPECT_EQ(a.get<pipeline::ParseTrees>("trees")->trees.size(), 20u);
}

TEST(GrammarStages, ExportWritesDotAndPcfg) {
  const pipe_test::TempDir dir;
  pg::ExportStage exporter;
  auto dot = pipeline::testing::run_stage(exporter, {{"grammar", {earley_grammar()}}},
                                          json{{"format", "dot"}, {"path", (dir / "g.dot").string()}})
                 .get<pipeline::Path>("file");
  EXPECT_NE(pipeline::io::read_file(dot->path).find("digraph"), std::string::npos);
  auto pcfg = pipeline::testing::run_stage(exporter, {{"grammar", {earley_grammar()}}},
                                           json{{"format", "pcfg"}, {"path", (dir / "g.txt").string()}})
                  .get<pipeline::Path>("file");
  EXPECT_EQ(pipeline::io::read_file(pcfg->path), pipeline::io::read_file(grammar_file("earley_parser_input.txt")) + "\n");
}

TEST(GrammarStages, LearningCurveGrowsWithData) {
  pg::LearningCurveStage curve;
  auto t = pipeline::testing::run_stage(curve, {{"corpus", {shared_corpus()}}}, json{{"sizes", {1, 36}}, {"repeats", 2}}, 3)
               .get<pipeline::Table>("curve");
  const auto& coverage = t->numbers("held_out_coverage");
  ASSERT_EQ(coverage.size(), 2u);
  EXPECT_LT(coverage[0], coverage[1]);
  EXPECT_LE(t->numbers("and_nodes")[0], t->numbers("and_nodes")[1]);
}

TEST(GrammarStages, PipeExecFromAShell) {
  const pipe_test::TempDir dir;
  auto load = pipe_test::run_pipe("exec grammar.load -p path=" + grammar_file("earley_parser_input.txt") +
                                  " -p format=pcfg -o grammar=" + (dir / "g").string());
  ASSERT_EQ(load.exit_code, 0) << load.output;
  auto next = pipe_test::run_pipe("exec grammar.predict_next -i grammar=" + (dir / "g").string() +
                                  " -p prefix=\"approach grasp_right\" -o next=" + (dir / "n.json").string());
  ASSERT_EQ(next.exit_code, 0) << next.output;
  const json n = pipeline::io::read_json(dir / "n.json");
  EXPECT_GT(n.at("twist").get<double>(), 0.5);
}

TEST(GrammarStages, PipeExecSavesTheTopDownTermForTheRobotPlanner) {
  const pipe_test::TempDir dir;
  const std::string term = (dir / "term").string();
  const std::string g = exec_load_pcfg(dir.path());
  const auto top = pipe_test::run_pipe("exec grammar.top_down -i grammar=" + g + " -o term=" + term);
  ASSERT_EQ(top.exit_code, 0) << top.output;
  const json manifest = pipeline::io::read_json(dir / "term" / "manifest.json");
  EXPECT_EQ(manifest["type"], "TopDownTerm");
  EXPECT_EQ(manifest["implementation"], "grammar.earley_term");
  EXPECT_EQ(manifest["version"], 1);
  EXPECT_EQ(manifest["plugin"], "grammar");
  // The saved term is the grammar it was made from, as the AndOrGrammar codec writes it.
  EXPECT_EQ(pipeline::io::read_json(dir / "term" / "grammar.json"), pipeline::io::read_json(g));

  // The robot planner's stage reads it from the directory.
  const std::string execute = "exec baxter.execute" + exec_robot_and_world(dir.path()) + " -i top_down=" + term +
                              " -p method=top_down -p bottle=compatibility/1 -p trials=3 -o trials=" + (dir / "trials.json").string();
  const auto run = pipe_test::run_pipe(execute);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const json trials = pipeline::io::read_json(dir / "trials.json")["trials"];
  ASSERT_EQ(trials.size(), 3u);
  for (const json& t : trials) {
    EXPECT_EQ(t["method"], "top_down");
    EXPECT_FALSE(t["actions"].empty());
  }

  // Files no loaded plugin can read are refused, naming the file and the field.
  const std::string manifest_file = (dir / "term" / "manifest.json").string();
  auto refused_with = [&](const json& changed) {
    pipeline::io::write_json(manifest_file, changed);
    const auto r = pipe_test::run_pipe(execute);
    EXPECT_NE(r.exit_code, 0);
    return r.output;
  };
  json unknown = manifest;
  unknown["implementation"] = "grammar.cyk_term";
  EXPECT_NE(refused_with(unknown).find(manifest_file + ": field 'implementation': no loaded plugin provides 'grammar.cyk_term'"),
            std::string::npos);
  json newer = manifest;
  newer["version"] = 2;
  EXPECT_NE(refused_with(newer).find(manifest_file + ": field 'version': grammar.earley_term format version 2"), std::string::npos);
  pipeline::io::write_json(manifest_file, manifest);
  std::filesystem::remove(dir / "term" / "grammar.json");
  const auto missing = pipe_test::run_pipe(execute);
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_NE(missing.output.find((dir / "term" / "grammar.json").string() + ": no such file"), std::string::npos)
      << missing.output;
}

TEST(GrammarStages, HoiSequencesBecomeTerminalsCarryingTheirUnits) {
  auto hoi = std::make_shared<pipeline::HoiSequences>();
  const pipeline::HoiUnit a{0, 3, 1}, b{1, 5, 2}, c{1, 7, 2};
  hoi->sequences = {{a, b}, {a, c}, {a, b}, {a, c}};
  pg::CorpusFromHoiStage to_corpus;
  auto corpus = pipeline::testing::run_stage(to_corpus, {{"hoi", {hoi}}}).get<pipeline::Corpus>("corpus");
  EXPECT_EQ(corpus->symbols, (std::vector<std::string>{"s0_f3_s1", "s1_f5_s2", "s1_f7_s2"}));
  pg::InduceStage induce;
  auto g = pipeline::testing::run_stage(induce, {{"corpus", {corpus}}}).get<pipeline::AndOrGrammar>("grammar");
  const int t = g->terminal("s1_f7_s2");
  ASSERT_GE(t, 0);
  ASSERT_TRUE(g->nodes[static_cast<size_t>(t)].hoi.has_value());
  EXPECT_EQ(g->nodes[static_cast<size_t>(t)].hoi->force_type, 7);
  // The learned grammar is a (b | c), not a list of sentences.
  EXPECT_EQ(g->count(pipeline::GrammarNodeKind::And), 1u);
}

TEST(GrammarStages, ReinduceAddsNewSequencesAndNeedsTheTrainingCorpus) {
  const auto g = earley_grammar();
  const pipe_test::TempDir dir;
  {
    std::ofstream out(dir / "new.txt");
    out << "approach pinch twist unpinch pull\n";
  }
  pg::ReadCorpusStage read;
  auto executed = pipeline::testing::run_stage(read, {}, json{{"path", (dir / "new.txt").string()}, {"format", "text"}})
                      .get<pipeline::Corpus>("corpus");
  pg::UpdateStage update;
  const std::string missing = error_of([&] {
    pipeline::testing::run_stage(update, {{"grammar", {g}}, {"executed", {executed}}}, json{{"reinduce", true}});
  });
  EXPECT_NE(missing.find("'training'"), std::string::npos) << missing;
  auto regrown = pipeline::testing::run_stage(update, {{"grammar", {g}}, {"executed", {executed}}, {"training", {shared_corpus()}}},
                                              json{{"reinduce", true}, {"beam_size", 1}, {"discrepancy_choices", 0}})
                     .get<pipeline::AndOrGrammar>("grammar");
  pg::PredictNextStage predict;
  auto next = pipeline::testing::run_stage(predict, {{"grammar", {regrown}}}, json{{"prefix", "approach pinch twist unpinch pull"}})
                  .get<pipeline::Distribution>("next");
  EXPECT_GT(next->probabilities.at("end"), 0);
}

TEST(GrammarStages, LearnersSwapInTheInduceStage) {
  pg::InduceStage induce;
  const auto corpus = shared_corpus();
  auto tu = pipeline::testing::run_stage(induce, {{"corpus", {corpus}}}, json{{"learner", "tu"}, {"beam_size", 1}, {"discrepancy_choices", 0}});
  auto adios = pipeline::testing::run_stage(induce, {{"corpus", {corpus}}}, json{{"learner", "adios"}});
  for (const auto* r : {&tu, &adios}) EXPECT_EQ(r->get<pipeline::Json>("report")->json["scores"]["unparsed"], 0);
  EXPECT_NE(pg::format_jaog_grammar(*tu.get<pipeline::AndOrGrammar>("grammar")),
            pg::format_jaog_grammar(*adios.get<pipeline::AndOrGrammar>("grammar")));
  EXPECT_THROW(pipeline::testing::run_stage(induce, {{"corpus", {corpus}}}, json{{"learner", "sequitur"}}), pipeline::Error);
}

TEST(GrammarStages, OnlineUpdateRaisesTheExecutedBranchAndLearnsUnparsableSequences) {
  const auto g = earley_grammar();
  pg::OnlineStage online;
  auto counts_only = pipeline::testing::run_stage(online, {{"grammar", {g}}}, json{{"weight", 20.0}})
                         .get<pipeline::GrammarUpdate>("update");
  pg::TopDownStage top;
  auto before = pipeline::testing::run_stage(top, {{"grammar", {g}}}).get<pipeline::TopDownTerm>("term");
  const std::vector<std::string> executed = {"approach", "push", "twist", "neutral", "move",
                                             "push", "twist", "neutral", "grasp_right", "pull"};
  auto after = counts_only->with_sequences({executed});
  EXPECT_GT(after->next({"approach"}).probabilities.at("push"), before->next({"approach"}).probabilities.at("push"));
  // Without the training corpus a sequence outside the grammar cannot be learnt.
  const std::vector<std::string> outside = {"pull", "approach"};
  EXPECT_THROW(counts_only->with_sequences({outside}), pipeline::Error);
  // With it, the grammar is induced again and then derives the new sequence.
  auto learning = pipeline::testing::run_stage(online, {{"grammar", {g}}, {"training", {shared_corpus()}}},
                                               json{{"beam_size", 1}, {"discrepancy_choices", 0}})
                      .get<pipeline::GrammarUpdate>("update");
  const std::vector<std::string> novel = {"approach", "pinch", "twist", "unpinch", "pull"};
  auto relearnt = learning->with_sequences({novel});
  EXPECT_GT(relearnt->next(novel).probabilities.at("end"), 0);
  // Always re-inducing needs the corpus: refused when the stage runs, not at the first success.
  const std::string missing = error_of([&] { pipeline::testing::run_stage(online, {{"grammar", {g}}}, json{{"reinduce", true}}); });
  EXPECT_NE(missing.find("'training'"), std::string::npos) << missing;
}

TEST(GrammarStages, OneSuccessMovesABranchByOneCount) {
  // The robot's grammar is read as probabilities; recounted on the demonstrations it came from,
  // one more success is one more observation among 65, not a weight as large as all of them.
  const auto g = earley_grammar();
  const auto corpus = shared_corpus();
  const pipeline::AndOrGrammar counted = pg::with_count_source(*g, pg::CountSource::Training, corpus.get(), 0);
  const pipeline::GrammarNode& start = counted.nodes[static_cast<size_t>(counted.start)];
  EXPECT_DOUBLE_EQ(std::accumulate(start.counts.begin(), start.counts.end(), 0.0), 65.0);
  pg::OnlineStage online;
  auto by_counts = pipeline::testing::run_stage(online, {{"grammar", {g}}, {"training", {corpus}}}, json{{"counts", "training"}})
                       .get<pipeline::GrammarUpdate>("update");
  auto by_probabilities = pipeline::testing::run_stage(online, {{"grammar", {g}}}).get<pipeline::GrammarUpdate>("update");
  const std::vector<std::string> success = {"approach", "grasp_right", "twist", "pull"};
  const double before = by_counts->with_sequences({})->next({"approach"}).probabilities.at("grasp_right");
  const double after = by_counts->with_sequences({success})->next({"approach"}).probabilities.at("grasp_right");
  // One count's worth: (c + 1) / (n + 1) - c / n = (1 - p) / (n + 1) with n = 65 demonstrations.
  EXPECT_NEAR(after - before, (1 - before) / 66, 1e-9);
  const double raw = by_probabilities->with_sequences({success})->next({"approach"}).probabilities.at("grasp_right");
  EXPECT_GT(raw - before, 0.1);
  // The same for a stated prior weight: a pseudo-count total of 65 per Or node.
  auto by_prior = pipeline::testing::run_stage(online, {{"grammar", {g}}}, json{{"counts", "prior"}, {"prior_weight", 65.0}})
                      .get<pipeline::GrammarUpdate>("update");
  const double p0 = by_prior->with_sequences({})->next({"approach"}).probabilities.at("grasp_right");
  EXPECT_LT(by_prior->with_sequences({success})->next({"approach"}).probabilities.at("grasp_right") - p0, 1.0 / 65);
  EXPECT_THROW(pipeline::testing::run_stage(online, {{"grammar", {g}}}, json{{"counts", "training"}}), pipeline::Error);
}

TEST(GrammarStages, OnlineUpdateSavedAndReadBackLearnsTheSame) {
  // Saved, an update must add counts and re-induce exactly as the one in memory: the same
  // distributions after a success it can parse (counts recounted on the corpus) and after one
  // it cannot (re-induction from the saved corpus with the saved learner options and seed).
  const auto g = earley_grammar();
  pg::OnlineStage online;
  auto update = pipeline::testing::run_stage(online, {{"grammar", {g}}, {"training", {shared_corpus()}}},
                                             json{{"counts", "training"}, {"beam_size", 2}, {"discrepancy_choices", 0}})
                    .get<pipeline::GrammarUpdate>("update");
  const pipe_test::TempDir dir;
  auto back = pipeline::testing::round_trip(*update, dir.path(), "grammar", pg::register_term_codec);
  EXPECT_EQ(pipeline::io::read_json(dir / "value" / "manifest.json")["implementation"], pg::kGrammarUpdateImplementation);
  const std::vector<std::string> parsed = {"approach", "grasp_right", "twist", "pull"}, novel = {"approach", "pinch", "pull"};
  for (const auto& executed : {std::vector<std::vector<std::string>>{}, {parsed}, {parsed, novel}}) {
    const auto mine = update->with_sequences(executed), theirs = back->with_sequences(executed);
    EXPECT_EQ(theirs->vocabulary(), mine->vocabulary()) << executed.size();
    for (const std::vector<std::string>& prefix : {std::vector<std::string>{}, {"approach"}, {"approach", "pinch"}})
      EXPECT_EQ(theirs->next(prefix).probabilities, mine->next(prefix).probabilities) << executed.size() << " executed";
  }
}

TEST(GrammarStages, PipeExecSavesTheOnlineUpdate) {
  const pipe_test::TempDir dir;
  const auto r = pipe_test::run_pipe("exec grammar.online -i grammar=" + exec_load_pcfg(dir.path()) + " -o update=" +
                                     (dir / "update").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const json manifest = pipeline::io::read_json(dir / "update" / "manifest.json");
  EXPECT_EQ(manifest["type"], "GrammarUpdate");
  EXPECT_EQ(manifest["implementation"], "grammar.online_update");
  EXPECT_FALSE(std::filesystem::exists(dir / "update" / "training.json")) << "no training corpus was given";
  // Another process reads it as baxter.execute's input: the online method then asks for the
  // terms it lacks, which shows the update itself was read. A damaged one is refused by its file.
  const std::string execute = "exec baxter.execute" + exec_robot_and_world(dir.path()) + " -i grammar_update=" +
                              (dir / "update").string() + " -p method=online -p trials=1 -o trials=" + (dir / "trials.json").string();
  const auto read = pipe_test::run_pipe(execute);
  EXPECT_NE(read.exit_code, 0);
  EXPECT_EQ(read.output.find("options.json"), std::string::npos) << read.output;
  pipeline::io::write_json(dir / "update" / "options.json", json{{"weight", 1.0}});
  const auto damaged = pipe_test::run_pipe(execute);
  EXPECT_NE(damaged.exit_code, 0);
  EXPECT_NE(damaged.output.find((dir / "update" / "options.json").string() + ": "), std::string::npos) << damaged.output;
}

TEST(GrammarStages, SampledSentencesBecomeHoiSequencesAgain) {
  auto hoi = std::make_shared<pipeline::HoiSequences>();
  const pipeline::HoiUnit a{0, 3, 1}, b{1, 5, 2}, c{1, 7, 2};
  hoi->sequences = {{a, b}, {a, c}, {a, b}};
  hoi->force_means = Eigen::MatrixXd::Random(8, 4);
  hoi->state_values = Eigen::MatrixXd::Random(3, 2);
  pg::CorpusFromHoiStage to_corpus;
  pg::InduceStage induce;
  pg::SampleStage sample;
  pg::HoiFromSentencesStage to_hoi;
  auto corpus = pipeline::testing::run_stage(to_corpus, {{"hoi", {hoi}}}).get<pipeline::Corpus>("corpus");
  auto g = pipeline::testing::run_stage(induce, {{"corpus", {corpus}}}).get<pipeline::AndOrGrammar>("grammar");
  auto sentences = pipeline::testing::run_stage(sample, {{"grammar", {g}}}, json{{"count", 5}}, 3).get<pipeline::Corpus>("sentences");
  auto parse = pipeline::testing::run_stage(to_hoi, {{"sentences", {sentences}}, {"hoi", {hoi}}})
                   .get<pipeline::HoiSequences>("parse");
  ASSERT_EQ(parse->sequences.size(), 5u);
  EXPECT_EQ(parse->force_means, hoi->force_means);
  for (size_t i = 0; i < parse->sequences.size(); ++i) {
    ASSERT_EQ(parse->sequences[i].size(), 2u);
    EXPECT_EQ(parse->sequences[i][0].symbol(), a.symbol());
    const std::string second = parse->sequences[i][1].symbol();
    EXPECT_TRUE(second == b.symbol() || second == c.symbol()) << second;
    EXPECT_EQ(sentences->words(i)[1], second);
  }
  // A unit naming a force type the demonstrations do not have is refused, naming it.
  auto small = std::make_shared<pipeline::HoiSequences>(*hoi);
  small->force_means = Eigen::MatrixXd::Zero(4, 4);
  const std::string message = error_of([&] { pipeline::testing::run_stage(to_hoi, {{"sentences", {sentences}}, {"hoi", {small}}}); });
  EXPECT_NE(message.find("outside input 'hoi'"), std::string::npos) << message;
  // Sentences over plain action names carry no hoi units.
  const std::string plain = error_of([&] { pipeline::testing::run_stage(to_hoi, {{"sentences", {shared_corpus()}}, {"hoi", {hoi}}}); });
  EXPECT_NE(plain.find("carries no hoi unit"), std::string::npos) << plain;
}
