#include "stages.h"

#include "evaluation.h"

#include <pipe/io.h>

namespace pipeline::baxter {

struct EvaluateStage : Stage {
  EvaluateStage()
      : Stage("baxter.evaluate",
              "Classifies trials as the papers do (success with a sequence exactly matching a human demonstration; "
              "success with extra or wrong actions, split as in the thesis; failure from the action sequence; failure "
              "from execution) and writes tables in the shapes of the mirroring paper's Table 1, the compatibility "
              "paper's Tables I-III and the thesis's Table 7.2, with the number of trials and a 95% Wilson interval "
              "per cell, as CSV and Markdown (also in the artifact directory).") {}
  InputList<TrialRecords> trials = input_list<TrialRecords>("trials", "Trial records of any methods and bottles.");
  Input<BottleWorld> world = input<BottleWorld>("world", "The bottles' lock types and paper numbers.");
  Output<Table> table = output<Table>("table", "One row per method, bottle and outcome class.");
  Output<Text> report = output<Text>("report", "The tables as Markdown.");
  Param<std::filesystem::path> demonstrations =
      param("demonstrations", std::filesystem::path(), "Folder with the human demonstrations (sentences.txt, annotation_mapping.txt).")
          .required()
          .existing();

  void run(Context& ctx) const override {
    TrialRecords all;
    for (const auto& t : ctx.get(trials)) all.trials.insert(all.trials.end(), t->trials.begin(), t->trials.end());
    if (all.trials.empty()) throw Error("input 'trials': no trials to evaluate");
    const Demonstrations demos = read_demonstrations(ctx.param(demonstrations));
    Tables tables = make_tables(all, *ctx.get(world), demos);
    io::write_csv(ctx.artifacts() / "tables.csv", tables.cells);
    io::write_file_atomic(ctx.artifacts() / "tables.md", tables.markdown);
    ctx.set(report, Text{tables.markdown});
    ctx.set(table, std::move(tables.cells));
  }
};

void register_evaluate_stage(Registry& r) { r.stage<EvaluateStage>(); }

}  // namespace pipeline::baxter
