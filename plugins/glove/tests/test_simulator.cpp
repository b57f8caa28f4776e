#include <gtest/gtest.h>

#include "projection.h"
#include "simulator.h"
#include "stream_format.h"

#include <test_env.h>

#include <fmt/format.h>

#include <cmath>

using namespace pipeline::glove;

namespace {

struct Fixture {
  HandModel hand = load_hand_model(pipe_test::openbottle_dir() / "glove" / "hand.yaml");
  GloveCalibration cal = load_calibration(pipe_test::openbottle_dir() / "glove" / "calibration.yaml");
  SimulatedDemo run(const std::string& bottle, const std::string& strategy, uint64_t seed,
                    const SimulationOptions& options = {}) const {
    const BottleGeometry g = bottle_geometry(bottle, pipe_test::openbottle_dir() / "bottles.yaml");
    return simulate_demo("demo", g, bottle_lock(bottle), parse_strategy(strategy), hand, cal, options, seed);
  }
};

}  // namespace

TEST(GloveSimulator, DeterministicForASeed) {
  Fixture f;
  const SimulatedDemo a = f.run("bottle1", "push_twist", 11), b = f.run("bottle1", "push_twist", 11);
  const SimulatedDemo c = f.run("bottle1", "push_twist", 12);
  EXPECT_EQ(a.glove.voltages, b.glove.voltages);
  EXPECT_EQ(a.glove.quaternions, b.glove.quaternions);
  EXPECT_EQ(a.mocap.bodies[2].position, b.mocap.bodies[2].position);
  EXPECT_EQ(a.mocap.bodies[2].valid, b.mocap.bodies[2].valid);
  EXPECT_TRUE(a.glove.voltages.rows() != c.glove.voltages.rows() || a.glove.voltages != c.glove.voltages);
}

TEST(GloveSimulator, EveryBottleOpensWithItsStrategies) {
  Fixture f;
  const std::vector<std::pair<std::string, std::string>> combos = {
      {"bottle1", "push_twist"}, {"bottle2", "pinch_twist"}, {"bottle3", "push_twist"}, {"bottle4", "push_twist"},
      {"bottle5", "twist"},      {"bottle5", "push_twist"},  {"bottle5", "pinch_twist"}};
  for (const auto& [bottle, strategy] : combos)
    for (uint64_t seed : {1u, 2u}) {
      const SimulatedDemo d = f.run(bottle, strategy, seed);
      EXPECT_TRUE(d.opened) << bottle << " " << strategy << " seed " << seed;
      EXPECT_GE(d.lid_turns, bottle_lock(bottle).release_turns) << bottle;
      EXPECT_EQ(d.glove.segments.front().action, "approach");
      EXPECT_EQ(d.glove.segments.back().action, "pull");
    }
}

TEST(GloveSimulator, LocksHold) {
  Fixture f;
  for (uint64_t seed : {1u, 2u, 3u}) {
    // A twist without push never opens bottle 1, nor does a pinch; pushing never opens bottle 2.
    for (const auto& [bottle, strategy] : std::vector<std::pair<std::string, std::string>>{
             {"bottle1", "twist"}, {"bottle1", "pinch_twist"}, {"bottle2", "push_twist"}, {"bottle2", "twist"}}) {
      const SimulatedDemo d = f.run(bottle, strategy, seed);
      EXPECT_FALSE(d.opened) << bottle << " " << strategy;
      EXPECT_EQ(d.lid_turns, 0.0) << bottle << " " << strategy;
    }
  }
  // While the thread holds, bottle 1's lid turns only in ticks whose axial push exceeds 35 N.
  const SimulatedDemo d = f.run("bottle1", "push_twist", 5);
  const double release = bottle_lock("bottle1").release_turns * 2 * 3.14159265358979323846;
  int turning = 0;
  for (Eigen::Index k = 1; k < d.lid_angle.size(); ++k)
    if (d.lid_angle(k) != d.lid_angle(k - 1) && d.lid_angle(k - 1) < release) {
      ++turning;
      EXPECT_GE(d.axial_force(k), 35.0) << "tick " << k;
    }
  EXPECT_GT(turning, 100);
  // Bottle 2's lid turns only while its tabs are squeezed.
  const SimulatedDemo p = f.run("bottle2", "pinch_twist", 5);
  for (Eigen::Index k = 1; k < p.lid_angle.size(); ++k)
    if (p.lid_angle(k) != p.lid_angle(k - 1) && p.lid_angle(k - 1) < release) {
      EXPECT_GE(p.squeeze_force(k), 10.0);
    }
}

