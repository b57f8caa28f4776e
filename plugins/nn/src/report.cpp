#include "report.h"

#include "actions.h"

#include <pipe/error.h>
#include <pipe/io.h>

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
  constexpr double W = 640, H = 400, left = 70, right = 20, top = 40, bottom = 50;
  const size_t n = curve.train.size();
  if (n == 0) throw Error("no loss curve to plot");
  double lo = INFINITY, hi = -INFINITY;
  for (const auto* series : {&curve.train, &curve.validation})
    for (double v : *series)
      if (v > 0) lo = std::min(lo, v), hi = std::max(hi, v);
  if (!(lo < hi)) hi = lo * 10 + 1e-12;
  const double l0 = std::floor(std::log10(lo)), l1 = std::ceil(std::log10(hi));
  const auto x = [&](size_t i) { return left + (W - left - right) * (n == 1 ? 0.0 : double(i) / double(n - 1)); };
  const auto y = [&](double v) {
    const double l = std::log10(std::max(v, lo));
    return top + (H - top - bottom) * (1.0 - (l - l0) / std::max(1.0, l1 - l0));
  };
  std::string s = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" font-family=\"sans-serif\" "
      "font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      "<text x=\"{}\" y=\"22\" font-size=\"15\">{}</text>\n",
      W, H, left, title);
  for (double l = l0; l <= l1; ++l)
    s += fmt::format(
        "<line x1=\"{0}\" x2=\"{1}\" y1=\"{2:.1f}\" y2=\"{2:.1f}\" stroke=\"#ddd\"/>"
        "<text x=\"{3}\" y=\"{4:.1f}\" text-anchor=\"end\">1e{5}</text>\n",
        left, W - right, y(std::pow(10.0, l)), left - 6, y(std::pow(10.0, l)) + 4, static_cast<int>(l));
  const auto polyline = [&](const std::vector<double>& v, const char* colour) {
    std::string points;
    for (size_t i = 0; i < v.size(); ++i) points += fmt::format("{:.1f},{:.1f} ", x(i), y(v[i]));
    return fmt::format("<polyline fill=\"none\" stroke=\"{}\" stroke-width=\"1.5\" points=\"{}\"/>\n", colour, points);
  };
  s += polyline(curve.train, "#1f77b4") + polyline(curve.validation, "#d62728");
  const double bx = x(static_cast<size_t>(curve.best_epoch));
  s += fmt::format("<line x1=\"{0:.1f}\" x2=\"{0:.1f}\" y1=\"{1}\" y2=\"{2}\" stroke=\"#555\" stroke-dasharray=\"4\"/>\n",
                   bx, top, H - bottom);
  s += fmt::format(
      "<text x=\"{0}\" y=\"{1}\" text-anchor=\"middle\">epoch (1..{2}; kept: {3})</text>\n"
      "<text x=\"{4}\" y=\"{5}\" fill=\"#1f77b4\">train</text><text x=\"{4}\" y=\"{6}\" fill=\"#d62728\">validation</text>\n"
      "</svg>\n",
      (left + W - right) / 2, H - 15, n, curve.best_epoch + 1, W - right - 80, top + 15, top + 30);
  io::write_file_atomic(svg, s);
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
  const int k = static_cast<int>(names.size());
  std::vector<std::vector<int>> counts(static_cast<size_t>(k), std::vector<int>(static_cast<size_t>(k), 0));
  std::vector<int> row_total(static_cast<size_t>(k), 0);
  for (size_t i = 0; i < truth.size(); ++i) {
    ++counts[static_cast<size_t>(truth[i])][static_cast<size_t>(predicted[i])];
    ++row_total[static_cast<size_t>(truth[i])];
  }
  constexpr int cell = 34, left = 110, top = 130;
  const int size = left + k * cell + 20;
  std::string s = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" font-family=\"sans-serif\" "
      "font-size=\"11\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      "<text x=\"10\" y=\"20\" font-size=\"14\">{2} (rows: true, columns: predicted)</text>\n",
      size, top + k * cell + 20, title);
  for (int a = 0; a < k; ++a) {
    s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"end\">{}</text>\n", left - 6, top + a * cell + cell / 2 + 4,
                     names[static_cast<size_t>(a)]);
    s += fmt::format("<text transform=\"translate({},{}) rotate(-60)\">{}</text>\n", left + a * cell + cell / 2,
                     top - 6, names[static_cast<size_t>(a)]);
  }
  for (int r = 0; r < k; ++r)
    for (int c = 0; c < k; ++c) {
      const int n = counts[static_cast<size_t>(r)][static_cast<size_t>(c)];
      const double share = row_total[static_cast<size_t>(r)] ? double(n) / row_total[static_cast<size_t>(r)] : 0.0;
      const int shade = static_cast<int>(255 - 200 * share);
      s += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"rgb({},{},255)\" stroke=\"#ccc\"/>",
                       left + c * cell, top + r * cell, cell, cell, shade, shade);
      if (n) s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>", left + c * cell + cell / 2,
                              top + r * cell + cell / 2 + 4, n);
      s += "\n";
    }
  s += "</svg>\n";
  io::write_file_atomic(svg, s);
}

double accuracy(const std::vector<int>& truth, const std::vector<int>& predicted) {
  if (truth.empty() || truth.size() != predicted.size()) throw Error("accuracy needs equally many, non-zero labels");
  size_t right = 0;
  for (size_t i = 0; i < truth.size(); ++i) right += truth[i] == predicted[i];
  return static_cast<double>(right) / static_cast<double>(truth.size());
}

}  // namespace pipeline::nn
