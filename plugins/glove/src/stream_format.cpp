#include "stream_format.h"

#include <pipe/error.h>
#include <pipe/io.h>
#include <pipe/types.h>
#include <pipe/vocab/windows.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace pipeline::glove {
namespace {

constexpr const char* kFormat = "pipe-glove-stream";
constexpr int kVersion = 1;
const char* const kQuaternionParts[] = {"qw", "qx", "qy", "qz"};

std::string stem_of(const std::filesystem::path& csv) {
  std::string name = csv.filename().string();
  const std::string suffix = ".glove.csv";
  if (name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
    return name.substr(0, name.size() - suffix.size());
  return csv.stem().string();
}

// A numeric column, or an error naming the first cell that is not a number.
const std::vector<double>& numeric_column(const Table& t, const std::string& name, const std::string& file) {
  if (!t.has(name)) throw Error(fmt::format("{}: missing column '{}'", file, name));
  for (size_t c = 0; c < t.names.size(); ++c) {
    if (t.names[c] != name) continue;
    if (auto* strings = std::get_if<std::vector<std::string>>(&t.columns[c])) {
      for (size_t r = 0; r < strings->size(); ++r) {
        const std::string& cell = (*strings)[r];
        char* end = nullptr;
        std::strtod(cell.c_str(), &end);
        if (cell.empty() || end != cell.c_str() + cell.size())
          throw Error(fmt::format("{}: line {}: column '{}' holds '{}', not a number", file, r + 2, name, cell));
      }
    }
  }
  return t.numbers(name);
}

}  // namespace

const std::vector<std::string>& sensor_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const char* finger : {"thumb", "index", "middle", "ring", "pinky"})
      for (const char* part : {"proximal", "distal"}) n.push_back(std::string(finger) + "_" + part);
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) n.push_back(fmt::format("palm_{}_{}", r, c));
    return n;
  }();
  return names;
}

std::vector<std::string> stream_columns() {
  std::vector<std::string> columns = {"time"};
  for (const char* link : GloveLayout::kLinks)
    for (const char* part : kQuaternionParts) columns.push_back(std::string(link) + "_" + part);
  for (const std::string& s : sensor_names()) columns.push_back(s + "_v");
  return columns;
}

void write_segments(const std::filesystem::path& file, const std::vector<ActionSegment>& segments) {
  Table t;
  std::vector<std::string> action;
  std::vector<double> begin, end;
  for (const ActionSegment& s : segments) {
    action.push_back(s.action);
    begin.push_back(s.t_begin);
    end.push_back(s.t_end);
  }
  t.add("action", action).add("t_begin", begin).add("t_end", end);
  io::write_csv(file, t);
}

std::vector<ActionSegment> read_segments(const std::filesystem::path& path) {
  const std::string file = path.string();
  const Table t = io::read_csv(path);
  std::vector<ActionSegment> out;
  if (t.rows() == 0) return out;
  const auto& action = t.strings("action");
  const auto& begin = numeric_column(t, "t_begin", file);
  const auto& end = numeric_column(t, "t_end", file);
  for (size_t r = 0; r < t.rows(); ++r) {
    if (human_action_index(action[r]) <= 0)
      throw Error(fmt::format("{}: line {}: '{}' is not an action of the 13-entry vocabulary", file, r + 2, action[r]));
    if (!std::isfinite(begin[r]) || !std::isfinite(end[r]) || !(end[r] > begin[r]))
      throw Error(fmt::format("{}: line {}: segment [{}, {}) is empty or not finite", file, r + 2, begin[r], end[r]));
    if (r > 0 && begin[r] < end[r - 1] - 1e-9)
      throw Error(fmt::format("{}: line {}: segment starts at {} before the previous one ends ({})", file, r + 2,
                              begin[r], end[r - 1]));
    out.push_back({action[r], begin[r], end[r]});
  }
  return out;
}

void write_glove_stream(const std::filesystem::path& directory, const GloveRecording& rec) {
  if (rec.quaternions.cols() != 4 * GloveLayout::kImus || rec.voltages.cols() != GloveLayout::kForceSensors ||
      rec.quaternions.rows() != rec.time.size() || rec.voltages.rows() != rec.time.size())
    throw Error(fmt::format("glove recording '{}': inconsistent sizes", rec.id));
  std::filesystem::create_directories(directory);
  const std::vector<std::string> columns = stream_columns();
  Table t;
  t.add("time", std::vector<double>(rec.time.data(), rec.time.data() + rec.time.size()));
  for (int c = 0; c < rec.quaternions.cols(); ++c) {
    const Eigen::VectorXd col = rec.quaternions.col(c);
    t.add(columns[static_cast<size_t>(1 + c)], std::vector<double>(col.data(), col.data() + col.size()));
  }
  for (int c = 0; c < rec.voltages.cols(); ++c) {
    const Eigen::VectorXd col = rec.voltages.col(c);
    t.add(columns[static_cast<size_t>(61 + c)], std::vector<double>(col.data(), col.data() + col.size()));
  }
  io::write_csv(directory / (rec.id + ".glove.csv"), t);
  io::write_json(directory / (rec.id + ".glove.json"),
                 {{"format", kFormat}, {"version", kVersion}, {"id", rec.id}, {"info", rec.info}});
  if (!rec.segments.empty()) write_segments(directory / (rec.id + ".segments.csv"), rec.segments);
}

