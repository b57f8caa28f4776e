// The mirroring paper's trajectory-only baseline (section 4.4): the demonstrator's wrist
// trajectory from motion capture mapped directly to the end effector, with no force
// information. The gripper closes where the hand is at the cap, from the pose alone.
#pragma once

#include "trajectory_builder.h"

#include <pipe/types.h>

namespace pipeline::baxter {

// `wrist`: columns time (s), x, y, z (m, the hand's grasp point relative to the lid's top
// centre, bottle frame = robot base axes), yaw (rad about the bottle axis), and optionally grip
// (1 closed, 0 open). Without grip the hand counts as closed while within the cap's band.
JointTrajectory map_wrist_trajectory(const RobotPrimitives& robot, const Table& wrist, const Eigen::Isometry3d& grasp_pose,
                                     double cap_height, double cap_radius, const Joints& start);

}  // namespace pipeline::baxter
