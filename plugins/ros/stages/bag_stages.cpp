#include "stages.h"

#include "glove_bag.h"
#include "robot_bag.h"
#include "vicon_bag.h"

#include <algorithm>
#include <map>
#include <functional>
#include <set>

namespace pipeline::rosbridge {

std::vector<std::filesystem::path> BagReaderStage::files(const Context& ctx) const {
  const std::filesystem::path p = ctx.has(bags) ? ctx.get(bags)->path : ctx.param(path);
  if (p.empty()) throw Error(fmt::format("{}: give `path` or connect `bags`", spec().name));
  return list_bags(p);
}

ReadGlove::ReadGlove()
    : BagReaderStage("ros.read_glove",
                     "Reads tactile-glove recordings from ROS 1 bags as the glove's driver leaves them, one recording per "
                     "bag: the forces (fsr_glove/glove: 9 segments of float32[4], the 26 sensors through the firmware law, "
                     "marked so that glove.calibrate does not apply it again) and the 15 IMU orientations (an unstamped geometry_msgs/PoseArray, or one sensor_msgs/Imu "
                     "topic per IMU), two unsynchronised streams resampled onto one clock; the segmentation from the status "
                     "topic and the header from the info topic when the bag has them. The same GloveStreams as "
                     "glove.read_stream.") {}

void ReadGlove::run(Context& ctx) const {
  GloveBagOptions o;
  o.topics.force = ctx.param(force_topic);
  o.topics.imu = ctx.param(imu_topic);
  o.topics.imus = ctx.param(imu_topics);
  o.topics.status = ctx.param(status_topic);
  o.topics.info = ctx.param(info_topic);
  o.time_origin = ctx.param(time_origin);
  o.clock = parse_bag_clock(ctx.param(clock));
  o.resampling = {ctx.param(rate), parse_interpolation(ctx.param(method)), ctx.param(max_gap)};
  GloveStreams out;
  std::vector<std::string> ids;
  std::vector<double> frames, dropped, force_rate, imu_rate, skew_mean, skew_max;
  for (const auto& file : files(ctx)) {
    ctx.check_cancelled();
    GloveBagRead r = read_glove_bag(file, o);
    const ResampleReport& q = r.resampling;
    // Per-IMU topics: the slowest of them.
    const double imu = *std::min_element(q.input_rate.begin() + 1, q.input_rate.end());
    ctx.log().info("{}: {} frames at {} Hz from forces at {:.1f} Hz and orientations at {:.1f} Hz; skew mean {:.1f} ms, "
                   "max {:.1f} ms",
                   file.filename().string(), r.recording.time.size(), o.resampling.rate, q.input_rate[0], imu,
                   1e3 * q.skew_mean, 1e3 * q.skew_max);
    if (q.dropped > 0)
      ctx.log().warn("{}: {} of {} ticks fell into gaps longer than {} s and were dropped", file.string(), q.dropped, q.ticks,
                     o.resampling.max_gap);
    ids.push_back(r.recording.id);
    frames.push_back(static_cast<double>(r.recording.time.size()));
    dropped.push_back(static_cast<double>(q.dropped));
    force_rate.push_back(q.input_rate[0]);
    imu_rate.push_back(imu);
    skew_mean.push_back(q.skew_mean);
    skew_max.push_back(q.skew_max);
    out.recordings.push_back(std::move(r.recording));
  }
  ctx.log().info("{} glove recordings", out.recordings.size());
  Table t;
  t.add("recording", ids)
      .add("frames", frames)
      .add("dropped", dropped)
      .add("force_rate", force_rate)
      .add("imu_rate", imu_rate)
      .add("skew_mean", skew_mean)
      .add("skew_max", skew_max);
  ctx.set(streams, std::move(out));
  ctx.set(resampling, std::move(t));
}

ReadVicon::ReadVicon()
    : BagReaderStage("ros.read_vicon",
                     "Reads Vicon rigid bodies from ROS 1 bags as vicon_bridge publishes them (geometry_msgs/"
                     "TransformStamped on <prefix>/<subject>/<segment>, nothing while occluded; or the same transforms "
                     "broadcast on tf), one recording per bag; the frames are the union of the bodies' stamps, occlusions "
                     "up to max_gap are filled by lerp and slerp. The same MocapRecordings as mocap.read_vicon.") {}

void ReadVicon::run(Context& ctx) const {
  ViconBagOptions o;
  o.prefix = ctx.param(prefix);
  o.tf_topic = ctx.param(tf_topic);
  o.source = parse_vicon_source(ctx.param(source));
  o.bodies = ctx.param(bodies);
  o.time_origin = ctx.param(time_origin);
  o.max_gap = ctx.param(max_gap);
  MocapRecordings out;
  for (const auto& file : files(ctx)) {
    ctx.check_cancelled();
    out.recordings.push_back(read_vicon_bag(file, o));
  }
  ctx.log().info("{} mocap recordings", out.recordings.size());
  ctx.set(recordings, std::move(out));
}

ReadRobot::ReadRobot()
    : BagReaderStage("ros.read_robot",
                     "Reads Baxter execution recordings from ROS 1 bags, one trial per bag, the way the original recorder "
                     "made its CSV rows: one row per wrist-wrench message once a wrench, a gripper reading (a joint of "
                     "the joint states, 0..255) and an action label (std_msgs/String, published when an action starts) "
                     "have been heard. Then cuts each trial into action instances exactly as nn.read_robot does, so it "
                     "swaps in for that stage.") {}

namespace {
RobotTopics robot_topics(const std::string& side, const std::string& wrench, const std::string& joints,
                         const std::string& status, const std::string& gripper) {
  RobotTopics t;
  t.side = side;
  t.wrench = wrench;
  t.joint_states = joints;
  t.status = status;
  t.gripper_joint = gripper;
  return t;
}
}  // namespace

void ReadRobot::run(Context& ctx) const {
  const RobotTopics t = robot_topics("", ctx.param(wrench_topic), ctx.param(joint_states_topic), ctx.param(status_topic),
                                     ctx.param(gripper_joint));
  std::vector<std::pair<std::string, RobotLog>> trials;
  for (const auto& file : files(ctx)) {
    ctx.check_cancelled();
    trials.emplace_back(file.filename().string(), read_robot_log(file, t, ctx.param(time_origin)));
  }
  Table s = action_instances(trials);
  ctx.log().info("{} robot action instances from {} trials", s.rows(), trials.size());
  ctx.set(samples, std::move(s));
  ctx.set(log, robot_log_table(trials));
}

ReadJoints::ReadJoints()
    : BagReaderStage("ros.read_joints",
                     "Reads the arm's measured joint states (sensor_msgs/JointState with all seven <side>_s0..w2) of one "
                     "bag as a JointTrajectory, with the gripper opening from the gripper joint's reading and the labels "
                     "of the status topic, for example to replay a recorded execution with baxter.execute (method trajectory).") {}

void ReadJoints::run(Context& ctx) const {
  const auto bag_files = files(ctx);
  if (bag_files.size() != 1)
    throw Error(fmt::format("ros.read_joints reads one bag; '{}' holds {}", bag_files.front().parent_path().string(),
                            bag_files.size()));
  const RobotTopics t = robot_topics(ctx.param(side), "", ctx.param(joint_states_topic), ctx.param(status_topic),
                                     ctx.param(gripper_joint));
  auto r = ctx.get(robot);
  ctx.set(trajectory, read_joint_states(bag_files.front(), t, r->arm.joint_names, r->gripper, ctx.param(time_origin)));
}

WriteBag::WriteBag()
    : Stage("ros.write_bag",
            "Writes recordings as ROS 1 bags that rosbag and the ros.read_* stages open: glove streams and Vicon "
            "recordings into <id>.bag (as the glove's driver and vicon_bridge publish them: forces through the firmware "
            "law, unstamped orientations, one topic per body), a robot log into <trial>.bag (wrench as geometry_msgs/WrenchStamped, gripper reading as a "
            "joint state, labels on /execution_status) and a joint trajectory as joint states into <robot_bag>.bag. "
            "Default topics are the readers' defaults.") {}

void WriteBag::run(Context& ctx) const {
  std::filesystem::path dir = ctx.param(output_dir);
  if (dir.empty()) dir = ctx.artifacts() / "bags";
  std::filesystem::create_directories(dir);
  const double origin = ctx.param(time_origin);
  const std::string side_name = ctx.param(side);
  RobotTopics robot_t;
  robot_t.side = side_name;
  robot_t.wrench = "/robot/limb/" + side_name + "/endpoint_state";
  robot_t.gripper_joint = ctx.param(gripper_joint);
  GloveBagOptions glove_o;
  glove_o.time_origin = origin;
  ViconBagOptions vicon_o;
  vicon_o.time_origin = origin;

  // Everything for one bag name goes into one bag, written in one go.
  std::map<std::string, std::vector<std::function<void(rosbag::Bag&)>>> bags;
  std::shared_ptr<const GloveStreams> g;
  if (ctx.has(streams)) {
    g = ctx.get(streams);
    for (const GloveRecording& r : g->recordings)
      bags[r.id].push_back([&r, &glove_o](rosbag::Bag& b) { write_glove_bag(b, r, glove_o); });
  }
  std::shared_ptr<const MocapRecordings> m;
  if (ctx.has(mocap)) {
    m = ctx.get(mocap);
    for (const MocapRecording& r : m->recordings)
      bags[r.id].push_back([&r, &vicon_o](rosbag::Bag& b) { write_vicon_bag(b, r, vicon_o); });
  }
  std::vector<std::pair<std::string, RobotLog>> logs;
  if (ctx.has(log)) logs = robot_logs_from_table(*ctx.get(log), ctx.param(robot_bag));
  for (const auto& [trial, rows] : logs) {
    const std::string name = std::filesystem::path(trial).extension() == ".bag" ? std::filesystem::path(trial).stem().string() : trial;
    bags[name].push_back([&rows = rows, &robot_t, origin](rosbag::Bag& b) { write_robot_log(b, rows, robot_t, origin); });
  }
  std::shared_ptr<const JointTrajectory> traj;
  std::shared_ptr<const RobotPrimitives> prims;
  GripperDescription gripper;
  if (ctx.has(robot)) gripper = (prims = ctx.get(robot))->gripper;
  if (ctx.has(trajectory)) {
    traj = ctx.get(trajectory);
    bags[ctx.param(robot_bag)].push_back(
        [&traj, &robot_t, &gripper, origin](rosbag::Bag& b) { write_joint_states(b, *traj, robot_t, gripper, origin); });
  }
  if (bags.empty()) throw Error("ros.write_bag: connect at least one of streams, mocap, log, trajectory");
  for (const auto& [name, writers] : bags) {
    ctx.check_cancelled();
    if (name.empty() || name.find('/') != std::string::npos)
      throw Error(fmt::format("ros.write_bag: '{}' is not a usable bag name", name));
    // Written under a temporary name and renamed, so that a failure leaves no partial bag.
    const std::filesystem::path file = dir / (name + ".bag"), partial = dir / (name + ".bag.partial");
    {
      BagFile b(partial, rosbag::bagmode::Write);
      try {
        for (const auto& w : writers) w(b.get());
      } catch (...) {
        b.close();
        std::filesystem::remove(partial);
        throw;
      }
      b.close();
    }
    std::filesystem::rename(partial, file);
  }
  ctx.log().info("{} bags in {}", bags.size(), dir.string());
  ctx.set(directory, Path(dir));
}

}  // namespace pipeline::rosbridge
