// A push-to-open lid on its bottle, as the boundary of the lid's FEM body instead of a clamped
// base: the lid does not sit on a rigid support but rides the lock's axial spring, which gives
// `travel` before the lid bottoms out on the bottle, below the thread's lugs, which stop it
// rising; the neck holds it radially and the thread resists its turning with a friction torque.
// The same mechanism as the baxter plugin's bottle simulation (a spring of lid_stiffness over
// lid_travel, a thread that turns with thread_torque), here distributed over the base faces:
//  - axial: each base vertex carries its area share of the spring, k a_v u^2 / 2 - P a_v u, u its
//    axial displacement from rest, P the spring's preload (the lid's weight, so gravity alone leaves
//    it against the lugs, as the bottle simulation's lid sits at zero travel);
//  - stops: above u = 0 (the lugs) and below u = -travel (bottomed out) a one-sided spring
//    s A_v / 2 max(0, .)^2 of the stiffness the pads' contact barrier has, s = E / dhat per unit
//    area: the bottle is modelled as rigid as the gripper is;
//  - radial: s A_v / 2 (rho - rho_0)^2, rho the vertex's distance from the lid's axis, which a turn
//    of the whole lid leaves unchanged (a penalty on Cartesian displacements would resist it);
//  - thread: IPC's smoothed Coulomb friction on the vertex's slip in the base plane from where it
//    rested (each primitive marches from rest through the grasp, one monotone motion), c_v f0(|slip|), with c_v = T A_v / sum_w A_w rho_w so that the sliding
//    base resists a turn with the torque T. Its normal load is the mechanism's, not computed, so
//    it is a potential as it stands (no lagging).
#pragma once

#include "static_solver.h"

#include <pipe/vocab/tet_mesh.h>

#include <Eigen/Core>

#include <vector>

namespace pipeline::fem {

// The lock's values, as the vocabulary's BottleSpec has them.
struct LidMechanism {
  double stiffness = 0;      // N/m, axial spring under the lid (BottleSpec::lid_stiffness)
  double travel = 0;         // m it gives before the lid bottoms out (BottleSpec::lid_travel)
  double thread_torque = 0;  // N m the thread resists a turn with (BottleSpec::thread_torque)
};

struct LidMountOptions {
  double preload = 0;         // N the spring carries at rest (>= 0)
  double stop_stiffness = 0;  // N/m per m^2 of base area: the lugs, the bottom stop and the neck
  double slip_threshold = 0;  // m, below which the thread's friction is static (IPC eps)
};

class LidMount : public Potential {
 public:
  // The lid's base is `base_faces` (boundary faces of `mesh`); its axis is vertical through
  // `axis` (x, y). Throws pipeline::Error on non-positive values or an empty base.
  LidMount(const TetMesh& mesh, const std::vector<Eigen::Index>& base_faces, const Eigen::Vector2d& axis,
           const LidMechanism& mechanism, const LidMountOptions& options);

  double energy(const Eigen::VectorXd& x) const override;
  void add_gradient(const Eigen::VectorXd& x, Eigen::VectorXd& gradient) const override;
  void add_hessian(const Eigen::VectorXd& x, SparseSystem& system) const override;

  struct Reaction {
    Eigen::Vector3d force = Eigen::Vector3d::Zero();  // N, the mount's total force on the lid
    double torque = 0;                                 // N m about the lid's axis (right-handed about +z)
    double drop = 0;                                   // m, the base's area-weighted mean axial displacement, + down
  };
  Reaction reaction(const Eigen::VectorXd& x) const;
  size_t support_count() const { return supports_.size(); }
  double base_area() const { return area_; }

 private:
  struct Support {
    Eigen::Index vertex = 0;
    double area = 0;       // m^2, its third of the base faces around it
    double rest_z = 0;     // m
    double radius = 0;     // m from the axis at rest
    double capacity = 0;   // N, the thread's friction force when it slides
    Eigen::Vector2d rest_xy = Eigen::Vector2d::Zero();  // m, where the thread measures slip from
  };
  // The mount's force on vertex s (the negative gradient) and, if wanted, its PSD Hessian block.
  Eigen::Vector3d force_on(const Support& s, const Eigen::VectorXd& x, Eigen::Matrix3d* hessian) const;

  std::vector<Support> supports_;
  Eigen::Vector2d axis_;
  LidMechanism mechanism_;
  LidMountOptions options_;
  double area_ = 0;
};

}  // namespace pipeline::fem
