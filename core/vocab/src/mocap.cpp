#include <pipe/error.h>
#include <pipe/io.h>
#include <pipe/vocab/mocap.h>

#include <fmt/format.h>

namespace pipeline {
inline namespace v0 {

const RigidBodyTrack& MocapRecording::body(const std::string& name) const {
  for (const RigidBodyTrack& track : bodies)
    if (track.name == name) return track;
  std::string known;
  for (const RigidBodyTrack& track : bodies) known += (known.empty() ? "" : ", ") + track.name;
  throw Error(fmt::format("mocap recording '{}' has no rigid body '{}' (it has: {})", id, name, known));
}

MocapRecordings::~MocapRecordings() = default;

namespace vocab_io {

nlohmann::json write_mocap_recording(const std::filesystem::path& dir, const std::string& prefix, const MocapRecording& r) {
  io::write_npy_vector(dir / (prefix + "_time.npy"), r.time);
  nlohmann::json bodies = nlohmann::json::array();
  for (size_t b = 0; b < r.bodies.size(); ++b) {
    const RigidBodyTrack& t = r.bodies[b];
    const std::string p = fmt::format("{}_body{}", prefix, b);
    Eigen::MatrixXd pose(t.position.rows(), 8);
    pose << t.position, t.orientation, Eigen::VectorXd::Zero(t.position.rows());
    for (Eigen::Index f = 0; f < pose.rows(); ++f) pose(f, 7) = t.valid[static_cast<size_t>(f)] ? 1.0 : 0.0;
    io::write_npy(dir / (p + ".npy"), pose);
    bodies.push_back({{"name", t.name}, {"file", p + ".npy"}});
  }
  return {{"id", r.id}, {"prefix", prefix}, {"bodies", bodies},
          {"columns", "x y z (m), qw qx qy qz, valid (1/0)"}};
}

MocapRecording read_mocap_recording(const std::filesystem::path& dir, const nlohmann::json& e) {
  MocapRecording r;
  r.id = e.at("id").get<std::string>();
  r.time = io::read_npy(dir / (e.at("prefix").get<std::string>() + "_time.npy")).col(0);
  for (const auto& b : e.at("bodies")) {
    const Eigen::MatrixXd pose = io::read_npy(dir / b.at("file").get<std::string>());
    if (pose.cols() != 8 || pose.rows() != r.time.size())
      throw Error(fmt::format("{}: body '{}' of recording '{}' is not frames x 8", dir.string(),
                              b.at("name").get<std::string>(), r.id));
    RigidBodyTrack t;
    t.name = b.at("name").get<std::string>();
    t.position = pose.leftCols<3>();
    t.orientation = pose.middleCols<4>(3);
    for (Eigen::Index f = 0; f < pose.rows(); ++f) t.valid.push_back(pose(f, 7) != 0.0);
    r.bodies.push_back(std::move(t));
  }
  return r;
}

}  // namespace vocab_io

namespace {

void write_recordings(const Value& v, const std::filesystem::path& dir) {
  const auto& m = dynamic_cast<const MocapRecordings&>(v);
  std::filesystem::create_directories(dir);
  nlohmann::json list = nlohmann::json::array();
  for (size_t i = 0; i < m.recordings.size(); ++i)
    list.push_back(vocab_io::write_mocap_recording(dir, fmt::format("{:04d}", i), m.recordings[i]));
  io::write_json(dir / "index.json", {{"type", "MocapRecordings"}, {"recordings", list}});
}

ValuePtr read_recordings(const std::filesystem::path& dir, int) {
  const nlohmann::json j = io::read_json(dir / "index.json");
  if (j.value("type", "") != "MocapRecordings") throw Error(fmt::format("{}: not a MocapRecordings directory", dir.string()));
  auto out = std::make_shared<MocapRecordings>();
  for (const auto& e : j.at("recordings")) out->recordings.push_back(vocab_io::read_mocap_recording(dir, e));
  return out;
}

void register_mocap_types(Registry& r) {
  r.value_type<MocapRecordings>("Motion-capture recordings: rigid-body poses (metres, w x y z quaternions) with validity.",
                                Codec{1, 1, "", write_recordings, read_recordings});
}

}  // namespace

PIPE_VOCAB_TYPES(register_mocap_types)

}  // namespace v0
}  // namespace pipeline
