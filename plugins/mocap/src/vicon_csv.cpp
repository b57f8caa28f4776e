#include "vicon_csv.h"

#include "marker_fit.h"
#include "vicon_sections.h"

#include <pipe/error.h>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <optional>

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

// The frames' times, set by the first body read and checked by the others.
struct FrameClock {
  std::vector<double> times;
  bool set = false;
};

// Row f's cells, checked against the header, its time set or checked; `body` names the errors.
const std::vector<std::string>& frame_row(const std::string& file, const ViconSection& s, size_t f,
                                          const std::string& body, FrameClock& clock) {
  const ViconRow& row = s.rows[f];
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
  if (!clock.set) {
    if (f > 0 && !(t > clock.times.back()))
      throw Error(fmt::format("{}:{}: frame {} does not follow the previous row (time goes backwards)", file, row.line, frame));
    clock.times.push_back(t);
  } else if (f >= clock.times.size() || std::abs(clock.times[f] - t) > 1e-9) {
    throw Error(fmt::format("{}:{}: body '{}' of section '{}' is not captured at the frames of the other bodies "
                            "(frame {} at {} Hz)", file, row.line, body, s.name, frame, s.rate));
  }
  return cells;
}

void close_clock(const std::string& file, const ViconSection& s, FrameClock& clock) {
  if (clock.set && clock.times.size() != s.rows.size())
    throw Error(fmt::format("{}:{}: section '{}' has {} frames, the other bodies' {}", file, s.line, s.name,
                            s.rows.size(), clock.times.size()));
  clock.set = true;
}

// Cells [first, first + width) of a row as numbers into v; returns how many were empty.
size_t read_cells(const std::string& file, const ViconSection& s, size_t f, size_t first, size_t width,
                  const std::string& body, double* v) {
  size_t empty = 0;
  for (size_t k = 0; k < width; ++k) {
    const std::string& cell = s.rows[f].cells[first + k];
    if (cell.empty()) {
      ++empty;
      continue;
    }
    if (!parse_double(cell, v[k]) || !std::isfinite(v[k]))
      throw Error(fmt::format("{}:{}: column {} ({} of body '{}') holds '{}', not a finite number", file, s.rows[f].line,
                              first + k + 1, s.columns[first + k], body, cell));
  }
  if (empty != 0 && empty != width)
    throw Error(fmt::format("{}:{}: body '{}' has {} empty cells of {}: a row is either complete or occluded", file,
                            s.rows[f].line, body, empty, width));
  return empty;
}

RigidBodyTrack empty_track(const std::string& name, size_t frames) {
  const auto n = static_cast<Eigen::Index>(frames);
  RigidBodyTrack track;
  track.name = name;
  track.position.setZero(n, 3);
  track.orientation.resize(n, 4);
  track.orientation.rowwise() = Eigen::RowVector4d(1, 0, 0, 0);
  track.valid.assign(frames, false);
  return track;
}

RigidBodyTrack read_track(const std::string& file, const PoseBlock& b, FrameClock& clock) {
  const ViconSection& s = *b.section;
  const size_t width = static_cast<size_t>(b.rotation_columns) + 3;
  RigidBodyTrack track = empty_track(b.name, s.rows.size());
  for (size_t f = 0; f < s.rows.size(); ++f) {
    frame_row(file, s, f, b.name, clock);
    double v[7] = {};
    if (read_cells(file, s, f, b.first, width, b.name, v) == width) continue;  // not reconstructed: occluded
    const Eigen::Quaterniond q = rotation(b, v, file, s.rows[f].line);
    const size_t tr = static_cast<size_t>(b.rotation_columns);
    const auto i = static_cast<Eigen::Index>(f);
    track.position.row(i) = Eigen::RowVector3d(v[tr], v[tr + 1], v[tr + 2]) * b.length_scale;
    track.orientation.row(i) << q.w(), q.x(), q.y(), q.z();
    track.valid[f] = true;
  }
  close_clock(file, s, clock);
  return track;
}

// A body known only by its markers, "Subject:Marker" blocks of X Y Z of one subject.
struct MarkerBody {
  std::string name;
  const ViconSection* section = nullptr;
  std::vector<const ViconBlock*> markers;
  std::vector<double> length_scale;  // per marker, to metres
};

