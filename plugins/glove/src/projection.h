// Projection of the hand's contact forces onto an object mesh (mirroring paper, eq. 1):
// F^o_t = g(a^h_t(F^h_t, p^h_t)). Each sensed force, placed by the hand pose and the wrist and
// object poses from motion capture, is moved into the object's frame; when its sensor lies on
// the object's surface (within contact_distance of it) and faces it, its force, of the sensed
// magnitude along the sensor's palmar normal (a pressure sensor feels only the normal load on its
// own face; the glove thesis takes the face's direction from the link's IMU pose), is spread over
// the surface vertices near the contact point with Gaussian weights that sum to one, so the
// projected total of every frame equals the sensed total of the contacts.
#pragma once

#include <pipe/vocab/mesh.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <vector>

namespace pipeline::glove {

// The one facing rule of the glove's sensors, in the simulator that loads them and in the
// projection that places their forces: a Velostat cell presses on a surface only when the
// surface's inward normal lies within 60 degrees of the cell's palmar normal (cosine 0.5), where
// the cell still feels at least half of a load along that normal. Two numbers (the simulator's
// 72 degrees against the projection's 60) made the simulated demonstrator press with pads whose
// force the projection then dropped.
constexpr double kMinFacing = 0.5;

struct ProjectionOptions {
  double contact_distance = 0.015;  // metres: a sensor farther from the surface is not touching it
  double spread_sigma = 0.005;      // metres: Gaussian width of the spread over the surface
  double spread_radius = 0.015;     // metres: vertices farther from the contact get nothing
  double min_force = 0.05;          // newtons: smaller readings are noise and are not projected
  // A sensor touches the surface only when its normal points into it: the cosine between the
  // sensor's normal and the surface's inward normal must reach this (kMinFacing by default).
  // A sensor on the back of a finger near the lid, or one the surface meets edge-on, presses
  // nothing.
  double min_facing = kMinFacing;
};

// The closest point on the mesh surface to p, and its distance.
struct SurfacePoint {
  Eigen::Vector3d point;
  double distance = 0;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // outward unit normal of the closest face
};
SurfacePoint closest_surface_point(const TriangleMesh& mesh, const Eigen::Vector3d& p);

struct FrameProjection {
  Eigen::VectorXd magnitude;  // per vertex, newtons: the sum of the magnitudes spread onto it
  Eigen::MatrixX3d force;     // per vertex, newtons, object frame: the sum of the force vectors
  double contact_total = 0;   // sum of the sensed forces that were projected
  int contacts = 0;
  int facing_away = 0;        // sensors on the surface whose normal does not point into it
};

// One frame. forces: 26 magnitudes; sensor_positions and sensor_normals (unit, palmar): 26 x 3 in
// the wrist frame; object_from_wrist maps wrist coordinates into the object's frame.
FrameProjection project_frame(const TriangleMesh& mesh, const Eigen::VectorXd& forces,
                              const Eigen::MatrixX3d& sensor_positions, const Eigen::MatrixX3d& sensor_normals,
                              const Eigen::Isometry3d& object_from_wrist, const ProjectionOptions& options);

// Area-weighted outward unit normals of a mesh's vertices.
Eigen::MatrixX3d vertex_normals(const TriangleMesh& mesh);

}  // namespace pipeline::glove
