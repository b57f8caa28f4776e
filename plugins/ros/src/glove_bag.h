// Tactile-glove recordings as ROS 1 bags. One bag is one recording (its id is the file name):
//  - `force` topic, glove_msgs/Glove: per frame the 26 Velostat readings (volts, as the
//    controller reads them) in 9 segments of four: the five fingers (proximal, distal), then
//    the four rows of the palm grid;
//  - `imu` topic, geometry_msgs/PoseArray: per frame the 15 IMU orientations in the order of
//    GloveLayout::kLinks (positions unused), stamped like the force message of the frame;
//  - `status` topic (optional), std_msgs/String: the ground-truth segmentation as the original
//    system's /execution_status: an action's name when it starts, "" when no action follows;
//  - `info` topic (optional), std_msgs/String: the recording header as JSON (pipe's own).
#pragma once

#include "bag_io.h"

#include <pipe/vocab/glove.h>

namespace pipeline::rosbridge {

struct GloveTopics {
  std::string force = "/glove/force";
  std::string imu = "/glove/imu";
  std::string status = "/execution_status";
  std::string info = "/pipe/recording_info";
};

struct GloveBagOptions {
  GloveTopics topics;
  double time_origin = 0;      // s subtracted from every stamp
  double pair_tolerance = 0.005;  // s between a force frame and the IMU frame it is paired with
};

struct GloveBagRead {
  GloveRecording recording;
  size_t unpaired = 0;  // force frames without an IMU frame within the tolerance (dropped)
};

// Throws pipeline::Error naming the file and the missing topics, a malformed message (its topic
// and index) or stamps that do not increase.
GloveBagRead read_glove_bag(const std::filesystem::path& file, const GloveBagOptions& options);
void write_glove_bag(rosbag::Bag& bag, const GloveRecording& recording, const GloveBagOptions& options);

}  // namespace pipeline::rosbridge