std::optional<MarkerBody> marker_body(const std::string& file, const ViconSection& s, const std::string& wanted) {
  MarkerBody m;
  m.name = wanted;
  m.section = &s;
  for (const ViconBlock& b : s.blocks) {
    const auto colon = b.name.find(':');
    if (colon == std::string::npos || b.name.substr(0, colon) != wanted || b.width < 3) continue;
    if (s.columns[b.first] != "X" || s.columns[b.first + 1] != "Y" || s.columns[b.first + 2] != "Z") continue;
    const std::string& u = s.units[b.first];
    if (u != "mm" && u != "m")
      throw Error(fmt::format("{}:{}: unit of marker '{}' is '{}', expected mm or m", file, s.line + 4, b.name, u));
    m.markers.push_back(&b);
    m.length_scale.push_back(u == "mm" ? 1e-3 : 1.0);
  }
  if (m.markers.empty()) return std::nullopt;
  return m;
}

// The body's pose from its markers: the rigid motion of the visible markers from the first frame
// that sees them all, the body's origin at their centroid there and its axes the world's there.
RigidBodyTrack read_marker_track(const std::string& file, const MarkerBody& m, FrameClock& clock) {
  // 1 mm: markers on one body are centimetres apart; below it three are as good as on a line.
  constexpr double kMinSpread = 1e-3;
  const ViconSection& s = *m.section;
  const size_t n = m.markers.size(), frames = s.rows.size();
  std::vector<Eigen::Matrix3Xd> at(frames, Eigen::Matrix3Xd::Zero(3, static_cast<Eigen::Index>(n)));
  std::vector<std::vector<bool>> seen(frames, std::vector<bool>(n, false));
  size_t reference = frames;
  for (size_t f = 0; f < frames; ++f) {
    frame_row(file, s, f, m.name, clock);
    for (size_t k = 0; k < n; ++k) {
      double v[3] = {};
      if (read_cells(file, s, f, m.markers[k]->first, 3, m.markers[k]->name, v) == 3) continue;
      at[f].col(static_cast<Eigen::Index>(k)) = Eigen::Vector3d(v[0], v[1], v[2]) * m.length_scale[k];
      seen[f][k] = true;
    }
    if (reference == frames && std::all_of(seen[f].begin(), seen[f].end(), [](bool b) { return b; })) reference = f;
  }
  close_clock(file, s, clock);
  if (reference == frames)
    throw Error(fmt::format("{}:{}: no frame of section '{}' sees all {} markers of '{}', so the body has no reference "
                            "configuration", file, s.line, s.name, n, m.name));
  const Eigen::Vector3d origin = at[reference].rowwise().mean();
  RigidBodyTrack track = empty_track(m.name, frames);
  for (size_t f = 0; f < frames; ++f) {
    std::vector<Eigen::Index> visible;
    for (size_t k = 0; k < n; ++k)
      if (seen[f][k]) visible.push_back(static_cast<Eigen::Index>(k));
    const auto motion = fit_rigid_motion(at[reference](Eigen::all, visible), at[f](Eigen::all, visible), kMinSpread);
    if (!motion) continue;
    const Eigen::Quaterniond q(motion->linear());
    const auto i = static_cast<Eigen::Index>(f);
    track.position.row(i) = (*motion * origin).transpose();
    track.orientation.row(i) << q.w(), q.x(), q.y(), q.z();
    track.valid[f] = true;
  }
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
  std::vector<MarkerBody> from_markers;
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
    if (block) {
      PoseBlock b = pose_block(file, *in, *block);
      b.name = w;
      chosen.push_back(b);
      continue;
    }
    std::optional<MarkerBody> markers;
    for (const ViconSection* s : sections)
      if (!markers) markers = marker_body(file, *s, w);
    if (!markers)
      throw Error(fmt::format("{}:{}: no rigid body '{}' in section {} (its bodies: {}; nor markers '{}:*'){}", file,
                              sections[0]->line + 2, w, list(section_names), list(known), w, found_elsewhere(all, w)));
    from_markers.push_back(std::move(*markers));
  }

  MocapRecording rec;
  FrameClock clock;
  for (const PoseBlock& b : chosen) rec.bodies.push_back(read_track(file, b, clock));
  for (const MarkerBody& m : from_markers) rec.bodies.push_back(read_marker_track(file, m, clock));
  // The bodies in the order asked for.
  if (!wanted.empty())
    for (size_t i = 0; i < wanted.size(); ++i) {
      auto it = std::find_if(rec.bodies.begin() + static_cast<long>(i), rec.bodies.end(),
                             [&](const RigidBodyTrack& t) { return t.name == wanted[i]; });
      std::iter_swap(rec.bodies.begin() + static_cast<long>(i), it);
    }
  const std::vector<double>& times = clock.times;
  if (times.empty()) throw Error(fmt::format("{}: the bodies' section has no frames", file));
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
