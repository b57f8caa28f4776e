// fem.simulate_primitives: the robot primitive dictionary simulated against the object.
#pragma once

#include <pipe/sdk.h>
#include <pipe/vocab/bottle_world.h>
#include <pipe/vocab/mesh.h>
#include <pipe/vocab/primitive_forces.h>
#include <pipe/vocab/tet_mesh.h>

#include <filesystem>

namespace pipeline::fem {

struct SimulatePrimitivesStage : Stage {
  SimulatePrimitivesStage()
      : Stage("fem.simulate_primitives",
              "Simulates the robot's ten primitives (mirroring paper, section 3.3: move +-x, +-y, +-z, rotate "
              "clockwise and counter-clockwise about the tool axis, open, close) for a parallel gripper grasping "
              "the object from above, and outputs the force each exerts at every surface vertex (F_m^sim). The "
              "object is a Neo-Hookean solid (base fixed or on the lid's lock mechanism, gravity), the finger pads OpenVDB level sets with IPC "
              "barrier contact and lagged smoothed Coulomb friction, each primitive marched quasi-statically "
              "from the same grasp. Writes a per-vertex force plot of each primitive (SVG) to the artifacts.") {}
  Input<TetMesh> mesh = input<TetMesh>("mesh", "The object (fem.tetrahedralize of its surface), object frame, z up.");
  Input<TriangleMesh> surface = optional_input<TriangleMesh>(
      "surface", "The surface the mesh was made from; needed only if the mesher added surface vertices.");
  Input<BottleWorld> world = optional_input<BottleWorld>(
      "world", "The bottles (baxter.world): with base lid_mechanism, `bottle`'s lid_stiffness, lid_travel and "
               "thread_torque are the lid's mechanism.");
  Output<PrimitiveForces> forces = output<PrimitiveForces>("forces", "Per primitive, per surface vertex forces.");
  Param<double> young_modulus = param("young_modulus", 2e7, "Young's modulus of the object (set empirically, as in the paper).").min(0).unit("Pa");
  Param<double> poisson_ratio = param("poisson_ratio", 0.4, "Poisson's ratio.").range(-0.999, 0.499);
  Param<double> density = param("density", 1000.0, "Mass density.").min(0).unit("kg/m^3");
  Param<double> friction = param("friction", 0.5, "Coulomb friction coefficient pad-object.").range(0, 5);
  Param<double> dhat = param("dhat", 5e-4, "Barrier contact distance.").range(1e-6, 1e-2).unit("m");
  Param<double> slip_threshold = param("slip_threshold", 1e-5, "Slip below which friction is static (IPC eps).").range(1e-9, 1e-3).unit("m");
  Param<double> voxel_size = param("voxel_size", 2.5e-4, "Level-set voxel size of the pads.").range(1e-6, 1e-2).unit("m");
  Param<std::filesystem::path> robot = param(
      "robot", std::filesystem::path(), "Robot file with grippers.robotiq_2f85.stroke (e.g. robots/baxter.yaml); empty: 0.085 m.")
                                                   .existing();
  Param<double> pad_width = param("pad_width", 0.022, "Finger pad width (tool y).").range(1e-3, 0.2).unit("m");
  Param<double> pad_length = param("pad_length", 0.037, "Finger pad length (tool z).").range(1e-3, 0.2).unit("m");
  Param<double> pad_thickness = param("pad_thickness", 0.008, "Finger pad thickness.").range(1e-3, 0.1).unit("m");
  Param<bool> palm = param("palm", true, "The gripper's palm rests on the object's top (pressing down pushes on it).");
  Param<double> grip_height = param("grip_height", 0.0, "How far down from the top the pads reach; 0: 60% of the height.").min(0).unit("m");
  Param<double> squeeze = param("squeeze", 3e-4, "How far each pad closes past first contact to grasp.").range(0, 0.01).unit("m");
  Param<double> base_band = param("base_band", 1e-3, "Vertices this close to the lowest z are the base (the lid on its bottle).").range(0, 0.1).unit("m");
  Param<std::string> base = param("base", "clamped",
                                  "clamped: the base is fixed; lid_mechanism: it rides the lock's axial spring, which "
                                  "bottoms out after lid_travel, under the thread's lugs, held radially by the neck, "
                                  "and the thread resists turns with thread_torque (input `world`, bottle `bottle`).")
                                .choices({"clamped", "lid_mechanism"});
  Param<std::string> bottle = param("bottle", "mirroring/1",
                                    "The bottle of `world` whose lid this is (base lid_mechanism).");
  Param<double> translation_step =
      param("translation_step", 1e-2, "Commanded travel of a1..a6 (the original push's 10 mm, notes/baxter-actions.md 4).")
          .range(0, 0.05)
          .unit("m");
  Param<double> arm_stiffness =
      param("arm_stiffness", 450.0, "Cartesian stiffness of the arm in series with the gripper for a1..a6 (baxter.world's, "
                                    "from the recorded pushes); 0: rigid, the gripper travels the whole command.")
          .range(0, 1e9)
          .unit("N/m");
  Param<double> compliance_tolerance =
      param("compliance_tolerance", 0.01, "The arm's spring balances the object when the force left is at most this "
                                          "fraction of stiffness x commanded travel.")
          .range(1e-6, 0.5);
  Param<int> max_compliance_solves =
      param("max_compliance_solves", 30, "Cap on the marches from the grasp that balance the arm's spring.").range(1, 1000);
  Param<double> contact_spacing =
      param("contact_spacing", 1e-3, "Largest distance between contact points on a surface triangle; 0: vertices only.")
          .range(0, 0.1)
          .unit("m");
  Param<double> rotation_step = param("rotation_step", 0.1, "Turn of a7, a8.").range(0, 1.6).unit("rad");
  Param<bool> turns_from_press = param(
      "turns_from_press", false,
      "a7, a8 first press down by translation_step (a6) and turn holding the press, as the original robot twists "
      "right after its push (its wrist's Fz stays at the push's level); needs arm_stiffness 0.");
  Param<double> gripper_step = param("gripper_step", 3e-4, "Travel of each pad for a9, a10.").range(0, 0.01).unit("m");
  Param<int> steps = param("steps", 2, "Quasi-static steps per primitive.").range(1, 100);
  Param<double> relative_tolerance = param("relative_tolerance", 1e-8, "Newton tolerance relative to the force scale.").range(1e-14, 1e-2);
  Param<int> max_iterations = param("max_iterations", 60, "Newton iteration cap per solve.").range(1, 1000);
  Param<int> krylov_iterations = param("krylov_iterations", 20,
                                       "Conjugate-gradient iterations a Newton step may take, preconditioned by the last "
                                       "factorisation, before it factorises its own matrix (0: factorise every step).")
                                     .range(0, 1000);
  Param<double> coulomb_tolerance =
      param("coulomb_tolerance", 0.01, "Lagged friction is re-solved until the tangential forces exceed mu times the "
                                       "normal forces by at most this fraction of the friction capacity mu sum f_n.")
          .range(1e-6, 1);
  Param<int> max_lagged_updates =
      param("max_lagged_updates", 20, "Cap on the friction re-solves per quasi-static substep.").range(1, 1000);
  void run(Context& ctx) const override;
};

}  // namespace pipeline::fem
