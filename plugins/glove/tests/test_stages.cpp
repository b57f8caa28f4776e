// The glove stages run as the engine runs them, and the example pipeline end to end.
#include "stages/glove_stages.h"

#include <pipe/testing.h>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <test_env.h>

#include <fstream>

using namespace pipeline::glove;
namespace testing_ = pipeline::testing;

namespace {

std::string data(const std::string& rel) { return (pipe_test::openbottle_dir() / rel).string(); }

}  // namespace

TEST(GloveStages, ReadWindowsOfTheRealDirectory) {
  ReadWindows stage;
  const auto r = testing_::run_stage(stage, {}, {{"path", data("human")}});
  const auto w = r.get<pipeline::HumanWindows>("windows");
  EXPECT_EQ(w->pairs(), 578);
  EXPECT_EQ(w->pre.cols(), 159);
  EXPECT_THROW(testing_::run_stage(stage, {}, {}), pipeline::Error);  // `path` is required
}

TEST(GloveStages, FitCalibrationFromWeights) {
  auto t = std::make_shared<pipeline::Table>();
  std::vector<double> kg, volts;
  for (double w : {0.1, 0.2, 0.3, 0.5, 0.8, 1.0, 1.5, 2.0}) {
    kg.push_back(w);
    volts.push_back(std::exp(w / 0.569) / 44.98);  // the thesis' logarithmic sensor
  }
  t->add("weight", kg).add("voltage", volts);
  FitCalibration stage;
  const auto r = testing_::run_stage(stage, {{"samples", {t}}}, {{"law", "logarithmic"}});
  const auto fit = r.get<pipeline::Json>("fit")->json;
  EXPECT_NEAR(fit["coefficients"]["a"].get<double>(), 0.569 * 9.80665, 1e-9);
  EXPECT_NEAR(fit["coefficients"]["b"].get<double>(), 44.98, 1e-6);
  EXPECT_NEAR(fit["r_squared"].get<double>(), 1.0, 1e-12);
  EXPECT_EQ(r.get<pipeline::Table>("curve")->rows(), 8u);
}

TEST(GloveStages, SimulateWritesWhatReadStreamReadsAndHandPoseStartsFlat) {
  pipe_test::TempDir dir;
  Simulate sim;
  const nlohmann::json params = {{"bottles", {"bottle2"}}, {"trials", 1}, {"hand", data("glove/hand.yaml")},
                                 {"calibration", data("glove/calibration.yaml")}, {"bottles_file", data("bottles.yaml")},
                                 {"output_dir", dir.path().string()}};
  const auto a = testing_::run_stage(sim, {}, params, 3);
  const auto b = testing_::run_stage(sim, {}, params, 3);
  const auto summary = a.get<pipeline::Table>("summary");
  ASSERT_EQ(summary->rows(), 1u);
  EXPECT_EQ(summary->numbers("opened")[0], 1.0);
  EXPECT_EQ(summary->numbers("lid_turns"), b.get<pipeline::Table>("summary")->numbers("lid_turns"));
  EXPECT_TRUE(std::filesystem::exists(dir / "bottle2_pinch_twist_00.vicon.csv"));

  ReadStream read;
  const auto s = testing_::run_stage(read, {{"directory", {a.get<pipeline::Path>("directory")}}});
  const auto streams = s.get<pipeline::GloveStreams>("streams");
  ASSERT_EQ(streams->recordings.size(), 1u);
  EXPECT_EQ(streams->recordings[0].info["strategy"], "pinch_twist");
  EXPECT_EQ(streams->recordings[0].segments[1].action, "pinch");

  HandPoseStage pose;
  const auto p = testing_::run_stage(pose, {{"streams", {streams}}}, {{"hand", data("glove/hand.yaml")}});
  const auto& series = p.get<pipeline::HandPoses>("poses")->recordings[0];
  EXPECT_LT(series.joint_angles.row(0).cwiseAbs().maxCoeff(), 1e-9);  // the calibration pose itself
  // During the pinch the index finger is flexed (about 50 degrees at the MCP).
  const Eigen::Index mid = static_cast<Eigen::Index>(streams->recordings[0].segments[2].t_begin * 40);
  EXPECT_GT(series.joint_angles(mid, 4), 0.6);

  Calibrate cal;
  const auto c = testing_::run_stage(cal, {{"streams", {streams}}}, {{"calibration", data("glove/calibration.yaml")}});
  EXPECT_GT(c.get<pipeline::HandForces>("forces")->recordings[0].force.maxCoeff(), 5.0);
  EXPECT_TRUE(c.warnings.empty()) << "the firmware's law states no fit range";

  // The thesis' logarithmic law read on the glove's divider voltages: every unloaded sensor reads
  // about 21 N, above the 2 kg it was fitted up to; the stage says so, naming each sensor.
  const auto log_law = testing_::run_stage(cal, {{"streams", {streams}}},
                                           {{"calibration", data("glove/calibration.yaml")}, {"law", "logarithmic"}});
  ASSERT_EQ(log_law.warnings.size(), 1u);
  EXPECT_NE(log_law.warnings[0].find("fitted on 0.981-19.6 N"), std::string::npos) << log_law.warnings[0];
  EXPECT_NE(log_law.warnings[0].find("thumb_proximal"), std::string::npos) << log_law.warnings[0];
  EXPECT_NE(log_law.warnings[0].find("frame 0,"), std::string::npos) << log_law.warnings[0];
  EXPECT_THROW(testing_::run_stage(cal, {{"streams", {streams}}},
                                   {{"calibration", data("glove/calibration.yaml")}, {"law", "logarithmic"},
                                    {"outside_fit", "refuse"}}),
               pipeline::Error);
}

