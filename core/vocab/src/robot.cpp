#include <pipe/error.h>
#include <pipe/io.h>
#include <pipe/json_integers.h>
#include <pipe/vocab/robot.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>

namespace pipeline {
inline namespace v0 {

RobotPrimitives::~RobotPrimitives() = default;
RobotPlan::~RobotPlan() = default;
JointTrajectory::~JointTrajectory() = default;

const Primitive* RobotPrimitives::find(const std::string& name) const {
  for (const auto& p : primitives)
    if (p.name == name) return &p;
  for (const auto& a : actions)
    if (a.name == name) return &a;
  return nullptr;
}

std::vector<std::string> RobotPlan::actions() const {
  std::vector<std::string> names;
  for (const auto& s : steps) names.push_back(s.action);
  return names;
}

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

json vec(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }
Eigen::VectorXd vec(const json& j) {
  auto v = j.get<std::vector<double>>();
  return Eigen::Map<Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

const char* kind_name(MotionStep::Kind k) {
  switch (k) {
    case MotionStep::Kind::Translate: return "translate";
    case MotionStep::Kind::Rotate: return "rotate";
    case MotionStep::Kind::WristTo: return "wrist_to";
    case MotionStep::Kind::Gripper: return "gripper";
    case MotionStep::Kind::Wait: return "wait";
    case MotionStep::Kind::ApproachCap: return "approach_cap";
  }
  return "wait";
}
MotionStep::Kind kind_from(const std::string& s) {
  for (auto k : {MotionStep::Kind::Translate, MotionStep::Kind::Rotate, MotionStep::Kind::WristTo,
                 MotionStep::Kind::Gripper, MotionStep::Kind::Wait, MotionStep::Kind::ApproachCap})
    if (s == kind_name(k)) return k;
  throw Error(fmt::format("unknown motion step kind '{}'", s));
}

json primitives_json(const std::vector<Primitive>& list) {
  json out = json::array();
  for (const auto& p : list) {
    json steps = json::array();
    for (const auto& s : p.steps)
      steps.push_back({{"kind", kind_name(s.kind)},
                       {"translation", {s.translation.x(), s.translation.y(), s.translation.z()}},
                       {"angle", s.angle},
                       {"close", s.close},
                       {"force", s.force},
                       {"seconds", s.seconds}});
    out.push_back({{"name", p.name}, {"doc", p.doc}, {"steps", steps}});
  }
  return out;
}
std::vector<Primitive> primitives_from(const json& j) {
  std::vector<Primitive> list;
  for (const auto& pj : j) {
    Primitive p;
    p.name = pj.at("name").get<std::string>();
    p.doc = pj.at("doc").get<std::string>();
    for (const auto& sj : pj.at("steps")) {
      MotionStep s;
      s.kind = kind_from(sj.at("kind").get<std::string>());
      auto t = sj.at("translation").get<std::vector<double>>();
      if (t.size() != 3) throw Error("translation must have 3 entries");
      s.translation = Eigen::Vector3d(t[0], t[1], t[2]);
      s.angle = sj.at("angle").get<double>();
      s.close = sj.at("close").get<bool>();
      s.force = sj.value("force", 0.0);
      s.seconds = sj.at("seconds").get<double>();
      p.steps.push_back(s);
    }
    list.push_back(std::move(p));
  }
  return list;
}

template <class F>
auto reading(const fs::path& path, F&& f) {
  try {
    return f();
  } catch (const json::exception& e) {
    throw Error(fmt::format("{}: {}", path.string(), e.what()));
  } catch (const Error& e) {
    throw Error(fmt::format("{}: {}", path.string(), e.what()));
  }
}

void write_primitives(const Value& value, const fs::path& path) {
  const auto& r = dynamic_cast<const RobotPrimitives&>(value);
  json dh = json::array();
  for (const auto& l : r.arm.dh) dh.push_back({{"d", l.d}, {"a", l.a}, {"alpha", l.alpha}, {"offset", l.offset}});
  std::vector<double> base(r.arm.base_from_arm.data(), r.arm.base_from_arm.data() + 16);
  json j = {{"arm",
             {{"joint_names", r.arm.joint_names},
              {"dh", dh},
              {"lower", vec(r.arm.lower)},
              {"upper", vec(r.arm.upper)},
              {"velocity_limits", vec(r.arm.velocity_limits)},
              {"base_from_arm_colmajor", base},
              {"tool_offset", r.arm.tool_offset},
              {"natural_pose", vec(r.arm.natural_pose)}}},
            {"gripper",
             {{"name", r.gripper.name},
              {"stroke", r.gripper.stroke},
              {"force_range", {r.gripper.force_min, r.gripper.force_max}},
              {"speed_range", {r.gripper.speed_min, r.gripper.speed_max}},
              {"force", r.gripper.force},
              {"speed", r.gripper.speed},
              {"reading_open", r.gripper.reading_open},
              {"reading_closed", r.gripper.reading_closed}}},
            {"pause", r.pause},
            {"primitives", primitives_json(r.primitives)},
            {"actions", primitives_json(r.actions)}};
  io::write_json(path, j);
}

ValuePtr read_primitives(const fs::path& path, int) {
  return reading(path, [&] {
    json j = io::read_json(path);
    auto r = std::make_shared<RobotPrimitives>();
    const json& a = j.at("arm");
    r->arm.joint_names = a.at("joint_names").get<std::vector<std::string>>();
    for (const auto& l : a.at("dh"))
      r->arm.dh.push_back({l.at("d").get<double>(), l.at("a").get<double>(), l.at("alpha").get<double>(),
                           l.at("offset").get<double>()});
    r->arm.lower = vec(a.at("lower"));
    r->arm.upper = vec(a.at("upper"));
    r->arm.velocity_limits = vec(a.at("velocity_limits"));
    auto base = a.at("base_from_arm_colmajor").get<std::vector<double>>();
    if (base.size() != 16) throw Error("base_from_arm_colmajor must have 16 entries");
    r->arm.base_from_arm = Eigen::Map<Eigen::Matrix4d>(base.data());
    r->arm.tool_offset = a.at("tool_offset").get<double>();
    r->arm.natural_pose = vec(a.at("natural_pose"));
    const json& g = j.at("gripper");
    r->gripper.name = g.at("name").get<std::string>();
    r->gripper.stroke = g.at("stroke").get<double>();
    r->gripper.force_min = g.at("force_range").at(0).get<double>();
    r->gripper.force_max = g.at("force_range").at(1).get<double>();
    r->gripper.speed_min = g.at("speed_range").at(0).get<double>();
    r->gripper.speed_max = g.at("speed_range").at(1).get<double>();
    r->gripper.force = g.at("force").get<double>();
    r->gripper.speed = g.at("speed").get<double>();
    r->gripper.reading_open = g.at("reading_open").get<double>();
    r->gripper.reading_closed = g.at("reading_closed").get<double>();
    r->pause = j.at("pause").get<double>();
    r->primitives = primitives_from(j.at("primitives"));
    r->actions = primitives_from(j.at("actions"));
    return ValuePtr(std::move(r));
  });
}

void write_plan(const Value& value, const fs::path& path) {
  const auto& p = dynamic_cast<const RobotPlan&>(value);
  json steps = json::array();
  for (const auto& s : p.steps) {
    json js = {{"action", s.action}, {"origin", s.origin}, {"hoi", s.hoi}, {"force_type", s.force_type}};
    js["kl"] = std::isfinite(s.kl) ? json(s.kl) : json(nullptr);
    steps.push_back(js);
  }
  io::write_json(path, {{"steps", steps}});
}

ValuePtr read_plan(const fs::path& path, int) {
  return reading(path, [&] {
    json j = io::read_json(path);
    auto p = std::make_shared<RobotPlan>();
    for (const auto& js : j.at("steps")) {
      PlanStep s;
      s.action = js.at("action").get<std::string>();
      s.origin = js.at("origin").get<std::string>();
      s.hoi = io::json_integer<int>(js.at("hoi"));
      s.force_type = io::json_integer<int>(js.at("force_type"));
      if (!js.at("kl").is_null()) s.kl = js.at("kl").get<double>();
      p->steps.push_back(s);
    }
    return ValuePtr(std::move(p));
  });
}

// A directory: time.npy, positions.npy, gripper.npy, optionally gripper_force.npy, and index.json (joint names, labels).
void write_trajectory(const Value& value, const fs::path& dir) {
  const auto& t = dynamic_cast<const JointTrajectory&>(value);
  fs::create_directories(dir);
  io::write_npy_vector(dir / "time.npy", t.time);
  io::write_npy(dir / "positions.npy", t.positions);
  io::write_npy_vector(dir / "gripper.npy", t.gripper);
  if (t.gripper_force.size()) io::write_npy_vector(dir / "gripper_force.npy", t.gripper_force);
  io::write_json(dir / "index.json", {{"joint_names", t.joint_names}, {"labels", t.labels}});
}

ValuePtr read_trajectory(const fs::path& dir, int) {
  return reading(dir, [&] {
    auto t = std::make_shared<JointTrajectory>();
    json index = io::read_json(dir / "index.json");
    t->joint_names = index.at("joint_names").get<std::vector<std::string>>();
    t->labels = index.at("labels").get<std::vector<std::string>>();
    t->time = io::read_npy(dir / "time.npy").col(0);
    t->positions = io::read_npy(dir / "positions.npy");
    t->gripper = io::read_npy(dir / "gripper.npy").col(0);
    if (fs::exists(dir / "gripper_force.npy")) t->gripper_force = io::read_npy(dir / "gripper_force.npy").col(0);
    const auto n = t->time.size();
    if (t->gripper_force.size() && t->gripper_force.size() != n)
      throw Error(fmt::format("time has {} samples but gripper_force {}", n, t->gripper_force.size()));
    if (t->positions.rows() != n || t->gripper.size() != n || static_cast<Eigen::Index>(t->labels.size()) != n)
      throw Error(fmt::format("time has {} samples but positions {}, gripper {}, labels {}", n,
                              t->positions.rows(), t->gripper.size(), t->labels.size()));
    if (t->positions.cols() != static_cast<Eigen::Index>(t->joint_names.size()))
      throw Error("positions.npy has a column count different from the joint names");
    return ValuePtr(std::move(t));
  });
}

void register_robot_types(Registry& r) {
  r.value_type<RobotPrimitives>("Arm kinematics, gripper, primitive dictionary and atomic actions of a robot",
                                Codec{1, 1, "json", write_primitives, read_primitives});
  r.value_type<RobotPlan>("A sequence of robot primitive or atomic action names with their provenance",
                          Codec{1, 1, "json", write_plan, read_plan});
  r.value_type<JointTrajectory>("Joint positions, gripper command and action label sampled in time",
                                Codec{1, 1, "", write_trajectory, read_trajectory});
}

}  // namespace

PIPE_VOCAB_TYPES(register_robot_types)

}  // namespace v0
}  // namespace pipeline
