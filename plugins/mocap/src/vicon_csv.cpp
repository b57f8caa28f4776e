#include "vicon_csv.h"

#include <pipe/error.h>
#include <pipe/io.h>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

namespace pipeline::mocap {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  for (char c : line) {
    if (c == ',') {
      cells.push_back(cell);
      cell.clear();
    } else if (c != '\r' && c != '"') {
      cell += c;
    }
  }
  cells.push_back(cell);
  return cells;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

bool parse_double(const std::string& s, double& v) {
  const std::string t = trim(s);
  if (t.empty()) return false;
  auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

struct Block {
  std::string name;
  size_t first = 0;        // column of its first rotation cell
  int rotation_columns = 3;  // 3: helical vector; 4: quaternion x y z w
  double angle_scale = 1;  // to radians
  double length_scale = 1; // to metres
};

bool name_matches(const std::string& written, const std::string& wanted) {
  if (written == wanted) return true;
  const auto colon = written.find(':');
  return colon != std::string::npos && (written.substr(0, colon) == wanted || written.substr(colon + 1) == wanted);
}

}  // namespace

MocapRecording read_vicon_csv(const std::filesystem::path& path, const std::vector<std::string>& wanted) {
  const std::string file = path.string();
  if (!std::filesystem::is_regular_file(path)) throw Error(fmt::format("{}: no such file", file));
  std::istringstream in(io::read_file(path));
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  if (lines.size() < 5) throw Error(fmt::format("{}: {} lines, a Vicon export has at least 5 header lines", file, lines.size()));
  const std::string kind = trim(split(lines[0])[0]);
  if (kind != "Objects" && kind != "Segments")
    throw Error(fmt::format("{}:1: expected 'Objects' or 'Segments', found '{}'", file, kind));
  double rate = 0;
  if (!parse_double(split(lines[1])[0], rate) || !(rate > 0))
    throw Error(fmt::format("{}:2: expected the capture rate in Hz, found '{}'", file, lines[1]));

  const std::vector<std::string> names = split(lines[2]), columns = split(lines[3]), units = split(lines[4]);
  if (columns.size() < 2 || trim(columns[0]) != "Frame" || trim(columns[1]) != "Sub Frame")
    throw Error(fmt::format("{}:4: expected 'Frame,Sub Frame,...'", file));
  // Each body's block starts at the column under its name.
  std::vector<Block> blocks;
  for (size_t c = 2; c < names.size(); ++c) {
    const std::string name = trim(names[c]);
    if (name.empty()) continue;
    Block b;
    b.name = name;
    b.first = c;
    const bool quaternion = c + 3 < columns.size() && trim(columns[c + 3]) == "RW";
    b.rotation_columns = quaternion ? 4 : 3;
    const size_t width = static_cast<size_t>(b.rotation_columns) + 3;
    if (c + width > columns.size())
      throw Error(fmt::format("{}:4: body '{}' needs {} columns from column {}, the header has {}", file, name, width,
                              c + 1, columns.size()));
    const char* expected[] = {"RX", "RY", "RZ", "RW"};
    for (int k = 0; k < b.rotation_columns; ++k)
      if (trim(columns[c + static_cast<size_t>(k)]) != expected[k])
        throw Error(fmt::format("{}:4: column {} of body '{}' is '{}', expected {} (only helical or quaternion "
                                "rotations are accepted)",
                                file, c + static_cast<size_t>(k) + 1, name, trim(columns[c + static_cast<size_t>(k)]), expected[k]));
    for (int k = 0; k < 3; ++k) {
      const size_t col = c + static_cast<size_t>(b.rotation_columns + k);
      if (trim(columns[col]) != std::string("T") + "XYZ"[k])
        throw Error(fmt::format("{}:4: column {} of body '{}' is '{}', expected T{}", file, col + 1, name,
                                trim(columns[col]), "XYZ"[k]));
    }
    auto unit_at = [&](size_t col) { return col < units.size() ? trim(units[col]) : std::string(); };
    if (!quaternion) {
      const std::string u = unit_at(c);
      if (u == "deg") b.angle_scale = kPi / 180;
      else if (u == "rad") b.angle_scale = 1;
      else throw Error(fmt::format("{}:5: rotation unit of body '{}' is '{}', expected deg or rad", file, name, u));
    }
    const std::string lu = unit_at(c + static_cast<size_t>(b.rotation_columns));
    if (lu == "mm") b.length_scale = 1e-3;
    else if (lu == "m") b.length_scale = 1;
    else throw Error(fmt::format("{}:5: translation unit of body '{}' is '{}', expected mm or m", file, name, lu));
    blocks.push_back(b);
  }
  std::vector<Block> chosen;
  if (wanted.empty()) {
    chosen = blocks;
  } else {
    for (const std::string& w : wanted) {
      auto it = std::find_if(blocks.begin(), blocks.end(), [&](const Block& b) { return name_matches(b.name, w); });
      if (it == blocks.end()) {
        std::string known;
        for (const Block& b : blocks) known += (known.empty() ? "" : ", ") + b.name;
        throw Error(fmt::format("{}:3: no rigid body '{}' (the file has: {})", file, w, known));
      }
      Block b = *it;
      b.name = w;
      chosen.push_back(b);
    }
  }
  if (chosen.empty()) throw Error(fmt::format("{}:3: no rigid bodies named", file));

  double start_time = 0;
  std::filesystem::path meta = path;
  meta.replace_extension(".json");
  if (std::filesystem::exists(meta)) {
    const nlohmann::json j = io::read_json(meta);
    if (j.contains("start_time")) start_time = j["start_time"].get<double>();
  }

  std::vector<double> times;
  std::vector<std::vector<Eigen::Vector3d>> positions(chosen.size());
  std::vector<std::vector<Eigen::Quaterniond>> orientations(chosen.size());
  std::vector<std::vector<bool>> valid(chosen.size());
  double first_frame = 0;
  for (size_t li = 5; li < lines.size(); ++li) {
    const size_t line_no = li + 1;
    if (trim(lines[li]).empty()) continue;
    const std::vector<std::string> cells = split(lines[li]);
    if (cells.size() != columns.size())
      throw Error(fmt::format("{}:{}: {} cells, the header has {} columns", file, line_no, cells.size(), columns.size()));
    double frame = 0, sub = 0;
    if (!parse_double(cells[0], frame) || !parse_double(cells[1], sub) || !std::isfinite(frame) || !std::isfinite(sub))
      throw Error(fmt::format("{}:{}: Frame and Sub Frame must be numbers", file, line_no));
    if (sub != 0)
      throw Error(fmt::format("{}:{}: Sub Frame {}: rigid bodies are captured once a frame (sub frames are for analog "
                              "devices)",
                              file, line_no, sub));
    if (times.empty()) first_frame = frame;
    const double t = start_time + (frame - first_frame) / rate;
    if (!times.empty() && !(t > times.back()))
      throw Error(fmt::format("{}:{}: frame {} does not follow the previous row (time goes backwards)", file, line_no,
                              frame));
    times.push_back(t);
    for (size_t bi = 0; bi < chosen.size(); ++bi) {
      const Block& b = chosen[bi];
      const size_t width = static_cast<size_t>(b.rotation_columns) + 3;
      double v[7] = {};
      size_t empty = 0;
      for (size_t k = 0; k < width; ++k) {
        const std::string& cell = cells[b.first + k];
        if (trim(cell).empty()) {
          ++empty;
          continue;
        }
        if (!parse_double(cell, v[k]) || !std::isfinite(v[k]))
          throw Error(fmt::format("{}:{}: column {} ({} of body '{}') holds '{}', not a finite number", file, line_no,
                                  b.first + k + 1, trim(columns[b.first + k]), b.name, cell));
      }
      if (empty == width) {  // occluded
        positions[bi].emplace_back(Eigen::Vector3d::Zero());
        orientations[bi].emplace_back(Eigen::Quaterniond::Identity());
        valid[bi].push_back(false);
        continue;
      }
      if (empty != 0)
        throw Error(fmt::format("{}:{}: body '{}' has {} empty cells of {}: a row is either complete or occluded", file,
                                line_no, b.name, empty, width));
      Eigen::Quaterniond q;
      if (b.rotation_columns == 4) {
        q = Eigen::Quaterniond(v[3], v[0], v[1], v[2]);
        if (std::abs(q.norm() - 1) > 1e-3)
          throw Error(fmt::format("{}:{}: body '{}' quaternion has norm {}", file, line_no, b.name, q.norm()));
        q.normalize();
      } else {
        const Eigen::Vector3d r = Eigen::Vector3d(v[0], v[1], v[2]) * b.angle_scale;
        const double angle = r.norm();
        q = angle < 1e-15 ? Eigen::Quaterniond::Identity() : Eigen::Quaterniond(Eigen::AngleAxisd(angle, r / angle));
      }
      const size_t tr = static_cast<size_t>(b.rotation_columns);
      positions[bi].emplace_back(Eigen::Vector3d(v[tr], v[tr + 1], v[tr + 2]) * b.length_scale);
      orientations[bi].push_back(q);
      valid[bi].push_back(true);
    }
  }
  if (times.empty()) throw Error(fmt::format("{}: no frames", file));

  MocapRecording rec;
  std::string id = path.filename().string();
  const std::string suffix = ".vicon.csv";
  rec.id = id.size() > suffix.size() && id.compare(id.size() - suffix.size(), suffix.size(), suffix) == 0
               ? id.substr(0, id.size() - suffix.size())
               : path.stem().string();
  rec.time = Eigen::Map<const Eigen::VectorXd>(times.data(), static_cast<Eigen::Index>(times.size()));
  const auto n = static_cast<Eigen::Index>(times.size());
  for (size_t bi = 0; bi < chosen.size(); ++bi) {
    RigidBodyTrack track;
    track.name = chosen[bi].name;
    track.position.resize(n, 3);
    track.orientation.resize(n, 4);
    for (Eigen::Index f = 0; f < n; ++f) {
      track.position.row(f) = positions[bi][static_cast<size_t>(f)].transpose();
      const Eigen::Quaterniond& q = orientations[bi][static_cast<size_t>(f)];
      track.orientation.row(f) << q.w(), q.x(), q.y(), q.z();
    }
    track.valid = valid[bi];
    rec.bodies.push_back(std::move(track));
  }
  return rec;
}

std::vector<std::filesystem::path> list_vicon_files(const std::filesystem::path& p) {
  if (std::filesystem::is_regular_file(p)) return {p};
  if (!std::filesystem::is_directory(p)) throw Error(fmt::format("{}: no such file or directory", p.string()));
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(p)) {
    const std::string n = e.path().filename().string();
    if (e.is_regular_file() && n.size() > 10 && n.compare(n.size() - 10, 10, ".vicon.csv") == 0) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw Error(fmt::format("{}: no *.vicon.csv recordings", p.string()));
  return files;
}

}  // namespace pipeline::mocap
