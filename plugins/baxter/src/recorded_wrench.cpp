#include "recorded_wrench.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

namespace pipeline::baxter {

namespace {

void add_executions(std::vector<std::vector<SensorSample>>& into, const std::vector<SensorSample>& log) {
  for (auto& execution : split_executions(log)) into.push_back(std::move(execution));
}

}  // namespace

std::string recording_by_closed_reading(const std::map<std::string, std::vector<double>>& readings, double reading) {
  std::string best;
  double distance = 1e9;
  for (const auto& [recording, values] : readings) {
    std::vector<double> v = values;
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    const double d = std::abs(v[v.size() / 2] - reading);
    if (d < distance) distance = d, best = recording;
  }
  if (distance > 4.0)
    throw Error(fmt::format("no named bottle closes the gripper at {} units (nearest: {}, {:.1f} units away)", reading,
                            best.empty() ? "none" : best, distance));
  return best;
}

std::vector<RecordedAction> read_recorded_actions(const std::vector<std::filesystem::path>& days, double open_reading) {
  std::map<std::string, std::vector<double>> readings;  // named bottle -> closed readings
  std::map<std::string, std::map<std::string, std::vector<std::vector<SensorSample>>>> logs;  // bottle, day
  for (const auto& day_dir : days) {
    const std::string day = day_dir.filename().empty() ? day_dir.parent_path().filename().string() : day_dir.filename().string();
    std::vector<std::pair<std::filesystem::path, std::vector<SensorSample>>> unnamed;
    for (const auto& file : recording_files(day_dir)) {
      const std::string name = file.filename().string();
      auto log = read_recording(file);
      if (name.rfind("bottle", 0) == 0 && name.find('_') != std::string::npos) {
        const std::string recording = name.substr(0, name.find('_'));
        readings[recording].push_back(closed_gripper_reading(log, open_reading));
        add_executions(logs[recording][day], log);
      } else {
        unnamed.emplace_back(file, std::move(log));
      }
    }
    for (auto& [file, log] : unnamed) {
      std::string recording;
      try {
        recording = recording_by_closed_reading(readings, closed_gripper_reading(log, open_reading));
      } catch (const Error& e) {
        throw Error(fmt::format("{}: names no bottle, and {}", file.string(), e.what()));
      }
      add_executions(logs[recording][day], log);
    }
  }
  std::vector<RecordedAction> out;
  for (const auto& [recording, by_day] : logs)
    for (const auto& [day, executions] : by_day) {
      std::map<std::string, size_t> with_action;
      for (const auto& e : executions) {
        const auto sequence = action_sequence(e);
        for (const auto& action : std::set<std::string>(sequence.begin(), sequence.end())) ++with_action[action];
      }
      for (const auto& [action, stats] : per_action_stats(executions))
        if (with_action.count(action)) out.push_back({recording, day, action, with_action[action], stats});
    }
  return out;
}

Table recorded_actions_table(const std::vector<RecordedAction>& actions) {
  Table t;
  std::vector<std::string> recording, day, action;
  std::vector<double> executions, samples;
  std::array<std::vector<double>, 7> mean, sd;
  for (const auto& a : actions) {
    recording.push_back(a.recording), day.push_back(a.day), action.push_back(a.action);
    executions.push_back(static_cast<double>(a.executions)), samples.push_back(static_cast<double>(a.stats.samples));
    for (size_t c = 0; c < 7; ++c) mean[c].push_back(a.stats.mean[static_cast<long>(c)]), sd[c].push_back(a.stats.stddev[static_cast<long>(c)]);
  }
  t.add("recording", recording).add("day", day).add("action", action).add("executions", executions).add("samples", samples);
  for (size_t c = 0; c < 7; ++c)
    t.add(std::string(kSensorChannels[c]) + "_mean", mean[c]).add(std::string(kSensorChannels[c]) + "_sd", sd[c]);
  return t;
}

std::vector<RecordedAction> recorded_actions_from(const Table& t) {
  const auto& recording = t.strings("recording");
  const auto& day = t.strings("day");
  const auto& action = t.strings("action");
  const auto& executions = t.numbers("executions");
  const auto& samples = t.numbers("samples");
  std::vector<RecordedAction> out(t.rows());
  for (size_t c = 0; c < 7; ++c) {
    const auto& mean = t.numbers(std::string(kSensorChannels[c]) + "_mean");
    const auto& sd = t.numbers(std::string(kSensorChannels[c]) + "_sd");
    for (size_t i = 0; i < out.size(); ++i)
      out[i].stats.mean[static_cast<long>(c)] = mean[i], out[i].stats.stddev[static_cast<long>(c)] = sd[i];
  }
  for (size_t i = 0; i < out.size(); ++i) {
    out[i].recording = recording[i], out[i].day = day[i], out[i].action = action[i];
    out[i].executions = static_cast<size_t>(executions[i]);
    out[i].stats.samples = static_cast<size_t>(samples[i]);
  }
  return out;
}

ActionEnvelopes envelopes_of(const std::vector<RecordedAction>& actions, const std::string& recording) {
  ActionEnvelopes out;
  for (const auto& a : actions) {
    if (a.recording != recording) continue;
    const bool first = !out.count(a.action);
    auto& channels = out[a.action];
    for (size_t c = 0; c < 7; ++c) {
      const double m = a.stats.mean[static_cast<long>(c)], s = a.stats.stddev[static_cast<long>(c)];
      Envelope& e = channels[c];
      e.low = first ? m - s : std::min(e.low, m - s);
      e.high = first ? m + s : std::max(e.high, m + s);
    }
  }
  return out;
}

void pool_into(std::map<std::string, ChannelStats>& into, const std::map<std::string, ChannelStats>& more) {
  for (const auto& [action, m] : more) {
    ChannelStats& p = into[action];
    const double n1 = static_cast<double>(p.samples), n2 = static_cast<double>(m.samples), n = n1 + n2;
    if (n2 == 0) continue;
    const Eigen::Matrix<double, 7, 1> square = (n1 * (p.stddev.cwiseAbs2() + p.mean.cwiseAbs2()) +
                                                n2 * (m.stddev.cwiseAbs2() + m.mean.cwiseAbs2())) / n;
    p.mean = (n1 * p.mean + n2 * m.mean) / n;
    p.stddev = (square - p.mean.cwiseAbs2()).cwiseMax(0).cwiseSqrt();
    p.samples += m.samples;
  }
}

}  // namespace pipeline::baxter
