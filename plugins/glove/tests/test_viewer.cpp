// glove.viewer: the demonstration's scene puts the hand where the wrist's motion capture and
// glove.hand_pose put it, the sensor forces along their palmar normals, the lid where its body is
// with the projected forces as its colours; an occluded body holds its last pose.
#include "stages/viewer_stage.h"

#include "demo_scene.h"
#include "hand_model.h"

#include <pipe/io.h>
#include <pipe/testing.h>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <test_env.h>

using namespace pipeline;
using namespace pipeline::glove;

namespace {

std::string hand_file() { return (pipe_test::openbottle_dir() / "glove" / "hand.yaml").string(); }

Eigen::Isometry3d pose(const Eigen::Vector3d& t, const Eigen::AngleAxisd& r) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.translate(t);
  p.rotate(r);
  return p;
}

RigidBodyTrack track(const std::string& name, const std::vector<Eigen::Isometry3d>& poses) {
  RigidBodyTrack b;
  b.name = name;
  const auto n = static_cast<Eigen::Index>(poses.size());
  b.position.resize(n, 3);
  b.orientation.resize(n, 4);
  for (Eigen::Index f = 0; f < n; ++f) {
    b.position.row(f) = poses[static_cast<size_t>(f)].translation().transpose();
    const Eigen::Quaterniond q(poses[static_cast<size_t>(f)].linear());
    b.orientation.row(f) << q.w(), q.x(), q.y(), q.z();
  }
  b.valid.assign(poses.size(), true);
  return b;
}

// Three frames: the wrist moves and turns, sensor 0 presses 5 N along its normal; the lid is
// occluded in frame 2.
struct Fixture {
  static constexpr int kFrames = 3;
  Eigen::VectorXd time = Eigen::Vector3d(0, 0.025, 0.05);
  std::vector<Eigen::Isometry3d> wrist = {pose({0.5, 0.1, 0.8}, Eigen::AngleAxisd(0, Eigen::Vector3d::UnitZ())),
                                          pose({0.51, 0.1, 0.8}, Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX())),
                                          pose({0.52, 0.1, 0.79}, Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitY()))};
  std::vector<Eigen::Isometry3d> lid = {pose({0.5, 0.1, 0.75}, Eigen::AngleAxisd(0, Eigen::Vector3d::UnitZ())),
                                        pose({0.5, 0.1, 0.75}, Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ())),
                                        pose({9, 9, 9}, Eigen::AngleAxisd(0, Eigen::Vector3d::UnitZ()))};
  std::shared_ptr<Demonstrations> demos = std::make_shared<Demonstrations>();
  std::shared_ptr<HandPoses> poses = std::make_shared<HandPoses>();
  std::shared_ptr<HandForces> forces = std::make_shared<HandForces>();
  std::shared_ptr<TriangleMesh> mesh = std::make_shared<TriangleMesh>();
  std::shared_ptr<VertexForces> projected = std::make_shared<VertexForces>();

  Fixture() {
    Demonstration d;
    d.id = "demo";
    d.glove.time = time;
    d.mocap.time = time;
    d.mocap.bodies = {track("wrist", wrist), track("lid", lid)};
    d.mocap.bodies[1].valid[2] = false;
    d.segments = {{"grasp", 0, 0.03}, {"twist", 0.03, 0.06}};
    demos->demos.push_back(d);
    HandPoseSeries ps;
    ps.id = "demo";
    ps.time = time;
    ps.joint_angles = Eigen::MatrixXd::Zero(kFrames, 19);
    ps.link_poses = Eigen::MatrixXd::Zero(kFrames, 105);
    ps.sensor_positions = Eigen::MatrixXd::Zero(kFrames, 78);
    ps.sensor_normals = Eigen::MatrixXd::Zero(kFrames, 78);
    for (int l = 0; l < 15; ++l) {
      ps.link_poses.col(7 * l) = Eigen::VectorXd::Constant(kFrames, 0.01 * l);  // links apart along x
      ps.link_poses.col(7 * l + 3).setOnes();
    }
    for (int k = 0; k < 26; ++k) {
      ps.sensor_positions.col(3 * k) = Eigen::VectorXd::Constant(kFrames, 0.2 + 0.01 * k);
      ps.sensor_normals.col(3 * k + 2).setConstant(-1);
    }
    poses->recordings.push_back(ps);
    HandForceSeries fs{"demo", time, Eigen::MatrixXd::Zero(kFrames, 26)};
    fs.force.col(0).setConstant(5);
    forces->recordings.push_back(fs);
    mesh->name = "lid";
    mesh->vertices = Eigen::Matrix3d::Identity() * 0.01;
    mesh->faces.resize(1, 3);
    mesh->faces << 0, 1, 2;
    projected->mesh_name = "lid";
    projected->vertices = mesh->vertices;
    VertexForceSeries v;
    v.demo_id = "demo";
    v.time = time;
    v.magnitude = Eigen::MatrixXd::Zero(kFrames, 3);
    v.magnitude(1, 2) = 4;
    projected->demos.push_back(v);
  }
  pipeline::testing::Inputs inputs() const {
    return {{"demonstrations", {demos}}, {"poses", {poses}}, {"forces", {forces}}, {"lid", {mesh}}, {"vertex_forces", {projected}}};
  }
};