TEST(GloveSimulator, RecordsAtTheGloveAndViconRatesWithGaps) {
  Fixture f;
  SimulationOptions o;
  o.mocap_offset = 0.25;
  const SimulatedDemo d = f.run("bottle3", "push_twist", 4, o);
  EXPECT_NEAR(d.glove.time(1) - d.glove.time(0), 1.0 / 40, 1e-12);
  EXPECT_NEAR(d.mocap.time(1) - d.mocap.time(0), 1.0 / 100, 1e-12);
  EXPECT_NEAR(d.mocap.time(0), 0.25, 1e-12);
  ASSERT_EQ(d.mocap.bodies.size(), 3u);
  size_t invalid = 0;
  for (const auto& b : d.mocap.bodies)
    for (bool v : b.valid) invalid += !v;
  EXPECT_GT(invalid, 0u);
  // Voltages are what the firmware law would turn back into the pushing forces: the palm senses the
  // push of 70 N +-15 % that it presses (in the law's dead band, read as newtons instead of grams,
  // it gave c1 = 15 N a cell or nothing: 45 N).
  double peak = 0;
  for (Eigen::Index r = 0; r < d.glove.voltages.rows(); ++r) {
    double total = 0;
    for (int s = 10; s < 26; ++s) total += f.cal.sensors[static_cast<size_t>(s)].firmware.force(d.glove.voltages(r, s));
    peak = std::max(peak, total);
  }
  EXPECT_GT(peak, 0.85 * 70 - 1);
  EXPECT_LT(peak, 1.15 * 70 + 1);
}

TEST(GloveSimulator, StreamFilesRoundTrip) {
  Fixture f;
  pipe_test::TempDir dir;
  SimulatedDemo d = f.run("bottle5", "twist", 8);
  d.glove.id = "b5_twist_0";
  write_glove_stream(dir.path(), d.glove);
  const pipeline::GloveRecording back = read_glove_stream(dir / "b5_twist_0.glove.csv");
  EXPECT_EQ(back.id, "b5_twist_0");
  EXPECT_EQ(back.time, d.glove.time);
  EXPECT_EQ(back.quaternions, d.glove.quaternions);
  EXPECT_EQ(back.voltages, d.glove.voltages);
  EXPECT_EQ(back.info["bottle"], "bottle5");
  ASSERT_EQ(back.segments.size(), d.glove.segments.size());
  EXPECT_EQ(back.segments[3].action, d.glove.segments[3].action);
  EXPECT_EQ(back.segments[3].t_end, d.glove.segments[3].t_end);
}

TEST(GloveSimulator, PushAndTwistHoldsTheRimWithTheFingertipsWhileThePalmPresses) {
  // As in the real twist windows: palm and the thumb, index and middle distal sensors loaded
  // together; during the push before it only the palm.
  Fixture f;
  const SimulatedDemo d = f.run("bottle1", "push_twist", 5);
  auto force = [&](Eigen::Index frame, int sensor) {
    return f.cal.sensors[static_cast<size_t>(sensor)].firmware.force(d.glove.voltages(frame, sensor));
  };
  auto palm = [&](Eigen::Index frame) {
    double total = 0;
    for (int k = 10; k < 26; ++k) total += force(frame, k);
    return total;
  };
  auto tips = [&](Eigen::Index frame) {
    int loaded = 0;
    for (int k : {1, 3, 5}) loaded += force(frame, k) > 2.0;
    return loaded;
  };
  int twists = 0;
  for (const auto& s : d.glove.segments) {
    const auto begin = static_cast<Eigen::Index>(std::ceil(s.t_begin * 40)), end = static_cast<Eigen::Index>(s.t_end * 40);
    if (s.action == "twist") {
      ++twists;
      const Eigen::Index mid = (begin + end) / 2;
      EXPECT_GT(palm(mid), 30.0) << "twist at " << s.t_begin;
      EXPECT_EQ(tips(mid), 3) << "twist at " << s.t_begin << ": thumb, index and middle hold the rim";
    }
    if (s.action == "push") {
      double most = 0;
      for (Eigen::Index f = begin; f < end; ++f) {
        most = std::max(most, palm(f));
        EXPECT_EQ(tips(f), 0) << "push at " << s.t_begin << ": the palm alone";
      }
      EXPECT_GT(most, 30.0) << "push at " << s.t_begin;
    }
  }
  EXPECT_GE(twists, 2);
}

