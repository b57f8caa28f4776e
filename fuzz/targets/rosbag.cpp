// ROS 1 bags, as ros.read_glove, ros.read_vicon, ros.read_robot and ros.read_joints read them: the
// input is one .bag, given to each reader with its stage's default parameters (one target for the
// four: a bag of the wrong kind is refused at the first missing topic, and one short run covers
// them all). rosbag_storage, roscpp and console_bridge are Debian's, not instrumented: the
// coverage is the readers', rosbag's own parsing is exercised but not steered.
#include "fuzz_input.h"

#include <glove_bag.h>
#include <robot_bag.h>
#include <vicon_bag.h>

#include <pipe/error.h>

namespace {

using namespace pipeline::rosbridge;

template <class F>
void refused_only_with_an_error(F&& read) {
  try {
    read();
  } catch (const pipeline::Error&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::filesystem::path bag = pipeline::fuzz::write_input(data, size, "r.bag");
  refused_only_with_an_error([&] { read_glove_bag(bag, GloveBagOptions{}); });
  refused_only_with_an_error([&] { read_vicon_bag(bag, ViconBagOptions{}); });
  refused_only_with_an_error([&] {
    const std::vector<std::pair<std::string, RobotLog>> trials{{"r.bag", read_robot_log(bag, RobotTopics{}, 0)}};
    action_instances(trials);  // ros.read_robot's samples
    robot_log_table(trials);   // and its log
  });
  refused_only_with_an_error([&] {
    // Baxter's arm joints (data/robots/baxter.yaml); the gripper's reading range is the vocabulary's default.
    read_joint_states(bag, RobotTopics{}, {"s0", "s1", "e0", "e1", "w0", "w1", "w2"}, pipeline::GripperDescription{}, 0);
  });
  return 0;
}
