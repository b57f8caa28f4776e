// The feeling-the-force paper's pre/post-condition windows built from streams: calibrated
// forces, hand poses and motion capture cut by action segments, in the layout of the real
// `openbottle/human/*_windows.mat` rows (their columns 3..161), so that new recordings feed the
// networks trained on those files. Nothing documents that layout; it is read off the files:
//   19 frames x (x, y, z, qx, qy, qz, qw), metres and unit quaternions (scalar last):
//     0      the palm in the motion-capture (world) frame;
//     1, 2   the bottle and the lid in the palm frame (between a twist window's two rows the lid
//            turns against the bottle by a median 123 degrees; in a pull it leaves it by 11 cm);
//     3      a transform fixed in the palm frame (in the recordings 2 cm along -z and -90 degrees
//            about z, within 2 degrees): here the wrist's motion-capture body in the palm frame;
//     4..18  the glove's 15 links in the palm frame, GloveLayout::kLinks order, each at its
//            proximal joint (4, the palm, is the identity);
//   then the 26 Velostat forces in firmware sensor order and the firmware's unit, grams-force
//   (calibration.h says why).
// The pre-condition row is the frame at an action's start, the post-condition row the last frame
// before its end (compatibility-networks notes, section 3.1); the next action is the one of the
// following segment, `end` after the last.
#pragma once

#include <pipe/vocab/demonstrations.h>
#include <pipe/vocab/glove.h>
#include <pipe/vocab/windows.h>

#include <Eigen/Geometry>

#include <string>

namespace pipeline::glove {

struct StreamWindowOptions {
  std::string wrist = "wrist", bottle = "bottle", lid = "lid";  // motion-capture bodies
  Eigen::Isometry3d wrist_body_in_palm = Eigen::Isometry3d::Identity();
  double force_scale = 1000 / 9.80665;  // window units per newton: grams-force
  double max_pose_gap = 0.5;            // s: an untracked body takes its nearest tracked pose this close
};

// One row's 159 features. `links` are the 15 link poses of HandPoseSeries::link_poses (x y z
// qw qx qy qz each, palm frame); `forces` the 26 calibrated forces in newtons. Quaternions are
// written with qw >= 0.
Eigen::VectorXd window_features(const Eigen::Isometry3d& palm_in_world, const Eigen::Isometry3d& bottle_in_world,
                                const Eigen::Isometry3d& lid_in_world, const Eigen::VectorXd& links,
                                const Eigen::VectorXd& forces, const StreamWindowOptions& options);

// One window pair per action segment of every demonstration; `source` and `demonstration` name
// the demonstration. Throws pipeline::Error naming the demonstration and segment when a segment
// has no frame, names no action of the 13-entry vocabulary, or a body is untracked beyond
// max_pose_gap at its rows.
HumanWindows stream_windows(const Demonstrations& demonstrations, const HandPoses& poses, const HandForces& forces,
                            const StreamWindowOptions& options);

}  // namespace pipeline::glove
