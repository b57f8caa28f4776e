#include "learner_outputs.h"

#include <pipe/plot.h>

#include <cmath>

namespace pipeline::qlearn {

void write_learner_plots(Context& ctx, const LearnerResult& result, const std::string& training_column,
                         const std::string& training_label) {
  const std::vector<double>& x = result.training.numbers(result.training.names.front());
  // The paper's Fig. 7a: training in red, greedy evaluation in blue.
  std::vector<plot::Series> series;
  series.push_back({training_label, x, result.training.numbers(training_column), "#d62728"});
  if (training_column == "return")
    series.push_back({"greedy evaluation (mean)", result.evaluation.numbers("episode"),
                      result.evaluation.numbers("mean_return"), "#1f77b4"});
  // One episode's return is noisy (exploration): its running mean shows the learning.
  if (training_column == "return") series.front().running_mean = 25;
  plot::line_chart(ctx.artifacts() / "rewards.svg", "Cumulative reward per episode", result.training.names.front(),
                   training_column == "return" ? "cumulative reward" : training_column, series);
  if (training_column != "return")
    plot::line_chart(ctx.artifacts() / "evaluation.svg", "Greedy policy return", "sweep", "mean return",
                     {{"greedy evaluation", result.evaluation.numbers("episode"),
                       result.evaluation.numbers("mean_return"), "#1f77b4"}});
  Eigen::MatrixXd shown = result.table.q;
  for (Eigen::Index i = 0; i < result.visits.size(); ++i)
    if (result.visits.data()[i] == 0) shown.data()[i] = std::nan("");
  plot::heatmap(ctx.artifacts() / "q_table.svg",
                {"Q-table", "state", "force type", shown, {}, {}, "Q (expected discounted reward)", "never tried"});
}

}  // namespace pipeline::qlearn
