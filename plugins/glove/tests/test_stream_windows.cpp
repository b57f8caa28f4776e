// Windows built from streams (glove.windows) against the real openbottle/human windows: a stream
// rebuilt from a real window pair must give that pair back, column for column.
#include "mat_windows.h"
#include "stream_windows.h"

#include <pipe/error.h>
#include <pipe/testing.h>

#include <gtest/gtest.h>
#include <test_env.h>

using namespace pipeline;
using namespace pipeline::glove;

namespace {

Eigen::Isometry3d frame_pose(const Eigen::VectorXd& row, int frame) {
  const Eigen::Matrix<double, 7, 1> v = row.segment<7>(7 * frame);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translate(v.head<3>());
  t.rotate(Eigen::Quaterniond(v(6), v(3), v(4), v(5)).normalized());
  return t;
}

// The row with every quaternion's sign chosen so that qw >= 0, as glove.windows writes them.
Eigen::VectorXd canonical(Eigen::VectorXd row) {
  for (int f = 0; f < 19; ++f)
    if (row(7 * f + 6) < 0) row.segment<4>(7 * f + 3) *= -1;
  return row;
}

void put_track(RigidBodyTrack& t, Eigen::Index f, const Eigen::Isometry3d& pose) {
  t.position.row(f) = pose.translation().transpose();
  const Eigen::Quaterniond q(pose.linear());
  t.orientation.row(f) << q.w(), q.x(), q.y(), q.z();
}

// Three frames on one clock: the pre row at 0 s, the post row at 1 s (the last frame of the
// segment [0, 2)), and a frame that starts the next segment.
struct RebuiltStreams {
  Demonstrations demonstrations;
  HandPoses poses;
  HandForces forces;
  StreamWindowOptions options;
};

RebuiltStreams rebuild(const Eigen::VectorXd& pre, const Eigen::VectorXd& post, const std::string& action) {
  RebuiltStreams r;
  r.options.wrist_body_in_palm = frame_pose(pre, 3);
  Demonstration d;
  d.id = "rebuilt";
  d.glove.time = Eigen::Vector3d(0, 1, 2);
  d.mocap.time = d.glove.time;
  HandPoseSeries ps;
  HandForceSeries fs;
  ps.id = fs.id = d.id;
  ps.time = fs.time = d.glove.time;
  ps.link_poses.resize(3, 105);
  fs.force.resize(3, 26);
  for (const char* name : {"wrist", "bottle", "lid"}) {
    RigidBodyTrack t;
    t.name = name;
    t.position.resize(3, 3);
    t.orientation.resize(3, 4);
    t.valid.assign(3, true);
    d.mocap.bodies.push_back(t);
  }
  const Eigen::VectorXd rows[3] = {pre, post, post};
  for (Eigen::Index f = 0; f < 3; ++f) {
    const Eigen::VectorXd& row = rows[f];
    const Eigen::Isometry3d palm = frame_pose(row, 0);
    put_track(d.mocap.bodies[0], f, palm * r.options.wrist_body_in_palm);
    put_track(d.mocap.bodies[1], f, palm * frame_pose(row, 1));
    put_track(d.mocap.bodies[2], f, palm * frame_pose(row, 2));
    for (int l = 0; l < 15; ++l) {
      const Eigen::Matrix<double, 7, 1> v = row.segment<7>(7 * (4 + l));
      ps.link_poses.row(f).segment<7>(7 * l) << v(0), v(1), v(2), v(6), v(3), v(4), v(5);
    }
    fs.force.row(f) = row.tail(26).transpose() / r.options.force_scale;
  }
  d.segments = {{action, 0.0, 2.0}, {"neutral", 2.0, 3.0}};
  r.demonstrations.demos.push_back(d);
  r.poses.recordings.push_back(ps);
  r.forces.recordings.push_back(fs);
  return r;
}

TEST(StreamWindows, RealWindowPairsRebuiltFromStreamsComeBackColumnForColumn) {
  const HumanWindows real = read_window_file(pipe_test::openbottle_dir() / "human" / "twist_windows.mat");
  ASSERT_GE(real.pairs(), 10);
  for (Eigen::Index i = 0; i < 10; ++i) {
    const Eigen::VectorXd pre = real.pre.row(i).transpose(), post = real.post.row(i).transpose();
    const RebuiltStreams s = rebuild(pre, post, "twist");
    const HumanWindows w = stream_windows(s.demonstrations, s.poses, s.forces, s.options);
    ASSERT_EQ(w.pairs(), 2);
    // The files' quaternions are unit to within 7e-7; ours are normalised.
    EXPECT_LT((w.pre.row(0).transpose() - canonical(pre)).cwiseAbs().maxCoeff(), 1e-6) << "pair " << i;
    // Frame 3 is fixed in the recordings only to within degrees, and one transform here.
    Eigen::VectorXd got = w.post.row(0).transpose(), want = canonical(post);
    got.segment<7>(21).setZero();
    want.segment<7>(21).setZero();
    EXPECT_LT((got - want).cwiseAbs().maxCoeff(), 1e-6) << "pair " << i;
    EXPECT_EQ(w.action(0), human_action_index("twist"));
    EXPECT_EQ(w.next_action(0), human_action_index("neutral"));
    EXPECT_EQ(w.next_action(1), 0) << "the last segment is followed by 'end'";
    EXPECT_EQ(w.post_frame(0), 1) << "the last frame before the segment's end";
    EXPECT_EQ(w.demonstration, (std::vector<std::string>{"rebuilt", "rebuilt"}));
  }
}

// What the layout's reading rests on, checked on the recordings: frame 4 is the palm in its own
// frame; frames 1 and 2 are the bottle and the lid (a pull takes the lid off the bottle, a twist
// turns it against the bottle); frame 3 hardly moves.
TEST(StreamWindows, TheLayoutIsTheRecordingsOne) {
  const auto human = pipe_test::openbottle_dir() / "human";
  const HumanWindows pull = read_window_file(human / "pull_windows.mat");
  const HumanWindows twist = read_window_file(human / "twist_windows.mat");
  const Eigen::Matrix<double, 7, 1> identity = (Eigen::Matrix<double, 7, 1>() << 0, 0, 0, 0, 0, 0, 1).finished();
  EXPECT_LT((pull.pre.row(0).segment<7>(28).transpose() - identity).norm(), 1e-9);
  auto separation = [](const Eigen::VectorXd& row) {
    return (frame_pose(row, 2).translation() - frame_pose(row, 1).translation()).norm();
  };
  auto lid_turn = [](const Eigen::VectorXd& pre, const Eigen::VectorXd& post) {
    const Eigen::Matrix3d before = frame_pose(pre, 1).linear().transpose() * frame_pose(pre, 2).linear();
    const Eigen::Matrix3d after = frame_pose(post, 1).linear().transpose() * frame_pose(post, 2).linear();
    return Eigen::AngleAxisd(before.transpose() * after).angle();
  };
  int pulled_off = 0, turned = 0, frame3_still = 0;
  for (Eigen::Index i = 0; i < pull.pairs(); ++i)
    pulled_off += separation(pull.post.row(i).transpose()) - separation(pull.pre.row(i).transpose()) > 0.05;
  for (Eigen::Index i = 0; i < twist.pairs(); ++i) {
    turned += lid_turn(twist.pre.row(i).transpose(), twist.post.row(i).transpose()) > 0.5;
    frame3_still += Eigen::AngleAxisd(frame_pose(twist.pre.row(i).transpose(), 3).linear().transpose() *
                                      frame_pose(twist.post.row(i).transpose(), 3).linear())
                        .angle() < 0.1;
  }
  EXPECT_GT(pulled_off, pull.pairs() / 2) << "most pulls take the lid 5 cm or more off the bottle";
  EXPECT_GT(turned, twist.pairs() / 2) << "most twists turn the lid against the bottle by 30 degrees or more";
  EXPECT_GT(frame3_still, twist.pairs() * 9 / 10) << "frame 3 stays within 6 degrees across a twist";
}

TEST(StreamWindows, BadSegmentsAndUntrackedBodiesAreNamed) {
  const HumanWindows real = read_window_file(pipe_test::openbottle_dir() / "human" / "twist_windows.mat");
  const Eigen::VectorXd row = real.pre.row(0).transpose();
  auto message = [](RebuiltStreams s) {
    try {
      stream_windows(s.demonstrations, s.poses, s.forces, s.options);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  RebuiltStreams unknown = rebuild(row, row, "wave");
  EXPECT_NE(message(unknown).find("'wave' is not an action"), std::string::npos) << message(unknown);
  RebuiltStreams empty = rebuild(row, row, "twist");
  empty.demonstrations.demos[0].segments[0] = {"twist", 0.2, 0.4};
  EXPECT_NE(message(empty).find("holds no glove frame"), std::string::npos) << message(empty);
  RebuiltStreams untracked = rebuild(row, row, "twist");
  untracked.demonstrations.demos[0].mocap.bodies[2].valid = {false, false, false};
  EXPECT_NE(message(untracked).find("body 'lid' is untracked"), std::string::npos) << message(untracked);
  RebuiltStreams unsegmented = rebuild(row, row, "twist");
  unsegmented.demonstrations.demos[0].segments.clear();
  EXPECT_NE(message(unsegmented).find("has no action segments"), std::string::npos) << message(unsegmented);
}

TEST(StreamWindows, TheDemonstrationOfEachPairSurvivesTheCodec) {
  const HumanWindows real = read_window_file(pipe_test::openbottle_dir() / "human" / "twist_windows.mat");
  const RebuiltStreams s = rebuild(real.pre.row(0).transpose(), real.post.row(0).transpose(), "twist");
  const HumanWindows w = stream_windows(s.demonstrations, s.poses, s.forces, s.options);
  const auto dir = std::filesystem::temp_directory_path() / "pipe_stream_windows_codec";
  std::filesystem::remove_all(dir);
  const auto back = pipeline::testing::round_trip(w, dir);
  EXPECT_EQ(back->demonstration, w.demonstration);
  EXPECT_TRUE(back->pre.isApprox(w.pre));
  EXPECT_TRUE(pipeline::testing::round_trip(real, dir / "real")->demonstration.empty()) << "the .mat windows name none";
  std::filesystem::remove_all(dir);
}

}  // namespace
