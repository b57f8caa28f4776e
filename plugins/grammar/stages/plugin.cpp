// The grammar plugin: T-AOG induction, Earley parsing with prefix probabilities, sampling and
// online update (see plugins/grammar/README.md).
#include <pipe_grammar/stages.h>
#include <pipe_grammar/top_down_term.h>

#include <pipe/plugin.h>

PIPE_PLUGIN("grammar", "0.1.0", [](pipeline::Registry& r) {
  namespace g = pipeline::grammar;
  r.stage<g::ReadCorpusStage>();
  r.stage<g::CorpusFromHoiStage>();
  r.stage<g::HoiFromSentencesStage>();
  r.stage<g::LoadStage>();
  r.stage<g::InduceStage>();
  r.stage<g::EvaluateStage>();
  r.stage<g::SampleStage>();
  r.stage<g::PredictNextStage>();
  r.stage<g::PredictCorpusStage>();
  r.stage<g::TopDownStage>();
  r.stage<g::UpdateStage>();
  r.stage<g::OnlineStage>();
  r.stage<g::ExportStage>();
  r.stage<g::LearningCurveStage>();
  g::register_term_codec(r);
})