namespace {

// What the force projection (eq. 1) makes of a simulated demonstration's grips: per action, the
// sensed force (firmware law on the voltages) of the palm and of the fingers, and the projected
// force on the lid, placed by the hand pose read back from the IMUs and the Vicon poses, as
// glove.hand_pose and glove.project_forces place it.
struct GripSensing {
  double palm = 0, fingers = 0, projected = 0;
  // The side's projected magnitude on the half of the lid where the palm touches it, and on the
  // other half; and the horizontal force of each half along the direction from the axis to the
  // palm's contact (negative: pressing away from the palm, towards the axis).
  double near = 0, far = 0, near_push = 0, far_push = 0;
};

GripSensing sense(const Fixture& f, const SimulatedDemo& d, const BottleGeometry& g, const std::string& action) {
  const pipeline::TriangleMesh lid = lid_mesh(g);
  const Eigen::MatrixX3d normals = vertex_normals(lid);
  const Eigen::VectorXd reference = d.glove.quaternions.row(0).transpose();  // the flat calibration pose
  auto pose_at = [&](const pipeline::RigidBodyTrack& b, Eigen::Index k) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translate(Eigen::Vector3d(b.position.row(k).transpose()));
    t.rotate(Eigen::Quaterniond(b.orientation(k, 0), b.orientation(k, 1), b.orientation(k, 2), b.orientation(k, 3)).normalized());
    return t;
  };
  const auto& wrist = d.mocap.bodies[0];
  const auto& lid_body = d.mocap.bodies[2];
  GripSensing out;
  for (const auto& s : d.glove.segments) {
    if (s.action != action) continue;
    const auto begin = static_cast<Eigen::Index>(std::ceil(s.t_begin * 40)), end = static_cast<Eigen::Index>(s.t_end * 40);
    for (Eigen::Index fr = (begin + end) / 2; fr < end; ++fr) {  // the second half, the grip closed
      const auto k = static_cast<Eigen::Index>(std::lround(d.glove.time(fr) * 100));
      if (k >= d.mocap.time.size() || !wrist.valid[static_cast<size_t>(k)] || !lid_body.valid[static_cast<size_t>(k)]) continue;
      const HandPose pose = forward_kinematics(
          f.hand, clamp_joints(f.hand, joint_angles(f.hand, relative_orientations(d.glove.quaternions.row(fr).transpose(), reference))));
      Eigen::VectorXd force(26);
      for (int c = 0; c < 26; ++c) force(c) = f.cal.sensors[static_cast<size_t>(c)].firmware.force(d.glove.voltages(fr, c));
      const Eigen::Isometry3d lid_from_wrist = pose_at(lid_body, k).inverse() * pose_at(wrist, k);
      const FrameProjection p = project_frame(lid, force, pose.sensor_position, pose.sensor_normal, lid_from_wrist, ProjectionOptions{});
      Eigen::VectorXd palm_only = force;
      palm_only.head(10).setZero();
      const FrameProjection palm = project_frame(lid, palm_only, pose.sensor_position, pose.sensor_normal, lid_from_wrist, ProjectionOptions{});
      Eigen::Vector2d palm_side = Eigen::Vector2d::Zero();
      for (Eigen::Index v = 0; v < lid.vertices.rows(); ++v) palm_side += palm.magnitude(v) * lid.vertices.row(v).head<2>().transpose();
      if (palm_side.norm() == 0) continue;
      palm_side.normalize();
      out.palm += force.tail(16).sum();
      out.fingers += force.head(10).sum();
      out.projected += p.contact_total;
      for (Eigen::Index v = 0; v < lid.vertices.rows(); ++v) {
        if (std::abs(normals(v, 2)) > 0.5) continue;  // the top and the bottom
        const bool near = lid.vertices.row(v).head<2>().dot(palm_side.transpose()) > 0;
        (near ? out.near : out.far) += p.magnitude(v);
        (near ? out.near_push : out.far_push) += p.force.row(v).head<2>().dot(palm_side.transpose());
      }
    }
  }
  return out;
}

}  // namespace

// Issue 16, item 4: the pull and the grasp before it are a power grasp, the palm on one side of
// the cap and the fingers curled round to the other, sensed as the real windows sense them: the
// palm carries most of the force (real grasp_right 93 %, pull 76 %; at least 70 % here), the
// fingers' force lands on the half of the side opposite the palm (at least half of what they
// sense) and the two halves press towards each other; the projection keeps what the simulator
// pressed with (one facing rule: at least 90 % of the sensed force is projected). Before, the grip
// was the fingertips on one side only, the palm unloaded, and the projection kept half of it.
TEST(GloveSimulator, GripsAreSensedOnOppositeSidesOfTheLidMostlyOnThePalm) {
  Fixture f;
  const std::vector<std::pair<std::string, std::string>> demos = {{"bottle1", "push_twist"}, {"bottle5", "twist"}};
  for (const auto& [bottle, strategy] : demos) {
    const BottleGeometry g = bottle_geometry(bottle, pipe_test::openbottle_dir() / "bottles.yaml");
    const SimulatedDemo d = f.run(bottle, strategy, 5);
    for (const char* action : {"grasp_right", "pull"}) {
      const GripSensing s = sense(f, d, g, action);
      const std::string what =
          fmt::format("{} {}: sensed palm {:.1f} fingers {:.1f}, projected {:.1f}, near half {:.1f} far half {:.1f}, "
                      "pressing along the palm's side {:.1f} and {:.1f}",
                      bottle, action, s.palm, s.fingers, s.projected, s.near, s.far, s.near_push, s.far_push);
      const double sensed = s.palm + s.fingers;
      ASSERT_GT(sensed, 0) << what;
      EXPECT_GE(s.palm / sensed, 0.7) << what;
      EXPECT_GE(s.projected, 0.9 * sensed) << what;
      EXPECT_GE(s.far, 0.5 * s.fingers) << what << ": the fingers' force on the far side";
      EXPECT_GT(s.far, 0) << what;
      EXPECT_LT(s.near_push, 0) << what << ": the palm presses towards the axis";
      EXPECT_GT(s.far_push, 0) << what << ": the fingers press back towards the palm";
    }
  }
}
