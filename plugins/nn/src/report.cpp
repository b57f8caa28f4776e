#include "report.h"

#include "actions.h"

#include <pipe/error.h>
#include <pipe/io.h>
#include <pipe/plot.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace pipeline::nn {

Table loss_table(const LossCurve& curve) {
  std::vector<double> epoch, best;
  for (size_t i = 0; i < curve.train.size(); ++i) {
    epoch.push_back(static_cast<double>(i + 1));
    best.push_back(static_cast<int64_t>(i) == curve.best_epoch ? 1.0 : 0.0);
  }
  Table t;
  t.add("epoch", epoch).add("train", curve.train).add("validation", curve.validation).add("best", best);
  return t;
}

void write_loss_plot(const std::filesystem::path& svg, const LossCurve& curve, const std::string& title) {
  const size_t n = curve.train.size();
  if (n == 0) throw Error("no loss curve to plot");
  // Losses span decades: drawn as log10, with the epoch early stopping kept marked.
  std::vector<double> epoch(n), train(n), validation(curve.validation.size());
  const auto log10_or_nan = [](double v) { return v > 0 ? std::log10(v) : std::nan(""); };
  for (size_t i = 0; i < n; ++i) epoch[i] = static_cast<double>(i + 1), train[i] = log10_or_nan(curve.train[i]);
  for (size_t i = 0; i < validation.size(); ++i) validation[i] = log10_or_nan(curve.validation[i]);
  std::vector<plot::Series> series{{"train", epoch, train, "#1f77b4"}, {"validation", epoch, validation, "#d62728"}};
  const double kept = static_cast<double>(curve.best_epoch + 1);
  double lo = INFINITY, hi = -INFINITY;
  for (const auto* losses : {&train, &validation})
    for (double x : *losses)
      if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
  if (std::isfinite(lo)) series.push_back({fmt::format("kept: epoch {}", curve.best_epoch + 1), {kept, kept}, {lo, hi}, "#555555", 1.0});
  plot::line_chart(svg, title, "epoch", "loss (log10)", series);
}

Table confusion_table(const std::vector<int>& truth, const std::vector<int>& predicted) {
  const auto& names = action_vocabulary();
  const size_t k = names.size();
  std::vector<std::vector<double>> counts(k, std::vector<double>(k, 0.0));
  for (size_t i = 0; i < truth.size(); ++i)
    counts[static_cast<size_t>(predicted[i])][static_cast<size_t>(truth[i])] += 1;
  Table t;
  t.add("true_action", names);
  for (size_t p = 0; p < k; ++p) t.add(names[p], counts[p]);
  return t;
}

void write_confusion_plot(const std::filesystem::path& svg, const std::vector<int>& truth,
                          const std::vector<int>& predicted, const std::string& title) {
  const auto& names = action_vocabulary();
  const Eigen::Index k = static_cast<Eigen::Index>(names.size());
  Eigen::MatrixXd share = Eigen::MatrixXd::Zero(k, k);
  for (size_t i = 0; i < truth.size(); ++i) share(truth[i], predicted[i]) += 1;
  for (Eigen::Index r = 0; r < k; ++r) {
    const double total = share.row(r).sum();
    if (total > 0) share.row(r) /= total;
    else share.row(r).setConstant(std::nan(""));  // no window of this action
  }
  plot::heatmap(svg, {title, "true action", "predicted action", share, names, names,
                      "share of the true action's windows", "no window"});
}

double accuracy(const std::vector<int>& truth, const std::vector<int>& predicted) {
  if (truth.empty() || truth.size() != predicted.size()) throw Error("accuracy needs equally many, non-zero labels");
  size_t right = 0;
  for (size_t i = 0; i < truth.size(); ++i) right += truth[i] == predicted[i];
  return static_cast<double>(right) / static_cast<double>(truth.size());
}

}  // namespace pipeline::nn