Eigen::Vector3d position(const Eigen::MatrixXd& poses, Eigen::Index f) { return poses.row(f).head<3>().transpose(); }

}  // namespace

TEST(GloveViewer, TheSceneFollowsTheMotionCaptureAndTheGlove) {
  const Fixture fx;
  const HandModel hand = load_hand_model(hand_file());
  DemoSceneInputs in;
  in.demo = &fx.demos->demos[0];
  in.poses = &fx.poses->recordings[0];
  in.forces = &fx.forces->recordings[0];
  in.lid_forces = fx.projected.get();
  in.lid = fx.mesh.get();
  in.hand = &hand;
  const scene::Scene s = demo_scene(in);
  ASSERT_EQ(s.meshes.size(), 1u + 14 + 1) << "the palm, 14 phalanges, the lid";
  for (Eigen::Index f = 0; f < 3; ++f) {
    EXPECT_LT((position(s.meshes[0].poses, f) - fx.wrist[static_cast<size_t>(f)].translation()).norm(), 1e-12) << "palm, frame " << f;
    // Sensor 0's arrow starts where the wrist puts it and pushes 5 N along its turned normal.
    const Eigen::Vector3d origin = s.arrows[0].origins.row(f).head<3>().transpose();
    const Eigen::Vector3d push = s.arrows[0].vectors.row(f).head<3>().transpose();
    EXPECT_LT((origin - fx.wrist[static_cast<size_t>(f)] * Eigen::Vector3d(0.2, 0, 0)).norm(), 1e-12);
    EXPECT_LT((push - 5 * fx.wrist[static_cast<size_t>(f)].linear() * Eigen::Vector3d(0, 0, -1)).norm(), 1e-12);
    EXPECT_EQ(s.arrows[0].vectors.row(f).tail<75>().norm(), 0) << "the other sensors read nothing";
  }
  // The index's proximal phalanx (links 3 -> 4) runs 1 cm along the palm's x, turned with the wrist.
  const scene::Mesh& index_proximal = s.meshes[1 + 2];
  EXPECT_NEAR(index_proximal.vertices.col(2).maxCoeff(), 0.01, 1e-12);
  const Eigen::Quaterniond q(index_proximal.poses(1, 3), index_proximal.poses(1, 4), index_proximal.poses(1, 5), index_proximal.poses(1, 6));
  EXPECT_LT((q * Eigen::Vector3d::UnitZ() - fx.wrist[1].linear() * Eigen::Vector3d::UnitX()).norm(), 1e-9);
  const scene::Mesh& lid = s.meshes.back();
  EXPECT_LT((position(lid.poses, 1) - fx.lid[1].translation()).norm(), 1e-12);
  EXPECT_EQ(lid.poses.row(2), lid.poses.row(1)) << "the occluded lid holds its last tracked pose";
  EXPECT_EQ(lid.values(1, 2), 4) << "the projected forces colour the lid";
  ASSERT_EQ(s.segments.size(), 2u);
  EXPECT_EQ(s.segments[1].label, "twist");
}

TEST(GloveViewer, TheStageWritesThePageAndNamesBadInput) {
  Fixture fx;
  pipe_test::TempDir dir;
  Viewer stage;
  const auto r = pipeline::testing::run_stage(stage, fx.inputs(), {{"hand", hand_file()}}, 0, dir.path());
  const auto page = r.get<Path>("page");
  EXPECT_EQ(page->path, dir / "viewer.html");
  EXPECT_NE(io::read_file(page->path).find("demonstration demo"), std::string::npos);

  EXPECT_THROW(
      {
        try {
          pipeline::testing::run_stage(stage, fx.inputs(), {{"hand", hand_file()}, {"demo", "other"}});
        } catch (const Error& e) {
          EXPECT_NE(std::string(e.what()).find("no recording 'other'"), std::string::npos) << e.what();
          throw;
        }
      },
      Error);
  fx.demos->demos[0].mocap.bodies[0].valid.assign(3, false);
  try {
    pipeline::testing::run_stage(stage, fx.inputs(), {{"hand", hand_file()}});
    ADD_FAILURE() << "a wrist never tracked is refused";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("body 'wrist' is never tracked"), std::string::npos) << e.what();
  }
  fx.demos->demos[0].mocap.bodies[0].valid.assign(3, true);
  fx.projected->vertices = Eigen::MatrixX3d::Zero(5, 3);
  try {
    pipeline::testing::run_stage(stage, fx.inputs(), {{"hand", hand_file()}});
    ADD_FAILURE() << "a projection on another mesh is refused";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("input 'vertex_forces' is on mesh 'lid' of 5 vertices, input 'lid' has 3"), std::string::npos)
        << e.what();
  }
}
