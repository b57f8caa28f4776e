#include <pipe/error.h>
#include <pipe/io.h>
#include <pipe/vocab/glove.h>

#include <fmt/format.h>

namespace pipeline {
inline namespace v0 {

GloveStreams::~GloveStreams() = default;
HandForces::~HandForces() = default;
HandPoses::~HandPoses() = default;

const char* to_string(ForceUnit unit) { return unit == ForceUnit::firmware ? "firmware" : "V"; }

ForceUnit parse_force_unit(const std::string& text, const std::string& where) {
  if (text == "V") return ForceUnit::volts;
  if (text == "firmware") return ForceUnit::firmware;
  throw Error(fmt::format("{}: force unit '{}' is neither 'V' (volts) nor 'firmware' (the firmware law's output)", where,
                          text));
}

namespace vocab_io {

nlohmann::json write_glove_recording(const std::filesystem::path& dir, const std::string& prefix, const GloveRecording& r) {
  io::write_npy_vector(dir / (prefix + "_time.npy"), r.time);
  io::write_npy(dir / (prefix + "_quaternions.npy"), r.quaternions);
  io::write_npy(dir / (prefix + "_voltages.npy"), r.voltages);
  nlohmann::json segments = nlohmann::json::array();
  for (const ActionSegment& s : r.segments) segments.push_back({s.action, s.t_begin, s.t_end});
  return {{"id", r.id}, {"prefix", prefix}, {"info", r.info}, {"force_unit", to_string(r.force_unit)}, {"segments", segments}};
}

GloveRecording read_glove_recording(const std::filesystem::path& dir, const nlohmann::json& e) {
  GloveRecording r;
  const std::string prefix = e.at("prefix").get<std::string>();
  r.id = e.at("id").get<std::string>();
  r.info = e.value("info", nlohmann::json::object());
  r.time = io::read_npy(dir / (prefix + "_time.npy")).col(0);
  r.quaternions = io::read_npy(dir / (prefix + "_quaternions.npy"));
  r.voltages = io::read_npy(dir / (prefix + "_voltages.npy"));
  // Saved before recordings carried their unit: every source then logged volts.
  r.force_unit = parse_force_unit(e.value("force_unit", "V"), fmt::format("{}: recording '{}'", dir.string(), r.id));
  for (const auto& s : e.value("segments", nlohmann::json::array()))
    r.segments.push_back({s.at(0).get<std::string>(), s.at(1).get<double>(), s.at(2).get<double>()});
  if (r.quaternions.rows() != r.time.size() || r.voltages.rows() != r.time.size())
    throw Error(fmt::format("{}: recording '{}' has inconsistent array sizes", dir.string(), r.id));
  return r;
}

}  // namespace vocab_io

namespace {

nlohmann::json read_index(const std::filesystem::path& dir, const char* type) {
  const nlohmann::json j = io::read_json(dir / "index.json");
  if (j.value("type", "") != type) throw Error(fmt::format("{}: not a {} directory", dir.string(), type));
  return j;
}

void write_streams(const Value& v, const std::filesystem::path& dir) {
  const auto& s = dynamic_cast<const GloveStreams&>(v);
  std::filesystem::create_directories(dir);
  nlohmann::json list = nlohmann::json::array();
  for (size_t i = 0; i < s.recordings.size(); ++i)
    list.push_back(vocab_io::write_glove_recording(dir, fmt::format("{:04d}", i), s.recordings[i]));
  io::write_json(dir / "index.json", {{"type", "GloveStreams"}, {"recordings", list}});
}

ValuePtr read_streams(const std::filesystem::path& dir, int) {
  auto out = std::make_shared<GloveStreams>();
  // The index must outlive the loop: a range-for keeps only .at()'s reference, not the json.
  const nlohmann::json index = read_index(dir, "GloveStreams");
  for (const auto& e : index.at("recordings"))
    out->recordings.push_back(vocab_io::read_glove_recording(dir, e));
  return out;
}

void write_forces(const Value& v, const std::filesystem::path& dir) {
  const auto& f = dynamic_cast<const HandForces&>(v);
  std::filesystem::create_directories(dir);
  nlohmann::json list = nlohmann::json::array();
  for (size_t i = 0; i < f.recordings.size(); ++i) {
    const std::string prefix = fmt::format("{:04d}", i);
    io::write_npy_vector(dir / (prefix + "_time.npy"), f.recordings[i].time);
    io::write_npy(dir / (prefix + "_force.npy"), f.recordings[i].force);
    list.push_back({{"id", f.recordings[i].id}, {"prefix", prefix}});
  }
  io::write_json(dir / "index.json", {{"type", "HandForces"}, {"law", f.law}, {"recordings", list}});
}

ValuePtr read_forces(const std::filesystem::path& dir, int) {
  const nlohmann::json j = read_index(dir, "HandForces");
  auto out = std::make_shared<HandForces>();
  out->law = j.value("law", "");
  for (const auto& e : j.at("recordings")) {
    const std::string prefix = e.at("prefix").get<std::string>();
    out->recordings.push_back({e.at("id").get<std::string>(), io::read_npy(dir / (prefix + "_time.npy")).col(0),
                               io::read_npy(dir / (prefix + "_force.npy"))});
  }
  return out;
}

void write_poses(const Value& v, const std::filesystem::path& dir) {
  const auto& p = dynamic_cast<const HandPoses&>(v);
  std::filesystem::create_directories(dir);
  nlohmann::json list = nlohmann::json::array();
  for (size_t i = 0; i < p.recordings.size(); ++i) {
    const HandPoseSeries& s = p.recordings[i];
    const std::string prefix = fmt::format("{:04d}", i);
    io::write_npy_vector(dir / (prefix + "_time.npy"), s.time);
    io::write_npy(dir / (prefix + "_joint_angles.npy"), s.joint_angles);
    io::write_npy(dir / (prefix + "_link_poses.npy"), s.link_poses);
    io::write_npy(dir / (prefix + "_sensor_positions.npy"), s.sensor_positions);
    io::write_npy(dir / (prefix + "_sensor_normals.npy"), s.sensor_normals);
    list.push_back({{"id", s.id}, {"prefix", prefix}});
  }
  io::write_json(dir / "index.json", {{"type", "HandPoses"}, {"recordings", list}});
}

ValuePtr read_poses(const std::filesystem::path& dir, int) {
  auto out = std::make_shared<HandPoses>();
  const nlohmann::json index = read_index(dir, "HandPoses");
  for (const auto& e : index.at("recordings")) {
    const std::string prefix = e.at("prefix").get<std::string>();
    HandPoseSeries s;
    s.id = e.at("id").get<std::string>();
    s.time = io::read_npy(dir / (prefix + "_time.npy")).col(0);
    s.joint_angles = io::read_npy(dir / (prefix + "_joint_angles.npy"));
    s.link_poses = io::read_npy(dir / (prefix + "_link_poses.npy"));
    s.sensor_positions = io::read_npy(dir / (prefix + "_sensor_positions.npy"));
    s.sensor_normals = io::read_npy(dir / (prefix + "_sensor_normals.npy"));
    out->recordings.push_back(std::move(s));
  }
  return out;
}

void register_glove_types(Registry& r) {
  // Version 2 adds each recording's force unit (version 1: volts).
  r.value_type<GloveStreams>("Raw tactile-glove recordings: time, 15 IMU quaternions, 26 Velostat readings (volts, or "
                             "the firmware law's output from the glove's ROS driver).",
                             Codec{2, 1, "", write_streams, read_streams});
  r.value_type<HandForces>("Calibrated Velostat forces, frames x 26 newtons per recording.",
                           Codec{1, 1, "", write_forces, read_forces});
  r.value_type<HandPoses>("Hand poses in the wrist frame: joint angles, link poses, force-sensor positions and normals.",
                          Codec{1, 1, "", write_poses, read_poses});
}

}  // namespace

PIPE_VOCAB_TYPES(register_glove_types)

}  // namespace v0
}  // namespace pipeline
