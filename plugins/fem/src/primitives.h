// The robot's primitive dictionary of the mirroring paper (section 3.3: "moves in all six
// canonical directions, rotations in both clockwise and counter-clockwise directions, and
// opening/closing the gripper", M = 10) simulated for a parallel gripper holding the object, and
// the per-vertex force each primitive exerts on the object's surface (F_m^sim, eq. 7-8).
#pragma once

#include "contact_simulation.h"
#include "elastic_body.h"
#include "lid_mount.h"

#include <pipe/vocab/primitive_forces.h>
#include <pipe/vocab/tet_mesh.h>

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace pipeline::fem {

// Two flat finger pads closing along the tool x axis; the tool z axis points from the wrist to
// the object (down when grasping from above). The palm is the gripper's body between the
// fingers: grasping from above it rests on the object's top (a contact gap away), so pressing
// down pushes on the top as a hand's palm does, not only through the pads' friction.
struct ParallelGripper {
  double stroke = 0.085;         // m, largest opening (Robotiq 2F-85, robots/baxter.yaml)
  double pad_width = 0.022;      // m, along the tool y axis
  double pad_length = 0.037;     // m, along the tool z axis
  double pad_thickness = 0.008;  // m, along the closing direction
  bool palm = true;
  double palm_thickness = 0.01;  // m, along the tool z axis
};

struct PrimitiveSetup {
  ParallelGripper gripper;
  double young_modulus = 2e7, poisson_ratio = 0.4, density = 1000;  // Pa, -, kg/m^3
  Eigen::Vector3d gravity{0, 0, -9.81};
  double base_band = 1e-3;       // m: vertices this close to the object's lowest z are its base
  // The base on the lid's lock mechanism (lid_mount.h: an axial spring that bottoms out, the
  // thread's lugs above, the neck and the thread's friction torque) instead of fixed; empty: fixed.
  std::optional<LidMechanism> lid_mechanism;
  double grip_height = 0.0;      // m of the object's side the pads cover from its top; 0: 60% of its height
  double squeeze = 3e-4;         // m each pad moves in past first contact to grasp
  // m, a1..a6: the arm's commanded travel (the original push and its release move the wrist 10 mm,
  // notes/baxter-actions.md section 4).
  double translation_step = 1e-2;
  // N/m, Cartesian stiffness of the arm at the tool, in series with the gripper for a1..a6: the
  // gripper moves only s of the commanded t, where the arm's spring, stretched by what is left,
  // balances the change of the object's resistance along the motion u since the grasp,
  // k (t - s) = (F - F_grasp) . u. 450 N/m is the value
  // baxter.world uses, read from the recorded pushes (plugins/baxter/README.md). 0: the gripper
  // follows the command exactly (a rigid arm).
  double arm_stiffness = 450;
  // The series balance holds when |F . u - k (t - s)| <= this fraction of k t; at most
  // max_compliance_solves marches per primitive.
  double compliance_tolerance = 0.01;
  int max_compliance_solves = 30;
  double rotation_step = 0.1;      // rad, a7, a8
  // a7, a8 start pressed: the gripper first moves down by translation_step (a6) and turns while
  // it holds that press. The original robot turns the wrist right after `push`, with no `neutral`
  // between (notes/baxter-actions.md 4), and its wrist's Fz stays at the push's level through the
  // twist (robot/*.csv; plugins/fem/README.md). Needs a rigid arm (arm_stiffness 0).
  bool turns_from_press = false;
  double gripper_step = 3e-4;      // m each pad moves, a9, a10
  int steps = 2;                   // quasi-static steps per primitive
  double voxel_size = 2.5e-4;      // m, level-set resolution
  unsigned threads = 1;            // primitives simulated at the same time
  ContactOptions contact;
};

struct PrimitiveStats {
  StepStats contact;            // summed over the marches of the primitive
  bool compliant = false;       // the arm's spring shortened the travel (a1..a6 with arm_stiffness > 0)
  int compliance_solves = 0;    // marches from the grasp to balance the arm's spring (1 if rigid)
  double travel = 0;            // m or rad the gripper moved (less than commanded if compliant)
  Eigen::Vector3d force_change = Eigen::Vector3d::Zero();  // N, total contact force less the grasp's
  // The common grasp's: its total contact force (N) and how far the arm's spring let the gripper
  // rise from where it squeezed (m).
  Eigen::Vector3d grasp_force = Eigen::Vector3d::Zero();
  double grasp_lift = 0;
  // With a lid mechanism: its reaction at the end of the primitive, and at the grasp.
  LidMount::Reaction support, grasp_support;
};

struct PrimitiveMotion {
  std::string name, description;
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();  // object frame, m
  double rotation = 0;                                    // about the tool axis, rad (right-handed about object +z)
  double opening_change = 0;                              // m, + opens
};

// a1..a10: +x, -x, +y, -y, +z, -z, clockwise and counter-clockwise seen from above (about the
// tool axis), open, close. The commanded motions; a compliant arm shortens a1..a6.
std::vector<PrimitiveMotion> primitive_dictionary(const PrimitiveSetup& setup);

// Grasps the object (its base fixed, or on the lid's mechanism) from above and simulates each primitive from that grasp.
// `surface_faces` are the triangles of the surface the mesh was made from (needed only when the
// mesher added surface vertices, see surface_forces; may be empty otherwise). `report`
// (optional) is called after each primitive with how many are done and the count, one call at a
// time. `stats` (optional) receives each primitive's solver statistics, in dictionary order. The
// result does not depend on `setup.threads`.
PrimitiveForces simulate_primitives(const TetMesh& mesh, const Eigen::MatrixX3i& surface_faces,
                                    const PrimitiveSetup& setup,
                                    const std::function<void(size_t, size_t)>& report = {},
                                    std::vector<PrimitiveStats>* stats = nullptr);

// Sums per-vertex forces of the tet mesh onto the vertex set of its input surface: vertices
// TetGen added on the surface pass their force to the corners of the input triangle they lie
// on, by barycentric weights (which conserves total force). `surface_faces` are that surface's
// triangles (the TetMesh's face_triangles index them).
Eigen::MatrixX3d surface_forces(const TetMesh& mesh, const Eigen::MatrixX3i& surface_faces,
                                const Eigen::VectorXd& forces);

}  // namespace pipeline::fem
