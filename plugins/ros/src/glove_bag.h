// Tactile-glove recordings as ROS 1 bags, laid out as the glove's own driver (VCLATactileGlove,
// ../shared/data/devices/vcla-glove/README.md) and `rosbag record` leave them. One bag is one
// recording (its id is the file name):
//  - `force` topic, fsr_glove/glove: the 26 sensors through the firmware law (the driver applies
//    it itself and calls the result newtons; see ForceUnit::firmware) in 9 segments: digits 0-4 two sensors each in force[0], force[1]; palm
//    rows 5-8 four each. Stamped, at the rate the driver scans its multiplexers;
//  - `imu` topic, geometry_msgs/PoseArray: the 15 IMU orientations in GloveLayout::kLinks order,
//    positions zero, header unfilled, every 20 ms from another loop; or `imus`, one
//    sensor_msgs/Imu topic per IMU (other IMU drivers);
//  - `status` topic (optional), std_msgs/String: the ground-truth segmentation as the original
//    system's /execution_status: an action's name when it starts, "" when no action follows;
//  - `info` topic (optional), std_msgs/String: the recording header as JSON (pipe's own).
// Bags of pipe's earlier writer (glove_msgs/Glove, volts; same md5 as fsr_glove/glove) still
// read, as volts.
#pragma once

#include "bag_io.h"
#include "resample.h"

#include <pipe/vocab/glove.h>

namespace pipeline::rosbridge {

struct GloveTopics {
  std::string force = "/force_msg";
  std::string imu = "/tac_glove_imutracker_raw";
  std::vector<std::string> imus;  // sensor_msgs/Imu, kLinks order; replaces `imu` when set
  std::string status = "/execution_status";
  std::string info = "/pipe/recording_info";
};

// Where a message's time comes from: the bag's record (receive) time, one clock for every topic,
// or its header stamp (the driver leaves the IMU tracker's unset).
enum class BagClock { receive, header };
BagClock parse_bag_clock(const std::string& name);  // "receive", "header"

struct GloveBagOptions {
  GloveTopics topics;
  double time_origin = 0;  // s subtracted from every time
  BagClock clock = BagClock::receive;
  ResampleOptions resampling;
};

struct GloveBagRead {
  GloveRecording recording;
  ResampleReport resampling;  // streams: the forces, then the IMU topic(s)
};

// Throws pipeline::Error naming the file and the missing topics, a malformed message (its topic
// and index), an unset stamp under BagClock::header, or streams that cannot be resampled.
GloveBagRead read_glove_bag(const std::filesystem::path& file, const GloveBagOptions& options);

// Writes the driver's layout, forces and orientations of a frame both at its time. Throws
// pipeline::Error naming the recording when it holds volts (the driver publishes the firmware
// law's output: glove.calibrate's firmware_streams) or its sizes disagree.
void write_glove_bag(rosbag::Bag& bag, const GloveRecording& recording, const GloveBagOptions& options);

}  // namespace pipeline::rosbridge