TEST(GloveStages, CalibrateDoesNotApplyTheFirmwareLawTwice) {
  // The glove driver's bags hold the firmware law's output already (ros.read_glove marks them):
  // 544 in the law's unit (grams-force) is 5.33 N, not the law applied to 544 "volts".
  auto streams = std::make_shared<pipeline::GloveStreams>();
  pipeline::GloveRecording r;
  r.id = "driver_bag";
  r.time = Eigen::VectorXd::LinSpaced(3, 0.0, 0.04);
  r.quaternions = Eigen::MatrixXd::Zero(3, 60);
  r.voltages = Eigen::MatrixXd::Constant(3, 26, 544.0);
  r.force_unit = pipeline::ForceUnit::firmware;
  streams->recordings = {r};
  Calibrate cal;
  const auto c = testing_::run_stage(cal, {{"streams", {streams}}},
                                     {{"calibration", data("glove/calibration.yaml")}, {"firmware_quirk", true}});
  const auto forces = c.get<pipeline::HandForces>("forces");
  EXPECT_EQ(forces->law, "exponential");
  EXPECT_LT((forces->recordings.at(0).force.array() - 544.0 * 9.80665 / 1000).abs().maxCoeff(), 1e-12);
  EXPECT_EQ(forces->recordings.at(0).time, r.time);
  EXPECT_EQ(c.get<pipeline::GloveStreams>("firmware_streams")->recordings.at(0).voltages, r.voltages);

  auto volts = std::make_shared<pipeline::GloveStreams>(*streams);
  volts->recordings[0].force_unit = pipeline::ForceUnit::volts;
  volts->recordings[0].voltages.setConstant(2.0);
  const auto v = testing_::run_stage(cal, {{"streams", {volts}}},
                                     {{"calibration", data("glove/calibration.yaml")}, {"firmware_quirk", true}});
  // What the driver would publish for these volts, read back through this stage, is what the
  // stage makes of the volts themselves.
  const auto published = v.get<pipeline::GloveStreams>("firmware_streams");
  EXPECT_EQ(published->recordings.at(0).force_unit, pipeline::ForceUnit::firmware);
  const auto again = testing_::run_stage(cal, {{"streams", {published}}}, {{"calibration", data("glove/calibration.yaml")}});
  const Eigen::MatrixXd& direct = v.get<pipeline::HandForces>("forces")->recordings.at(0).force;
  EXPECT_GT(direct.maxCoeff(), 1.0);
  EXPECT_LT((again.get<pipeline::HandForces>("forces")->recordings.at(0).force - direct).cwiseAbs().maxCoeff(), 1e-9);

  for (const char* law : {"logarithmic", "power"}) {
    try {
      testing_::run_stage(cal, {{"streams", {streams}}}, {{"calibration", data("glove/calibration.yaml")}, {"law", law}});
      ADD_FAILURE() << "the firmware law's output calibrated again with the " << law << " law";
    } catch (const pipeline::Error& e) {
      EXPECT_NE(std::string(e.what()).find("recording 'driver_bag' is already calibrated"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(law), std::string::npos) << e.what();
    }
  }
}

namespace {

// A 4 cm cube centred on its frame's origin, faces outward.
std::shared_ptr<pipeline::TriangleMesh> cube() {
  auto m = std::make_shared<pipeline::TriangleMesh>();
  m->name = "cube";
  m->vertices.resize(8, 3);
  for (int i = 0; i < 8; ++i) m->vertices.row(i) << (i & 4 ? 0.02 : -0.02), (i & 2 ? 0.02 : -0.02), (i & 1 ? 0.02 : -0.02);
  const int quads[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
  m->faces.resize(12, 3);
  for (int q = 0; q < 6; ++q)
    for (int t = 0; t < 2; ++t) {
      Eigen::Vector3i f(quads[q][0], quads[q][1 + t], quads[q][2 + t]);
      const Eigen::Vector3d a = m->vertices.row(f[0]), b = m->vertices.row(f[1]), c = m->vertices.row(f[2]);
      if ((b - a).cross(c - a).dot(a + b + c) < 0) std::swap(f[1], f[2]);
      m->faces.row(2 * q + t) = f.transpose();
    }
  return m;
}

Eigen::Isometry3d pose(const Eigen::Vector3d& t, const Eigen::AngleAxisd& r) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.translate(t);
  p.rotate(r);
  return p;
}

std::vector<double> as_param(const Eigen::Isometry3d& p) {
  const Eigen::Quaterniond q(p.linear());
  return {p.translation().x(), p.translation().y(), p.translation().z(), q.x(), q.y(), q.z(), q.w()};
}

// Glove.project_forces on three frames of one sensor pressing 5 N down near a corner of the
// cube, with the wrist and lid bodies tracked at the given world poses.
Eigen::MatrixXd projected(const Eigen::Isometry3d& wrist_body, const Eigen::Isometry3d& lid_body, const nlohmann::json& params) {
  const int frames = 3;
  const Eigen::VectorXd time = Eigen::VectorXd::LinSpaced(frames, 0, 0.05);
  auto forces = std::make_shared<pipeline::HandForces>();
  forces->law = "exponential";
  forces->recordings.push_back({"demo", time, Eigen::MatrixXd::Zero(frames, 26)});
  forces->recordings[0].force.col(0).setConstant(5.0);
  auto poses = std::make_shared<pipeline::HandPoses>();
  pipeline::HandPoseSeries ps;
  ps.id = "demo";
  ps.time = time;
  ps.joint_angles = Eigen::MatrixXd::Zero(frames, 19);
  ps.link_poses = Eigen::MatrixXd::Zero(frames, 105);
  ps.sensor_positions = Eigen::MatrixXd::Constant(frames, 78, 10.0);  // every other sensor far away
  ps.sensor_positions.leftCols(3).setZero();                          // sensor 0 at the palm's origin
  ps.sensor_normals = Eigen::MatrixXd::Zero(frames, 78);
  for (int k = 0; k < 26; ++k) ps.sensor_normals.col(3 * k + 2).setConstant(-1.0);  // pressing along -z of the palm
  poses->recordings.push_back(ps);
  auto demos = std::make_shared<pipeline::Demonstrations>();
  pipeline::Demonstration d;
  d.id = "demo";
  d.glove.id = "demo";
  d.glove.time = time;
  d.mocap.id = "demo";
  d.mocap.time = time;
  for (const auto& [name, p] : {std::pair{"wrist", wrist_body}, std::pair{"lid", lid_body}}) {
    pipeline::RigidBodyTrack b;
    b.name = name;
    b.position = p.translation().transpose().replicate(frames, 1);
    const Eigen::Quaterniond q(p.linear());
    b.orientation = Eigen::RowVector4d(q.w(), q.x(), q.y(), q.z()).replicate(frames, 1);
    b.valid.assign(frames, true);
    d.mocap.bodies.push_back(b);
  }
  demos->demos.push_back(d);
  ProjectForces stage;
  const auto r = testing_::run_stage(
      stage, {{"forces", {forces}}, {"poses", {poses}}, {"demonstrations", {demos}}, {"mesh", {cube()}}}, params);
  return r.get<pipeline::VertexForces>("vertex_forces")->demos[0].magnitude;
}

}  // namespace

// Issue 17, item 4: the Vicon bodies need not sit where the palm IMU and the mesh have their
// frames; given where they sit, the projection is the same as when they coincide.
TEST(GloveStages, ProjectionTakesTheTrackedBodiesIntoThePalmAndMeshFrames) {
  // The palm 3 mm above the cube's top, near a corner, turned 40 degrees about its normal.
  const Eigen::Isometry3d palm = pose({0.017, 0.017, 0.023}, Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()));
  const Eigen::MatrixXd reference = projected(palm, Eigen::Isometry3d::Identity(), nlohmann::json::object());
  ASSERT_NEAR(reference.row(0).sum(), 5.0, 1e-9) << "the sensor presses on the cube";

  // A wrist body 3 cm behind the palm, turned 90 degrees: Vicon reports palm * wrist_in_palm.
  const Eigen::Isometry3d wrist_in_palm = pose({0, 0, 0.03}, Eigen::AngleAxisd(1.5707963267948966, Eigen::Vector3d::UnitZ()));
  const Eigen::MatrixXd moved_wrist = projected(palm * wrist_in_palm, Eigen::Isometry3d::Identity(),
                                                {{"wrist_body_in_palm", as_param(wrist_in_palm)}});
  EXPECT_LT((moved_wrist - reference).cwiseAbs().maxCoeff(), 1e-9);
  // Taken for the palm, that body puts the sensor 3 cm off the cube: nothing is projected.
  EXPECT_NEAR(projected(palm * wrist_in_palm, Eigen::Isometry3d::Identity(), nlohmann::json::object()).sum(), 0.0, 1e-12);

  // A lid body whose frame is not the mesh's: the mesh sits at mesh_in_object in the body's
  // frame, so the body's world pose is the mesh's times its inverse.
  const Eigen::Isometry3d mesh_in_lid = pose({0.01, 0, -0.05}, Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX()));
  const Eigen::MatrixXd moved_lid = projected(palm, mesh_in_lid.inverse(), {{"mesh_in_object", as_param(mesh_in_lid)}});
  EXPECT_LT((moved_lid - reference).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(projected(palm, mesh_in_lid.inverse(), nlohmann::json::object()).sum(), 0.0, 1e-12);

  EXPECT_THROW(projected(palm, Eigen::Isometry3d::Identity(), {{"mesh_in_object", std::vector<double>{0, 0, 0, 0, 0, 2, 1}}}),
               pipeline::Error);
}

