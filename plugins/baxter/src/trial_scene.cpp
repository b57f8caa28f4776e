#include "trial_scene.h"

#include "kinematics.h"

#include <pipe/error.h>

#include <Eigen/Geometry>
#include <fmt/format.h>
#include <fmt/ranges.h>

namespace pipeline::baxter {

namespace {

// Drawn sizes, for the eye only (the simulation has no geometry of the arm or the bottle body):
// Baxter's links are about 8 cm thick, the Robotiq 2F-85's fingers about 2 x 1 x 4 cm.
constexpr double kLinkRadius = 0.04;
constexpr double kFingerLength = 0.045, kFingerWidth = 0.02, kFingerThickness = 0.01;
constexpr double kBodyHeight = 0.12;

const std::vector<double>& column(const Table& log, const char* name) {
  if (!log.has(name))
    throw Error(fmt::format("input 'log': no column '{}' (the log of a trial in the simulated world has it; a real robot's "
                            "log holds no joints or lid)",
                            name));
  return log.numbers(name);
}

scene::Mesh mesh(const std::string& name, const scene::Geometry& g, const std::string& colour, Eigen::Index frames) {
  scene::Mesh m;
  m.name = name;
  m.vertices = g.vertices;
  m.faces = g.faces;
  m.colour = colour;
  m.poses.resize(frames, 7);
  return m;
}

}  // namespace

scene::Scene trial_scene(const RobotPrimitives& robot, const BottleSpec& bottle, const Table& log, const TrialRecord& trial) {
  const char* joint_names[7] = {"s0", "s1", "e0", "e1", "w0", "w1", "w2"};
  std::vector<const std::vector<double>*> joints;
  for (const char* j : joint_names) joints.push_back(&column(log, j));
  const auto& time = column(log, "time");
  const auto &opening = column(log, "opening"), &lid_x = column(log, "lid_x"), &lid_y = column(log, "lid_y"),
             &lid_z = column(log, "lid_z"), &lid_angle = column(log, "lid_angle");
  const auto &fx = column(log, "Fx"), &fy = column(log, "Fy"), &fz = column(log, "Fz");
  const auto& action = log.strings("action");
  const Eigen::Index n = static_cast<Eigen::Index>(log.rows());
  if (n == 0) throw Error("input 'log': no samples");

  const ArmModel arm(robot.arm);
  scene::Scene s;
  s.title = fmt::format("{} on {} (trial {}): {}", trial.method, trial.bottle, trial.index,
                        trial.opened ? "the lid came off" : "the lid stayed on");
  s.notes.push_back(fmt::format("{}; actions: {}", bottle.description,
                                trial.actions.empty() ? "none" : fmt::format("{}", fmt::join(trial.actions, ", "))));
  s.notes.push_back("The arm by forward kinematics of the logged joints (links drawn 8 cm thick, the bottle body drawn "
                    "for the eye: the world models only its cap); the arrow is the wrist sensor's force reading, in "
                    "the base frame, at the tool point.");
  for (const auto& e : trial.events) s.notes.push_back(e);
  s.time = Eigen::Map<const Eigen::VectorXd>(time.data(), n);
  s.arrow_scale = 0.004;  // 1 cm per 2.5 N: a 100 N grasp's reaction is a forearm long

  // One cylinder per link between consecutive DH frames that are apart (a link of length zero is
  // a joint axis only), then the gripper.
  const std::array<Eigen::Isometry3d, 8> rest = arm.frames(Joints(robot.arm.natural_pose));
  std::vector<scene::Mesh> links;
  std::vector<int> link_from;
  for (int i = 0; i < 7; ++i) {
    const double length = (rest[i + 1].translation() - rest[i].translation()).norm();
    if (length < 0.01) continue;
    links.push_back(mesh("arm", scene::cylinder(kLinkRadius, 0, length), "#9a9a9a", n));
    link_from.push_back(i);
  }
  // The flange to the gripper's body (the tool point lies the tool offset beyond the flange, along its z).
  const double mount = (arm.tool(Joints(robot.arm.natural_pose)).translation() - rest[7].translation()).norm() - kFingerLength - 0.03;
  scene::Mesh wrist = mesh("arm", scene::cylinder(0.03, 0, std::max(mount, 0.005)), "#9a9a9a", n);
  scene::Mesh palm = mesh("gripper", scene::box(0.03, 0.08, 0.04), "#444444", n);
  scene::Mesh finger_a = mesh("finger", scene::box(kFingerThickness, kFingerWidth, kFingerLength), "#444444", n);
  scene::Mesh finger_b = finger_a;
  const scene::Geometry lid_shape = scene::cylinder(bottle.cap_diameter / 2, -bottle.cap_height, 0, 32);
  scene::Mesh lid = mesh("lid", lid_shape, "#e0e0e0", n);
  scene::Mesh mark = mesh("lid mark (shows its turn)", scene::box(bottle.cap_diameter * 0.45, 0.004, 0.003), "#d62728", n);
  scene::Arrows force{"wrist force", "#ff7f0e", Eigen::MatrixXd(n, 3), Eigen::MatrixXd(n, 3)};

  for (Eigen::Index f = 0; f < n; ++f) {
    Joints q;
    for (int j = 0; j < 7; ++j) q[j] = (*joints[static_cast<size_t>(j)])[static_cast<size_t>(f)];
    const std::array<Eigen::Isometry3d, 8> frames = arm.frames(q);
    for (size_t k = 0; k < links.size(); ++k) {
      const int i = link_from[k];
      const Eigen::Vector3d a = frames[i].translation(), b = frames[i + 1].translation();
      links[k].poses.row(f) = scene::pose_row(a, Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), b - a).toRotationMatrix());
    }
    const Eigen::Isometry3d tool = arm.tool(q);
    const Eigen::Matrix3d r = tool.linear();
    wrist.poses.row(f) = scene::pose_row(frames[7].translation(), r);
    // The tool point is the fingertips' centre; the fingers close along the tool x axis (the
    // simulated world measures the tabs' alignment by the tool's roll of x).
    const double half = opening[static_cast<size_t>(f)] / 2 + kFingerThickness / 2;
    const Eigen::Vector3d finger_centre = tool.translation() - r.col(2) * (kFingerLength / 2 - 0.01);
    finger_a.poses.row(f) = scene::pose_row(finger_centre + half * r.col(0), r);
    finger_b.poses.row(f) = scene::pose_row(finger_centre - half * r.col(0), r);
    palm.poses.row(f) = scene::pose_row(tool.translation() - r.col(2) * (kFingerLength + 0.01), r);
    const Eigen::Vector3d top(lid_x[static_cast<size_t>(f)], lid_y[static_cast<size_t>(f)], lid_z[static_cast<size_t>(f)]);
    const Eigen::Matrix3d turn = Eigen::AngleAxisd(lid_angle[static_cast<size_t>(f)], Eigen::Vector3d::UnitZ()).toRotationMatrix();
    lid.poses.row(f) = scene::pose_row(top, turn);
    mark.poses.row(f) = scene::pose_row(top + turn * Eigen::Vector3d(bottle.cap_diameter * 0.2, 0, 0.0015), turn);
    force.origins.row(f) = tool.translation().transpose();
    force.vectors.row(f) = (r * Eigen::Vector3d(fx[static_cast<size_t>(f)], fy[static_cast<size_t>(f)], fz[static_cast<size_t>(f)])).transpose();
  }
  // The bottle stands where the lid started, still in the right hand.
  const Eigen::Vector3d start(lid_x[0], lid_y[0], lid_z[0] - bottle.cap_height);
  scene::Mesh body{"bottle", {}, {}, "#8fb3d9", 0.85, scene::pose_row(start, Eigen::Matrix3d::Identity()), {}};
  const scene::Geometry body_shape = scene::cylinder(bottle.cap_diameter * 0.55, -kBodyHeight, 0, 32);
  body.vertices = body_shape.vertices;
  body.faces = body_shape.faces;

  s.meshes = std::move(links);
  for (scene::Mesh* m : {&wrist, &palm, &finger_a, &finger_b, &lid, &mark, &body}) s.meshes.push_back(std::move(*m));
  s.arrows.push_back(std::move(force));

  // The actions: runs of one label.
  for (Eigen::Index f = 0; f < n;) {
    Eigen::Index g = f;
    while (g + 1 < n && action[static_cast<size_t>(g + 1)] == action[static_cast<size_t>(f)]) ++g;
    const double end = g + 1 < n ? time[static_cast<size_t>(g + 1)] : time[static_cast<size_t>(g)] + 0.01;
    if (!action[static_cast<size_t>(f)].empty()) s.segments.push_back({action[static_cast<size_t>(f)], time[static_cast<size_t>(f)], end});
    f = g + 1;
  }
  return s;
}

}  // namespace pipeline::baxter
