// glove.viewer: a replay page of one demonstration (pipe/scene_page.h).
#pragma once

#include "stages/glove_stages.h"

namespace pipeline::glove {

struct Viewer : Stage {
  Viewer()
      : Stage("glove.viewer",
              "Writes a replay page of one demonstration (viewer.html in the stage's artifact directory, linked from "
              "the run report; one self-contained file that opens from disk): the hand from glove.hand_pose placed by "
              "the wrist's motion capture, the glove's sensor forces as arrows, the lid and bottle from motion capture, "
              "the lid coloured by the forces projected onto it, the action segments on a timeline, with play/pause "
              "and scrubbing.") {}
  Input<Demonstrations> demonstrations = input<Demonstrations>("demonstrations", "Aligned glove and mocap (mocap.align).");
  Input<HandPoses> poses = input<HandPoses>("poses", "Hand poses (glove.hand_pose).");
  Input<HandForces> forces = input<HandForces>("forces", "Calibrated forces (glove.calibrate).");
  Input<TriangleMesh> lid = input<TriangleMesh>("lid", "The lid's surface in its tracked frame (glove.bottle_mesh).");
  Input<TriangleMesh> body = optional_input<TriangleMesh>("body", "The bottle body in its tracked frame (glove.bottle_mesh).");
  Input<VertexForces> vertex_forces =
      optional_input<VertexForces>("vertex_forces", "Forces projected onto the lid (glove.project_forces), for its colours.");
  Param<std::string> demo = param("demo", "", "Id of the demonstration to replay; empty: the first.");
  Param<std::filesystem::path> hand = param("hand", std::filesystem::path(), "The glove's hand.yaml (the palm's size).").required().existing();
  Param<std::string> wrist = param("wrist", "wrist", "Rigid body on the back of the glove.");
  Param<std::string> object = param("object", "lid", "Rigid body of the lid.");
  Param<std::string> bottle = param("bottle", "bottle", "Rigid body of the bottle.");
  Param<std::vector<double>> wrist_body_in_palm = param(
      "wrist_body_in_palm", kIdentityPose, "The wrist body's pose in the palm frame, x y z (m) qx qy qz qw (as glove.project_forces).");
  Param<std::vector<double>> mesh_in_object = param(
      "mesh_in_object", kIdentityPose, "The lid mesh frame's pose in the lid body's frame, x y z (m) qx qy qz qw (as glove.project_forces).");
  Output<Path> page = output<Path>("page", "The replay page.");
  void run(Context& ctx) const override;
};

}  // namespace pipeline::glove