TEST(GloveStages, BadStreamsAreErrorsNamingLineAndColumn) {
  pipe_test::TempDir dir;
  Simulate sim;
  testing_::run_stage(sim, {},
                      {{"bottles", {"bottle5"}}, {"trials", 1}, {"hand", data("glove/hand.yaml")},
                       {"calibration", data("glove/calibration.yaml")}, {"bottles_file", data("bottles.yaml")},
                       {"output_dir", dir.path().string()}},
                      1);
  const auto file = dir / "bottle5_twist_00.glove.csv";
  std::string text;
  {
    std::ifstream in(file);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  auto line_start = [&](int line) {
    size_t p = 0;
    for (int i = 1; i < line; ++i) p = text.find('\n', p) + 1;
    return p;
  };
  auto expect_error = [&](const std::string& bad, const std::string& expected) {
    std::ofstream(file) << bad;
    ReadStream read;
    try {
      testing_::run_stage(read, {}, {{"path", file.string()}});
      ADD_FAILURE() << "no error for " << expected;
    } catch (const pipeline::Error& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  // Line 4's time set back to 0: timestamps going backwards.
  std::string back = text;
  const size_t l4 = line_start(4);
  back.replace(l4, back.find(',', l4) - l4, "0");
  expect_error(back, "line 4: time 0");
  // A NaN voltage on line 3.
  std::string nan = text;
  const size_t l3_end = nan.find('\n', line_start(3));
  nan.replace(nan.rfind(',', l3_end) + 1, l3_end - nan.rfind(',', l3_end) - 1, "nan");
  expect_error(nan, "line 3: column 'palm_3_3_v' is nan");
  // A missing column.
  std::string header_cut = text;
  header_cut.replace(0, text.find(',') + 1, "");
  expect_error(header_cut, "bottle5_twist_00.glove.csv");
}

TEST(GloveStages, ExamplePipelineRunsEndToEnd) {
  pipe_test::TempDir dir;
  const auto result = pipe_test::run_pipe("run '" + (pipe_test::source_dir() / "pipelines/examples/demonstrations.yaml").string() +
                                          "' --no-cache -j 1 --out '" + (dir / "run").string() +
                                          "' --set simulate.trials=1");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  bool found = false;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir.path()))
    found = found || e.path().filename() == "forces_and_lid_angle.svg";
  EXPECT_TRUE(found) << result.output;
}
