// Training reports: loss curves and confusion matrices as tables (CSV through the Table codec)
// and as small self-contained SVG plots in a stage's artifact directory.
#pragma once

#include "loss_curve.h"

#include <pipe/types.h>

#include <filesystem>
#include <string>
#include <vector>

namespace pipeline::nn {

// Columns epoch (1-based), train, validation, best (1 on the epoch whose weights were kept).
Table loss_table(const LossCurve& curve);
// Both curves on a log-scaled loss axis, the kept epoch marked.
void write_loss_plot(const std::filesystem::path& svg, const LossCurve& curve, const std::string& title);

// Rows = true action, columns = predicted action, over the action vocabulary; the table's first
// column names the true action, then one count column per predicted action.
Table confusion_table(const std::vector<int>& truth, const std::vector<int>& predicted);
void write_confusion_plot(const std::filesystem::path& svg, const std::vector<int>& truth,
                          const std::vector<int>& predicted, const std::string& title);

double accuracy(const std::vector<int>& truth, const std::vector<int>& predicted);

}  // namespace pipeline::nn