GloveRecording read_glove_stream(const std::filesystem::path& path) {
  const std::string file = path.string();
  if (!std::filesystem::is_regular_file(path)) throw Error(fmt::format("{}: no such file", file));
  const Table t = io::read_csv(path);
  const std::vector<std::string> columns = stream_columns();
  for (const std::string& name : t.names)
    if (std::find(columns.begin(), columns.end(), name) == columns.end())
      throw Error(fmt::format("{}: unexpected column '{}' (the format has {} columns: time, 60 quaternion parts, 26 "
                              "voltages)",
                              file, name, columns.size()));
  if (t.names.size() != columns.size())
    throw Error(fmt::format("{}: {} columns, expected {}", file, t.names.size(), columns.size()));
  const size_t rows = t.rows();
  if (rows == 0) throw Error(fmt::format("{}: no samples", file));
  GloveRecording rec;
  rec.id = stem_of(path);
  rec.time.resize(static_cast<Eigen::Index>(rows));
  rec.quaternions.resize(static_cast<Eigen::Index>(rows), 4 * GloveLayout::kImus);
  rec.voltages.resize(static_cast<Eigen::Index>(rows), GloveLayout::kForceSensors);
  for (size_t c = 0; c < columns.size(); ++c) {
    const auto& values = numeric_column(t, columns[c], file);
    for (size_t r = 0; r < rows; ++r) {
      const double v = values[r];
      if (!std::isfinite(v))
        throw Error(fmt::format("{}: line {}: column '{}' is {}", file, r + 2, columns[c], v));
      const auto row = static_cast<Eigen::Index>(r);
      if (c == 0) rec.time(row) = v;
      else if (c <= 60) rec.quaternions(row, static_cast<Eigen::Index>(c - 1)) = v;
      else rec.voltages(row, static_cast<Eigen::Index>(c - 61)) = v;
    }
  }
  for (Eigen::Index r = 1; r < rec.time.size(); ++r)
    if (!(rec.time(r) > rec.time(r - 1)))
      throw Error(fmt::format("{}: line {}: time {} does not follow {} (timestamps must increase)", file, r + 2,
                              rec.time(r), rec.time(r - 1)));
  for (Eigen::Index r = 0; r < rec.time.size(); ++r)
    for (int i = 0; i < GloveLayout::kImus; ++i)
      if (rec.quaternions.row(r).segment<4>(4 * i).norm() < 0.5)
        throw Error(fmt::format("{}: line {}: IMU '{}' quaternion is not a unit quaternion (norm {})", file, r + 2,
                                GloveLayout::kLinks[static_cast<size_t>(i)], rec.quaternions.row(r).segment<4>(4 * i).norm()));

  const std::filesystem::path dir = path.parent_path();
  const std::filesystem::path meta = dir / (rec.id + ".glove.json");
  if (std::filesystem::exists(meta)) {
    const nlohmann::json j = io::read_json(meta);
    if (j.value("format", "") != kFormat || j.value("version", 0) != kVersion)
      throw Error(fmt::format("{}: not a {} version {} header", meta.string(), kFormat, kVersion));
    if (j.contains("info")) rec.info = j["info"];
  }
  const std::filesystem::path segments = dir / (rec.id + ".segments.csv");
  if (std::filesystem::exists(segments)) rec.segments = read_segments(segments);
  return rec;
}

std::vector<std::filesystem::path> list_glove_streams(const std::filesystem::path& p) {
  if (std::filesystem::is_regular_file(p)) return {p};
  if (!std::filesystem::is_directory(p)) throw Error(fmt::format("{}: no such file or directory", p.string()));
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(p)) {
    const std::string n = e.path().filename().string();
    if (e.is_regular_file() && n.size() > 10 && n.compare(n.size() - 10, 10, ".glove.csv") == 0) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw Error(fmt::format("{}: no *.glove.csv recordings", p.string()));
  return files;
}

}  // namespace pipeline::glove
