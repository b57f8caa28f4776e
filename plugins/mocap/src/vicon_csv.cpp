#include "vicon_csv.h"

#include "vicon_sections.h"

#include <pipe/error.h>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>

namespace pipeline::mocap {
namespace {

constexpr double kPi = 3.14159265358979323846;

bool parse_double(const std::string& t, double& v) {
  if (t.empty()) return false;
  auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

struct PoseBlock {
  std::string name;                  // the name asked for (or as written when all are read)
  const ViconSection* section = nullptr;
  size_t first = 0;                  // column of its first rotation cell
  int rotation_columns = 3;          // 3: helical vector; 4: quaternion x y z w
  double angle_scale = 1;            // to radians
  double length_scale = 1;           // to metres
};

bool is_pose_block(const ViconSection& s, const ViconBlock& b) {
  return b.width >= 6 && s.columns[b.first] == "RX" && s.columns[b.first + 1] == "RY" && s.columns[b.first + 2] == "RZ";
}

// The block's rotation form and units, checked column by column.
PoseBlock pose_block(const std::string& file, const ViconSection& s, const ViconBlock& block) {
  PoseBlock b;
  b.name = block.name;
  b.section = &s;
  b.first = block.first;
  const size_t c = block.first;
  const bool quaternion = block.width >= 7 && s.columns[c + 3] == "RW";
  b.rotation_columns = quaternion ? 4 : 3;
  const size_t columns_line = s.line + 3, units_line = s.line + 4;
  for (int k = 0; k < 3; ++k) {
    const size_t col = c + static_cast<size_t>(b.rotation_columns + k);
    const std::string expected = std::string("T") + "XYZ"[k];
    if (col >= c + block.width || s.columns[col] != expected)
      throw Error(fmt::format("{}:{}: column {} of body '{}' is '{}', expected {} (a pose block is RX,RY,RZ[,RW],TX,TY,TZ)",
                              file, columns_line, col + 1, block.name, col < s.columns.size() ? s.columns[col] : "",
                              expected));
  }
  if (!quaternion) {
    const std::string& u = s.units[c];
    if (u == "deg") b.angle_scale = kPi / 180;
    else if (u == "rad") b.angle_scale = 1;
    else throw Error(fmt::format("{}:{}: rotation unit of body '{}' is '{}', expected deg or rad", file, units_line, block.name, u));
  }
  const std::string& lu = s.units[c + static_cast<size_t>(b.rotation_columns)];
  if (lu == "mm") b.length_scale = 1e-3;
  else if (lu == "m") b.length_scale = 1;
  else throw Error(fmt::format("{}:{}: translation unit of body '{}' is '{}', expected mm or m", file, units_line, block.name, lu));
  return b;
}

std::string list(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "none" : out;
}

// Where else a name is in the file, for the error when it is not a pose block of the sections asked for.
std::string found_elsewhere(const std::vector<ViconSection>& all, const std::string& wanted) {
  for (const ViconSection& s : all)
    for (const ViconBlock& b : s.blocks)
      if (vicon_name_matches(b.name, wanted)) {
        std::string cols;
        for (size_t k = 0; k < b.width; ++k) cols += (k ? "," : "") + s.columns[b.first + k];
        return fmt::format("; '{}' is in section '{}' (line {}) with columns {}{}", b.name, s.name, s.line, cols,
                           is_pose_block(s, b) ? "" : ", not a pose");
      }
  return "";
}

Eigen::Quaterniond rotation(const PoseBlock& b, const double* v, const std::string& file, size_t line) {
  if (b.rotation_columns == 4) {
    Eigen::Quaterniond q(v[3], v[0], v[1], v[2]);
    if (std::abs(q.norm() - 1) > 1e-3)
      throw Error(fmt::format("{}:{}: body '{}' quaternion has norm {}", file, line, b.name, q.norm()));
    return q.normalized();
  }
  const Eigen::Vector3d r = Eigen::Vector3d(v[0], v[1], v[2]) * b.angle_scale;
  const double angle = r.norm();
  return angle < 1e-15 ? Eigen::Quaterniond::Identity() : Eigen::Quaterniond(Eigen::AngleAxisd(angle, r / angle));
}

// One body's track from its section's rows; `times` are checked (or set, by the first body).
RigidBodyTrack read_track(const std::string& file, const PoseBlock& b, std::vector<double>& times, bool set_times) {
  const ViconSection& s = *b.section;
  const size_t width = static_cast<size_t>(b.rotation_columns) + 3;
  const auto n = static_cast<Eigen::Index>(s.rows.size());
  RigidBodyTrack track;
  track.name = b.name;
  track.position.setZero(n, 3);
  track.orientation.resize(n, 4);
  track.valid.assign(s.rows.size(), false);
  for (Eigen::Index f = 0; f < n; ++f) {
    const ViconRow& row = s.rows[static_cast<size_t>(f)];
    const std::vector<std::string>& cells = row.cells;
    if (cells.size() != s.columns.size())
      throw Error(fmt::format("{}:{}: {} cells, section '{}' has {} columns", file, row.line, cells.size(), s.name, s.columns.size()));
    double frame = 0, sub = 0;
    if (!parse_double(cells[0], frame) || !parse_double(cells[1], sub) || !std::isfinite(frame) || !std::isfinite(sub))
      throw Error(fmt::format("{}:{}: Frame and Sub Frame must be numbers", file, row.line));
    if (sub != 0)
      throw Error(fmt::format("{}:{}: Sub Frame {}: rigid bodies are captured once a frame (sub frames are for analog "
                              "devices)", file, row.line, sub));
    const double t = (frame - 1) / s.rate;
    const auto fi = static_cast<size_t>(f);
    if (set_times) {
      if (fi > 0 && !(t > times.back()))
        throw Error(fmt::format("{}:{}: frame {} does not follow the previous row (time goes backwards)", file, row.line, frame));
      times.push_back(t);
    } else if (fi >= times.size() || std::abs(times[fi] - t) > 1e-9) {
      throw Error(fmt::format("{}:{}: body '{}' of section '{}' is not captured at the frames of the other bodies "
                              "(frame {} at {} Hz)", file, row.line, b.name, s.name, frame, s.rate));
    }
    double v[7] = {};
    size_t empty = 0;
    for (size_t k = 0; k < width; ++k) {
      const std::string& cell = cells[b.first + k];
      if (cell.empty()) {
        ++empty;
        continue;
      }
      if (!parse_double(cell, v[k]) || !std::isfinite(v[k]))
        throw Error(fmt::format("{}:{}: column {} ({} of body '{}') holds '{}', not a finite number", file, row.line,
                                b.first + k + 1, s.columns[b.first + k], b.name, cell));
    }
    if (empty == width) {  // not reconstructed: occluded
      track.orientation.row(f) << 1, 0, 0, 0;
      continue;
    }
    if (empty != 0)
      throw Error(fmt::format("{}:{}: body '{}' has {} empty cells of {}: a row is either complete or occluded", file,
                              row.line, b.name, empty, width));
    const Eigen::Quaterniond q = rotation(b, v, file, row.line);
    const size_t tr = static_cast<size_t>(b.rotation_columns);
    track.position.row(f) = Eigen::RowVector3d(v[tr], v[tr + 1], v[tr + 2]) * b.length_scale;
    track.orientation.row(f) << q.w(), q.x(), q.y(), q.z();
    track.valid[fi] = true;
  }
  if (!set_times && times.size() != s.rows.size())
    throw Error(fmt::format("{}:{}: section '{}' has {} frames, the other bodies' {}", file, s.line, s.name,
                            s.rows.size(), times.size()));
  return track;
}

}  // namespace

MocapRecording read_vicon_csv(const std::filesystem::path& path, const std::vector<std::string>& wanted,
                              const std::vector<std::string>& section_names) {
  const std::string file = path.string();
  const std::vector<ViconSection> all = read_vicon_sections(path);
  std::vector<const ViconSection*> sections;
  std::vector<std::string> present;
  for (const ViconSection& s : all) {
    present.push_back(s.name);
    if (std::find(section_names.begin(), section_names.end(), s.name) != section_names.end()) sections.push_back(&s);
  }
  if (sections.empty())
    throw Error(fmt::format("{}: no section {} (the file has: {})", file, list(section_names), list(present)));

  std::vector<PoseBlock> chosen;
  if (wanted.empty()) {
    for (const ViconSection* s : sections)
      for (const ViconBlock& b : s->blocks)
        if (is_pose_block(*s, b)) chosen.push_back(pose_block(file, *s, b));
    if (chosen.empty()) throw Error(fmt::format("{}: no rigid-body pose blocks in section {}", file, list(section_names)));
  }
  for (const std::string& w : wanted) {
    const ViconSection* in = nullptr;
    const ViconBlock* block = nullptr;
    std::vector<std::string> known;
    for (const ViconSection* s : sections)
      for (const ViconBlock& b : s->blocks) {
        if (!is_pose_block(*s, b)) continue;
        known.push_back(b.name);
        if (!block && vicon_name_matches(b.name, w)) in = s, block = &b;
      }
    if (!block)
      throw Error(fmt::format("{}:{}: no rigid body '{}' in section {} (its bodies: {}){}", file, sections[0]->line + 2, w,
                              list(section_names), list(known), found_elsewhere(all, w)));
    PoseBlock b = pose_block(file, *in, *block);
    b.name = w;
    chosen.push_back(b);
  }

  MocapRecording rec;
  std::vector<double> times;
  for (size_t i = 0; i < chosen.size(); ++i) rec.bodies.push_back(read_track(file, chosen[i], times, i == 0));
  if (times.empty()) throw Error(fmt::format("{}:{}: section '{}' has no frames", file, chosen[0].section->line, chosen[0].section->name));
  std::string id = path.filename().string();
  const std::string suffix = ".vicon.csv";
  rec.id = id.size() > suffix.size() && id.compare(id.size() - suffix.size(), suffix.size(), suffix) == 0
               ? id.substr(0, id.size() - suffix.size())
               : path.stem().string();
  rec.time = Eigen::Map<const Eigen::VectorXd>(times.data(), static_cast<Eigen::Index>(times.size()));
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
