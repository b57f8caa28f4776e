// Closed triangle surfaces of simple solids, for verification studies, benchmarks and gripper
// fingers: an axis-aligned box and a capped cylinder, triangulated uniformly so that TetGen can
// refine their interior while keeping their surface (-Y).
#pragma once

#include <Eigen/Core>

namespace pipeline::fem {

struct Surface {
  Eigen::MatrixX3d vertices;
  Eigen::MatrixX3i faces;   // counter-clockwise seen from outside
  Eigen::VectorXi markers;  // one per face
};

// Box [lo, hi] with `divisions` segments along x, y, z. Markers: 1 x=lo, 2 x=hi, 3 y=lo, 4 y=hi,
// 5 z=lo, 6 z=hi.
Surface box_surface(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const Eigen::Vector3i& divisions);

// Cylinder of `radius` about the z axis from z=0 to z=height, `segments` around, `layers` along
// the axis and `rings` on each cap. Markers: 1 side, 2 bottom (z=0), 3 top.
Surface cylinder_surface(double radius, double height, int segments, int layers, int rings);

}  // namespace pipeline::fem
