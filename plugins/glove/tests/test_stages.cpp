// The glove stages run as the engine runs them, and the example pipeline end to end.
#include "stages/glove_stages.h"

#include <pipe/testing.h>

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
