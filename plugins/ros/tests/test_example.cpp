// The simulated demonstrator's output and a simulated Baxter trial recorded as bags and read
// back (pipelines/examples/ros.yaml): what the bag readers return equals what the CSV readers
// returned (the glove's forces calibrated, as the glove driver publishes them), and the mocap
// stages run on it.
#include <pipe/io.h>
#include <pipe/vocab/glove.h>
#include <pipe/vocab/mocap.h>

#include <gtest/gtest.h>

#include "ros_master.h"
#include "test_env.h"

namespace {

using namespace pipeline;

template <class Recording, class Read>
std::vector<Recording> read_recordings(const std::filesystem::path& dir, Read read) {
  std::vector<Recording> out;
  const nlohmann::json index = io::read_json(dir / "index.json");
  for (const auto& e : index.at("recordings")) out.push_back(read(dir, e));
  return out;
}

TEST(RosExample, SimulatedDemonstrationsAndTrialRoundTripThroughBags) {
  pipe_test::ros_loopback_environment();  // ROS_HOME in a temporary directory
  pipe_test::TempDir tmp;
  const auto example = pipe_test::source_dir() / "pipelines" / "examples" / "ros.yaml";
  const auto r = pipe_test::run_pipe("run " + example.string() + " --no-cache --out " + (tmp / "run").string(), tmp.path());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto out = tmp / "run" / "outputs";

  const auto csv_glove = read_recordings<GloveRecording>(out / "csv_glove" / "streams", vocab_io::read_glove_recording);
  const auto bag_glove = read_recordings<GloveRecording>(out / "glove" / "streams", vocab_io::read_glove_recording);
  const auto published = read_recordings<GloveRecording>(out / "csv_forces" / "firmware_streams", vocab_io::read_glove_recording);
  ASSERT_EQ(bag_glove.size(), 2u);
  ASSERT_EQ(csv_glove.size(), bag_glove.size());
  for (size_t i = 0; i < csv_glove.size(); ++i) {
    const GloveRecording &a = csv_glove[i], &b = bag_glove[i];
    EXPECT_EQ(b.id, a.id);
    EXPECT_EQ(b.info, a.info);
    // Resampled at the simulator's 40 Hz on the bag's receive times: the frames as written.
    ASSERT_EQ(b.time.size(), a.time.size());
    // Bag times are whole nanoseconds: a tick falls up to 1 ns beside its frame, and slerps that
    // far towards the next one (a quaternion of a turning hand moves well under 1e-7 in that time).
    EXPECT_LT((b.time - a.time).cwiseAbs().maxCoeff(), 2e-9);
    EXPECT_LT((b.quaternions - a.quaternions).cwiseAbs().maxCoeff(), 1e-7);
    // The firmware law's output, as glove.calibrate made it from the demonstrator's volts.
    EXPECT_EQ(b.force_unit, ForceUnit::firmware);
    ASSERT_EQ(published.at(i).id, a.id);
    const Eigen::MatrixXd& law = published[i].voltages;
    ASSERT_EQ(b.voltages.rows(), law.rows());
    EXPECT_GT(law.maxCoeff(), 100.0);
    EXPECT_LT((b.voltages - law).cwiseAbs().maxCoeff(), 6e-8 * law.cwiseAbs().maxCoeff());  // float32 on the wire
    ASSERT_EQ(b.segments.size(), a.segments.size());
    for (size_t s = 0; s < a.segments.size(); ++s) {
      EXPECT_EQ(b.segments[s].action, a.segments[s].action);
      EXPECT_NEAR(b.segments[s].t_begin, a.segments[s].t_begin, 2e-9);
      EXPECT_NEAR(b.segments[s].t_end, a.segments[s].t_end, 2e-9);
    }
  }

  // The CSV side is read without gap filling, so the bags hold the raw occlusions; the bag
  // reader fills gaps up to 0.1 s. Every frame with a valid body comes back, valid poses equal.
  const auto csv_vicon = read_recordings<MocapRecording>(out / "csv_vicon" / "recordings", vocab_io::read_mocap_recording);
  const auto bag_vicon = read_recordings<MocapRecording>(out / "vicon" / "recordings", vocab_io::read_mocap_recording);
  ASSERT_EQ(bag_vicon.size(), csv_vicon.size());
  size_t compared = 0;
  for (size_t i = 0; i < csv_vicon.size(); ++i) {
    const MocapRecording &a = csv_vicon[i], &b = bag_vicon[i];
    EXPECT_EQ(b.id, a.id);
    Eigen::Index j = 0;
    for (Eigen::Index k = 0; k < a.time.size(); ++k) {
      bool any = false;
      for (const auto& body : a.bodies) any = any || body.valid[static_cast<size_t>(k)];
      if (!any) continue;
      ASSERT_LT(j, b.time.size());
      ASSERT_NEAR(b.time(j), a.time(k), 1e-8) << a.id << " frame " << k;
      for (const auto& body : a.bodies) {
        if (!body.valid[static_cast<size_t>(k)]) continue;
        const RigidBodyTrack& other = b.body(body.name);
        EXPECT_TRUE(other.valid[static_cast<size_t>(j)]);
        EXPECT_EQ(other.position.row(j), body.position.row(k)) << body.name;
        EXPECT_EQ(other.orientation.row(j), body.orientation.row(k)) << body.name;
        ++compared;
      }
      ++j;
    }
  }
  EXPECT_GT(compared, 1000u);

  // The trial's sensor log as the original recorder's rows, and its action instances.
  const Table log = io::read_csv(out / "trial" / "log.csv");
  const Table back = io::read_csv(out / "robot_samples" / "log.csv");
  ASSERT_EQ(back.rows(), log.rows());
  for (const char* c : {"time", "Fx", "Fz", "Tz", "gripper"})
    for (size_t k = 0; k < log.rows(); ++k) ASSERT_NEAR(back.numbers(c)[k], log.numbers(c)[k], 1e-9) << c << " row " << k;
  EXPECT_EQ(back.strings("action"), log.strings("action"));
  const Table samples = io::read_csv(out / "robot_samples" / "samples.csv");
  EXPECT_EQ(samples.strings("action").front(), "approach");
  EXPECT_EQ(samples.strings("next_action").back(), "end");

  // Downstream stages ran on the bag readers' output.
  EXPECT_TRUE(std::filesystem::exists(out / "states"));
}

}  // namespace
