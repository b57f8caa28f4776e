// Vicon rigid bodies as ROS 1 bags, the way vicon_bridge publishes them: one
// geometry_msgs/TransformStamped topic per body, `<prefix>/<subject>/<segment>` (a body named
// "Subject:Segment", or "name" for /vicon/name/name), all bodies of a capture frame with the
// same stamp, nothing for an occluded body. vicon_bridge broadcasts the same transforms on /tf
// (tf2_msgs/TFMessage, child frame `<prefix>/<subject>/<segment>` without the leading slash),
// which is all a bag recorded from tf alone has. One bag is one recording (its id is the file
// name).
#pragma once

#include "bag_io.h"

#include <pipe/vocab/mocap.h>

namespace pipeline::rosbridge {

// Where the poses come from: the per-body topics, the tf topic, or (auto) the topics when the bag
// has any under the prefix, else tf.
enum class ViconSource { automatic, topics, tf };
ViconSource parse_vicon_source(const std::string& name);  // "auto", "topics", "tf"

struct ViconBagOptions {
  std::string prefix = "/vicon";
  std::string tf_topic = "/tf";
  ViconSource source = ViconSource::automatic;
  std::vector<std::string> bodies;  // empty: every body under the prefix
  double time_origin = 0;           // s subtracted from every stamp
  double max_gap = 0.1;             // s: occlusions up to this long are filled (lerp / slerp)
};

// The topic of a body, and the body of a topic under the prefix ("" if it is not one).
std::string vicon_topic(const std::string& prefix, const std::string& body);
std::string vicon_body(const std::string& prefix, const std::string& topic);

// Throws pipeline::Error naming the file and the missing body topics or tf frames.
MocapRecording read_vicon_bag(const std::filesystem::path& file, const ViconBagOptions& options);
void write_vicon_bag(rosbag::Bag& bag, const MocapRecording& recording, const ViconBagOptions& options);

// Fills runs of invalid frames no longer than max_gap seconds between two valid frames; returns
// how many frames were filled.
size_t fill_short_gaps(RigidBodyTrack& track, const Eigen::VectorXd& time, double max_gap);

}  // namespace pipeline::rosbridge
