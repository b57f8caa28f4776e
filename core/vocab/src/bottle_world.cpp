#include <pipe/error.h>
#include <pipe/io.h>
#include <pipe/json_integers.h>
#include <pipe/vocab/bottle_world.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace pipeline {
inline namespace v0 {

BottleWorld::~BottleWorld() = default;

const char* lock_type_name(LockType lock) {
  switch (lock) {
    case LockType::None: return "none";
    case LockType::PushAndTwist: return "push_and_twist";
    case LockType::PinchAndTwist: return "pinch_and_twist";
  }
  return "none";
}

LockType lock_type_from_name(const std::string& name) {
  for (auto l : {LockType::None, LockType::PushAndTwist, LockType::PinchAndTwist})
    if (name == lock_type_name(l)) return l;
  throw Error(fmt::format("unknown lock type '{}' (none, push_and_twist, pinch_and_twist)", name));
}

const BottleSpec& BottleWorld::bottle(const std::string& id) const {
  std::string known;
  for (const auto& b : bottles) {
    if (b.id() == id) return b;
    known += (known.empty() ? "" : ", ") + b.id();
  }
  throw Error(fmt::format("no bottle '{}' in the world (it has {})", id, known));
}

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

template <int N>
json arr(const Eigen::Matrix<double, N, 1>& v) {
  return std::vector<double>(v.data(), v.data() + N);
}
template <int N>
Eigen::Matrix<double, N, 1> arr(const json& j, const char* field) {
  auto v = j.at(field).get<std::vector<double>>();
  if (v.size() != N) throw Error(fmt::format("field '{}' must have {} entries, has {}", field, N, v.size()));
  return Eigen::Map<Eigen::Matrix<double, N, 1>>(v.data());
}

void write_world(const Value& value, const fs::path& path) {
  const auto& w = dynamic_cast<const BottleWorld&>(value);
  json bottles = json::array();
  for (const auto& b : w.bottles)
    bottles.push_back({{"paper", b.paper}, {"number", b.number}, {"description", b.description},
                       {"recording", b.recording}, {"lock", lock_type_name(b.lock)},
                       {"cap_diameter", b.cap_diameter}, {"cap_height", b.cap_height},
                       {"push_threshold", b.push_threshold}, {"pinch_threshold", b.pinch_threshold},
                       {"tab_half_width", b.tab_half_width}, {"unlock_angle", b.unlock_angle}, {"lid_stiffness", b.lid_stiffness},
                       {"lid_travel", b.lid_travel}, {"thread_torque", b.thread_torque},
                       {"release_angle", b.release_angle}, {"retention_force", b.retention_force},
                       {"friction", b.friction}, {"taper", b.taper}});
  const auto& p = w.physics;
  const auto& s = w.sensor;
  json j = {{"bottles", bottles},
            {"physics",
             {{"dt", p.dt}, {"arm_stiffness", p.arm_stiffness}, {"pose_error", p.pose_error},
              {"friction_spread", p.friction_spread},
              {"torque_spread", p.torque_spread}, {"grip_force_spread", p.grip_force_spread},
              {"threshold_spread", p.threshold_spread}, {"stiffness_spread", p.stiffness_spread}, {"tab_angle_range", p.tab_angle_range}, {"cap_position", arr<3>(p.cap_position)},
              {"grasp_yaw", p.grasp_yaw}, {"ratchet_torque", p.ratchet_torque}}},
            {"sensor",
             {{"offset", arr<6>(s.offset)}, {"payload_lever", arr<3>(s.payload_lever)},
              {"payload_error", s.payload_error}, {"motion_gain", arr<6>(s.motion_gain)}, {"base_bias", arr<3>(s.base_bias)},
              {"height_gain", arr<6>(s.height_gain)}, {"axial_coupling", arr<2>(s.axial_coupling)},
              {"torque_coupling", arr<3>(s.torque_coupling)}, {"contact_lever", s.contact_lever},
              {"white_noise", arr<6>(s.white_noise)}, {"bias", arr<6>(s.bias)}, {"bias_start_correlation", s.bias_start_correlation},
              {"motion_noise", arr<6>(s.motion_noise)}, {"motion_noise_time", s.motion_noise_time},
              {"gripper_spread", s.gripper_spread}, {"gripper_period", s.gripper_period},
              {"gripper_delay_min", s.gripper_delay_min}, {"gripper_delay_max", s.gripper_delay_max},
              {"gripper_status_lead", s.gripper_status_lead}}},
            {"failure",
             {{"handover", w.failure.handover}, {"handover_failure", w.failure.handover_failure},
              {"handover_attempts", w.failure.handover_attempts},
              {"handover_attempt_time", w.failure.handover_attempt_time},
              {"cartesian_all_or_nothing", w.failure.cartesian_all_or_nothing},
              {"early_return", w.failure.early_return}}}};
  io::write_json(path, j);
}

ValuePtr read_world(const fs::path& path, int) {
  try {
    json j = io::read_json(path);
    auto w = std::make_shared<BottleWorld>();
    for (const auto& bj : j.at("bottles")) {
      BottleSpec b;
      b.paper = bj.at("paper").get<std::string>();
      b.number = io::json_integer<int>(bj.at("number"));
      b.description = bj.at("description").get<std::string>();
      b.recording = bj.at("recording").get<std::string>();
      b.lock = lock_type_from_name(bj.at("lock").get<std::string>());
      b.cap_diameter = bj.at("cap_diameter").get<double>();
      b.cap_height = bj.at("cap_height").get<double>();
      b.push_threshold = bj.at("push_threshold").get<double>();
      b.pinch_threshold = bj.at("pinch_threshold").get<double>();
      b.tab_half_width = bj.at("tab_half_width").get<double>();
      b.unlock_angle = bj.value("unlock_angle", 0.0);
      b.lid_stiffness = bj.at("lid_stiffness").get<double>();
      b.lid_travel = bj.at("lid_travel").get<double>();
      b.thread_torque = bj.at("thread_torque").get<double>();
      b.release_angle = bj.at("release_angle").get<double>();
      b.retention_force = bj.at("retention_force").get<double>();
      b.friction = bj.at("friction").get<double>();
      b.taper = bj.at("taper").get<double>();
      w->bottles.push_back(b);
    }
    const json& p = j.at("physics");
    w->physics.dt = p.at("dt").get<double>();
    w->physics.arm_stiffness = p.at("arm_stiffness").get<double>();
    w->physics.pose_error = p.at("pose_error").get<double>();
    w->physics.friction_spread = p.at("friction_spread").get<double>();
    w->physics.torque_spread = p.at("torque_spread").get<double>();
    w->physics.grip_force_spread = p.at("grip_force_spread").get<double>();
    w->physics.tab_angle_range = p.value("tab_angle_range", w->physics.tab_angle_range);
    w->physics.threshold_spread = p.at("threshold_spread").get<double>();
    w->physics.stiffness_spread = p.at("stiffness_spread").get<double>();
    w->physics.cap_position = arr<3>(p, "cap_position");
    w->physics.grasp_yaw = p.at("grasp_yaw").get<double>();
    w->physics.ratchet_torque = p.at("ratchet_torque").get<double>();
    const json& s = j.at("sensor");
    w->sensor.offset = arr<6>(s, "offset");
    w->sensor.payload_lever = arr<3>(s, "payload_lever");
    w->sensor.payload_error = s.at("payload_error").get<double>();
    w->sensor.motion_gain = arr<6>(s, "motion_gain");
    w->sensor.base_bias = arr<3>(s, "base_bias");
    w->sensor.height_gain = arr<6>(s, "height_gain");
    // Files written before the contact's coupling read the contact as it is.
    if (s.contains("axial_coupling")) w->sensor.axial_coupling = arr<2>(s, "axial_coupling");
    if (s.contains("torque_coupling")) w->sensor.torque_coupling = arr<3>(s, "torque_coupling");
    w->sensor.contact_lever = s.value("contact_lever", 0.0);
    w->sensor.white_noise = arr<6>(s, "white_noise");
    w->sensor.bias = arr<6>(s, "bias");
    w->sensor.bias_start_correlation = s.at("bias_start_correlation").get<double>();
    w->sensor.motion_noise = arr<6>(s, "motion_noise");
    w->sensor.motion_noise_time = s.at("motion_noise_time").get<double>();
    w->sensor.gripper_spread = s.value("gripper_spread", 0.0);
    w->sensor.gripper_period = s.at("gripper_period").get<double>();
    w->sensor.gripper_delay_min = s.at("gripper_delay_min").get<double>();
    w->sensor.gripper_delay_max = s.at("gripper_delay_max").get<double>();
    w->sensor.gripper_status_lead = s.value("gripper_status_lead", 0.0);  // files written before it: none
    if (j.contains("failure")) {  // files written before the failure modes keep their defaults
      const json& f = j.at("failure");
      FailureModes& m = w->failure;
      m.handover = f.value("handover", m.handover);
      m.handover_failure = f.value("handover_failure", m.handover_failure);
      m.handover_attempts = f.value("handover_attempts", m.handover_attempts);
      m.handover_attempt_time = f.value("handover_attempt_time", m.handover_attempt_time);
      m.cartesian_all_or_nothing = f.value("cartesian_all_or_nothing", m.cartesian_all_or_nothing);
      m.early_return = f.value("early_return", m.early_return);
    }
    return ValuePtr(std::move(w));
  } catch (const json::exception& e) {
    throw Error(fmt::format("{}: {}", path.string(), e.what()));
  } catch (const Error& e) {
    throw Error(fmt::format("{}: {}", path.string(), e.what()));
  }
}

void register_world_types(Registry& r) {
  // Version 2: the sensor's time-correlated noise became white noise, a bias that changes with the
  // arm's travel and a disturbance while it moves, and the gripper reading got its rate and delay; version 1 files do not say
  // what those are. Version 3: the bias steps at each start of the joints' motion
  // (bias_start_correlation) where it drifted with their travel (bias_travel); a version 2 file's
  // bias_travel does not say what the step is.
  r.value_type<BottleWorld>("Simulated bottles with lock mechanics, physical noise sources and the wrist sensor model",
                            Codec{3, 3, "json", write_world, read_world});
}

}  // namespace

PIPE_VOCAB_TYPES(register_world_types)

std::shared_ptr<const BottleWorld> read_bottle_world(const std::filesystem::path& path) {
  return std::static_pointer_cast<const BottleWorld>(read_world(path, 3));
}

void write_bottle_world(const BottleWorld& world, const std::filesystem::path& path) { write_world(world, path); }

}  // namespace v0
}  // namespace pipeline
