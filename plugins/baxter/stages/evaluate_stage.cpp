#include "stages.h"

#include "episodes.h"
#include "evaluation.h"

#include <pipe/io.h>

namespace pipeline::baxter {

namespace {

// Without the human demonstrations only Table 1's success rates can be told; any other method's
// classes would silently lose "exact match", so its trials are refused.
Demonstrations needing_no_demonstrations(const TrialRecords& trials) {
  for (const auto& t : trials.trials)
    if (t.method != "baseline" && t.method != "mirroring")
      throw Error(fmt::format("parameter 'demonstrations' is not set, but the outcome classes of method '{}' need the "
                              "human demonstrations (a folder with sentences.txt and annotation_mapping.txt)",
                              t.method));
  return {};
}

}  // namespace

struct EvaluateStage : Stage {
  EvaluateStage()
      : Stage("baxter.evaluate",
              "Classifies trials as the papers do (success with a sequence exactly matching a human demonstration; "
              "success with extra or wrong actions, split as in the thesis; failure from the action sequence; failure "
              "from execution) and writes tables in the shapes of the mirroring paper's Table 1, the compatibility "
              "paper's Tables I-III and the thesis's Table 7.2, with the number of trials and a 95% Wilson interval "
              "per cell, as CSV and Markdown (also in the artifact directory); with online learning, also the outcomes "
              "over episodes beside the combined planner's, with a trend test (episodes.csv).") {}
  InputList<TrialRecords> trials = input_list<TrialRecords>("trials", "Trial records of any methods and bottles.");
  Input<BottleWorld> world = input<BottleWorld>("world", "The bottles' lock types and paper numbers.");
  Output<Table> table = output<Table>("table", "One row per method, bottle and outcome class.");
  Output<Text> report = output<Text>("report", "The tables as Markdown.");
  Output<Table> episodes =
      output<Table>("episodes", "Openings and exact successes per block of consecutive trials (online and combined).");
  Param<std::filesystem::path> demonstrations =
      param("demonstrations", std::filesystem::path(),
            "Folder with the human demonstrations (sentences.txt, annotation_mapping.txt): the outcome classes of "
            "Tables I-III, 7.1 and 7.2 need them. Table 1 (baseline, mirroring) counts openings only and runs without.")
          .existing();
  Param<int64_t> episode_block =
      param("episode_block", int64_t{5}, "Consecutive trials per row of the table over episodes (the thesis ran about 20 a bottle).")
          .range(1, 10000);

  void run(Context& ctx) const override {
    TrialRecords all;
    for (const auto& t : ctx.get(trials)) all.trials.insert(all.trials.end(), t->trials.begin(), t->trials.end());
    if (all.trials.empty()) throw Error("input 'trials': no trials to evaluate");
    const Demonstrations demos =
        ctx.param(demonstrations).empty() ? needing_no_demonstrations(all) : read_demonstrations(ctx.param(demonstrations));
    Tables tables = make_tables(all, *ctx.get(world), demos);
    EpisodeTable by_episode = episode_table(all, *ctx.get(world), demos, {"online", "combined"}, static_cast<int>(ctx.param(episode_block)));
    tables.markdown += by_episode.markdown;
    io::write_csv(ctx.artifacts() / "tables.csv", tables.cells);
    if (!by_episode.markdown.empty()) io::write_csv(ctx.artifacts() / "episodes.csv", by_episode.cells);
    io::write_file_atomic(ctx.results() / "tables.md", tables.markdown);
    ctx.set(report, Text{tables.markdown});
    ctx.set(table, std::move(tables.cells));
    ctx.set(episodes, std::move(by_episode.cells));
  }
};

void register_evaluate_stage(Registry& r) { r.stage<EvaluateStage>(); }

}  // namespace pipeline::baxter
