#include "stages.h"

#include <pipe/context.h>
#include <pipe/error.h>
#include <pipe/io.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace pipeline::nn {

namespace {

// The figures compared on every fold, as each training stage names them in its metrics ('/'
// separates the levels of a nested figure): nn.train_planner's accuracies, or nn.train_embodiment's
// transfer scores on held-out executions and on the other day.
const std::vector<std::string> kPlannerFigures = {"accuracy", "logistic_regression_accuracy",
                                                  "current_action_baseline_accuracy", "majority_baseline_accuracy"};
const std::vector<std::string> kEmbodimentFigures = {
    "held_out_executions/residual", "held_out_executions/constant_predictor_residual",
    "held_out_executions/mapped_next_action_accuracy", "held_out_executions/current_action_prior_accuracy",
    "other_day/residual", "other_day/constant_predictor_residual",
    "other_day/mapped_next_action_accuracy", "other_day/current_action_prior_accuracy"};

const nlohmann::json* figure(const nlohmann::json& m, const std::string& path) {
  const nlohmann::json* at = &m;
  size_t from = 0;
  while (true) {
    const size_t slash = path.find('/', from);
    const std::string key = path.substr(from, slash == std::string::npos ? std::string::npos : slash - from);
    if (!at->is_object() || !at->contains(key)) return nullptr;
    at = &(*at)[key];
    if (slash == std::string::npos) return at->is_number() ? at : nullptr;
    from = slash + 1;
  }
}

}  // namespace

FoldReport::FoldReport()
    : Stage("nn.fold_report",
            "Cross-validated figures of a training stage run once per held-out fold (test_fold 0..k-1 of the same "
            "folds), side by side with their mean and sample standard deviation. For nn.train_planner: the "
            "next-action accuracy through the embedding, the logistic regression on all features and the "
            "current-action and majority baselines; for nn.train_embodiment: the residual beside the best constant "
            "and the mapped next-action accuracy beside the current-action prior, on held-out executions and on "
            "the other day.") {}

void FoldReport::run(Context& ctx) const {
  const auto runs = ctx.get(folds);
  if (runs.size() < 2) throw Error(fmt::format("input 'folds': {} metrics, need one per fold (at least 2)", runs.size()));
  const bool embodiment = runs.front()->json.contains("held_out_executions");
  const std::vector<std::string>& figures = embodiment ? kEmbodimentFigures : kPlannerFigures;
  const char* kind = embodiment ? "nn.train_embodiment" : "nn.train_planner";
  Table table;
  std::vector<double> fold_numbers, test_count, train_count;
  nlohmann::json summary = nlohmann::json::object();
  for (size_t r = 0; r < runs.size(); ++r) {
    const auto& m = runs[r]->json;
    for (const auto& f : figures)
      if (!figure(m, f)) throw Error(fmt::format("input 'folds', entry {}: no '{}' (not {} metrics?)", r + 1, f, kind));
    if (m.value("evaluated_on", "") != "test")
      throw Error(fmt::format("input 'folds', entry {}: evaluated on '{}' samples, not held-out test samples", r + 1,
                              m.value("evaluated_on", "")));
    fold_numbers.push_back(static_cast<double>(r));
    if (embodiment) {
      test_count.push_back(m["held_out_executions"]["samples"].get<double>());
      train_count.push_back(m["pairs"]["train"].get<double>() + (m.value("refit", false) ? m["pairs"]["validation"].get<double>() : 0.0));
    } else {
      test_count.push_back(m["windows"]["test"].get<double>());
      train_count.push_back(m["windows"].value("final_training", m["windows"]["train"].get<double>()));
    }
  }
  table.add("fold", fold_numbers)
      .add(embodiment ? "test_samples" : "test_windows", test_count)
      .add(embodiment ? "training_pairs" : "training_windows", train_count);
  for (const auto& f : figures) {
    std::vector<double> values;
    for (const auto& run : runs) values.push_back(figure(run->json, f)->get<double>());
    double mean = 0;
    for (double v : values) mean += v;
    mean /= static_cast<double>(values.size());
    double variance = 0;
    for (double v : values) variance += (v - mean) * (v - mean);
    const double sd = std::sqrt(variance / static_cast<double>(values.size() - 1));
    const nlohmann::json entry = {{"mean", mean}, {"sd", sd}, {"folds", values}};
    if (const size_t slash = f.find('/'); slash != std::string::npos)
      summary[f.substr(0, slash)][f.substr(slash + 1)] = entry;
    else
      summary[f] = entry;
    std::string column = f;
    std::replace(column.begin(), column.end(), '/', '.');
    table.add(column, values);
    ctx.log().info("{}: mean {:.4g}, sd {:.3g} over {} folds", f, mean, sd, values.size());
  }
  summary["folds"] = runs.size();
  io::write_csv(ctx.results() / "folds.csv", table);
  ctx.set(report, Json(summary));
  ctx.set(per_fold, table);
}

}  // namespace pipeline::nn
