#include "recordings.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace pipeline::baxter {

std::vector<SensorSample> read_recording(const std::filesystem::path& csv) {
  std::ifstream in(csv);
  if (!in) throw Error(fmt::format("{}: cannot open", csv.string()));
  std::vector<SensorSample> out;
  std::string line;
  double t0 = std::nan("");
  for (size_t number = 1; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    if (line.back() == ',') cells.push_back("");
    if (cells.size() != 10)
      throw Error(fmt::format("{}: line {} has {} fields, expected 10 (sec, nsec, Fx..Tz, gripper, action)", csv.string(),
                              number, cells.size()));
    SensorSample s;
    try {
      const double t = std::stod(cells[0]) + 1e-9 * std::stod(cells[1]);
      if (std::isnan(t0)) t0 = t;
      s.time = t - t0;
      for (int i = 0; i < 6; ++i) s.wrench[i] = std::stod(cells[static_cast<size_t>(i) + 2]);
      s.gripper = std::stod(cells[8]);
    } catch (const std::exception&) {
      throw Error(fmt::format("{}: line {} has a field that is not a number", csv.string(), number));
    }
    s.label = cells[9];
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<std::filesystem::path> recording_files(const std::filesystem::path& directory) {
  if (!std::filesystem::is_directory(directory)) throw Error(fmt::format("{}: not a directory of recordings", directory.string()));
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(directory)) {
    if (!entry.is_regular_file() || entry.path().extension() != ".csv")
      throw Error(fmt::format("{}: not a recording (.csv file) in the recordings directory", entry.path().string()));
    files.push_back(entry.path());
  }
  if (files.empty()) throw Error(fmt::format("{}: no recording", directory.string()));
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<std::vector<SensorSample>> split_executions(const std::vector<SensorSample>& samples) {
  std::vector<std::vector<SensorSample>> executions(1);
  for (size_t i = 0; i < samples.size(); ++i) {
    if (samples[i].label != "end") {
      executions.back().push_back(samples[i]);
    } else if (i + 1 < samples.size() && samples[i + 1].label != "end") {
      executions.emplace_back();
    }
  }
  executions.erase(std::remove_if(executions.begin(), executions.end(), [](const auto& e) { return e.empty(); }),
                   executions.end());
  return executions;
}

double closed_gripper_reading(const std::vector<SensorSample>& samples, double open_reading) {
  std::map<double, size_t> count;
  for (const auto& s : samples)
    if (s.gripper > open_reading + 50) ++count[s.gripper];
  if (count.empty()) throw Error("closed_gripper_reading: the gripper never closed");
  return std::max_element(count.begin(), count.end(), [](const auto& a, const auto& b) { return a.second < b.second; })->first;
}

std::vector<std::string> action_sequence(const std::vector<SensorSample>& samples) {
  std::vector<std::string> seq;
  std::string last;
  for (const auto& s : samples) {
    if (s.label != last && !s.label.empty() && s.label != "end") seq.push_back(s.label);
    last = s.label;
  }
  return seq;
}

std::vector<std::pair<size_t, size_t>> label_runs(const std::vector<SensorSample>& samples, const std::string& label) {
  std::vector<std::pair<size_t, size_t>> runs;
  for (size_t i = 0; i < samples.size(); ++i) {
    if (samples[i].label != label || (i > 0 && samples[i - 1].label == label)) continue;
    size_t j = i;
    while (j + 1 < samples.size() && samples[j + 1].label == label) ++j;
    runs.emplace_back(i, j);
  }
  return runs;
}

std::vector<double> segment_durations(const std::vector<SensorSample>& samples, const std::string& label) {
  std::vector<double> durations;
  for (const auto& [first, last] : label_runs(samples, label)) durations.push_back(samples[last].time - samples[first].time);
  return durations;
}

HandoverEstimate estimate_handover(const std::vector<double>& durations, double attempt_time) {
  if (durations.empty()) throw Error("estimate_handover: no approach durations");
  if (!(attempt_time > 0)) throw Error("estimate_handover: attempt_time must be positive");
  std::vector<double> sorted = durations;
  std::sort(sorted.begin(), sorted.end());
  HandoverEstimate e;
  e.approaches = static_cast<int>(sorted.size());
  e.single_grasp_duration = sorted[sorted.size() / 2];
  for (double d : sorted) e.failed_grasps += static_cast<int>(std::lround(std::max(0.0, d - e.single_grasp_duration) / attempt_time));
  return e;
}

std::map<std::string, ChannelStats> per_action_stats(const std::vector<std::vector<SensorSample>>& logs) {
  std::map<std::string, ChannelStats> stats;
  std::map<std::string, Eigen::Matrix<double, 7, 1>> sq;
  for (const auto& log : logs)
    for (const auto& s : log) {
      Eigen::Matrix<double, 7, 1> v;
      v.head<6>() = s.wrench;
      v[6] = s.gripper;
      auto& st = stats[s.label];
      st.mean += v;
      auto& q = sq.try_emplace(s.label, Eigen::Matrix<double, 7, 1>::Zero()).first->second;
      q += v.cwiseProduct(v);
      ++st.samples;
    }
  for (auto& [label, st] : stats) {
    const double n = static_cast<double>(st.samples);
    st.mean /= n;
    st.stddev = (sq[label] / n - st.mean.cwiseProduct(st.mean)).cwiseMax(0).cwiseSqrt();
  }
  return stats;
}

}  // namespace pipeline::baxter
