#include "wrench_figure.h"

#include <pipe/io.h>
#include <pipe/plot.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace pipeline::baxter {

namespace {

// A curve of thousands of samples on a chart a few hundred pixels wide: each bucket of samples is
// kept as its lowest and highest value, in time order, so that no spike is lost.
void add_decimated(plot::Series& curve, const std::vector<SensorSample>& log, size_t channel, size_t buckets) {
  const size_t per_bucket = std::max<size_t>(1, (log.size() + buckets - 1) / buckets);
  const auto value = [&](const SensorSample& s) { return channel < 6 ? s.wrench[static_cast<long>(channel)] : s.gripper; };
  for (size_t from = 0; from < log.size(); from += per_bucket) {
    const size_t to = std::min(log.size(), from + per_bucket);
    size_t lo = from, hi = from;
    for (size_t i = from; i < to; ++i) {
      if (value(log[i]) < value(log[lo])) lo = i;
      if (value(log[i]) > value(log[hi])) hi = i;
    }
    for (size_t i : {std::min(lo, hi), std::max(lo, hi)}) {
      curve.x.push_back(log[i].time);
      curve.y.push_back(value(log[i]));
      if (lo == hi) break;
    }
  }
}

// The actions in order of first appearance, so that an action keeps its colour on every chart.
std::vector<std::string> actions_in(const std::vector<SensorSample>& log) {
  std::vector<std::string> actions;
  for (const auto& a : action_sequence(log))
    if (std::find(actions.begin(), actions.end(), a) == actions.end()) actions.push_back(a);
  return actions;
}

}  // namespace

void write_wrench_figures(const std::filesystem::path& dir, const std::string& what, const std::vector<SensorSample>& log,
                          const ActionEnvelopes& envelopes, const std::string& source) {
  const std::vector<std::string> actions = actions_in(log);
  for (size_t c = 0; c < kSensorChannels.size(); ++c) {
    std::vector<plot::Series> series;
    for (size_t a = 0; a < actions.size(); ++a) {
      const auto found = envelopes.find(actions[a]);
      if (found == envelopes.end()) continue;
      const Envelope& e = found->second[c];
      plot::Series band{actions[a] + " (recorded)", {}, {}, plot::palette(a)};
      band.style = plot::Series::Style::band;
      // A band per segment of the action: its first and last sample, then a break.
      for (const auto& [i, j] : label_runs(log, actions[a])) {
        band.x.insert(band.x.end(), {log[i].time, log[j].time, std::nan("")});
        band.y.insert(band.y.end(), {e.low, e.low, std::nan("")});
        band.upper.insert(band.upper.end(), {e.high, e.high, std::nan("")});
      }
      series.push_back(std::move(band));
    }
    plot::Series curve{"trial 1", {}, {}, "#000000", 1.0};
    add_decimated(curve, log, c, 200);  // about two pixels a bucket on the chart
    series.push_back(std::move(curve));
    const std::string title = envelopes.empty() ? fmt::format("{}, {} (no recorded envelope)", kSensorChannels[c], what)
                                                : fmt::format("{}, {}; bands: {}", kSensorChannels[c], what, source);
    plot::line_chart(dir / fmt::format("wrench_{}.svg", kSensorChannels[c]), title, "time (s)",
                     fmt::format("{} ({})", kSensorChannels[c], kSensorUnits[c]), series);
  }
}

std::string envelope_table(const std::map<std::string, ChannelStats>& trials, size_t trial_count,
                           const ActionEnvelopes& envelopes, const std::string& source) {
  std::string md = fmt::format(
      "Per action, the mean ± sd of all {} trials' samples; the recordings' envelope ({}: the union over the days of "
      "mean ± sd) in brackets; **bold**: the trials' mean lies outside it.\n\n| action |",
      trial_count, source);
  for (const char* c : kSensorChannels) md += fmt::format(" {} |", c);
  md += "\n|---|";
  for (size_t c = 0; c < kSensorChannels.size(); ++c) md += "---|";
  md += "\n";
  size_t inside = 0, cells = 0;
  for (const auto& [action, envelope] : envelopes) {
    const auto found = trials.find(action);
    if (found == trials.end()) continue;
    md += "| " + action + " |";
    for (size_t c = 0; c < kSensorChannels.size(); ++c) {
      const double m = found->second.mean[static_cast<long>(c)], s = found->second.stddev[static_cast<long>(c)];
      const bool in = m >= envelope[c].low && m <= envelope[c].high;
      inside += in, ++cells;
      const std::string value = fmt::format("{:.2f} ± {:.2f}", m, s);
      md += fmt::format(" {} [{:.2f}, {:.2f}] |", in ? value : "**" + value + "**", envelope[c].low, envelope[c].high);
    }
    md += "\n";
  }
  md += fmt::format("\n{} of {} cells inside the envelope.\n", inside, cells);
  return md;
}

}  // namespace pipeline::baxter
