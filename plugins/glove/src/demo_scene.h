// A demonstration as a replay scene (pipe/scene_page.h): the hand from glove.hand_pose placed by
// the wrist's motion capture, the glove's sensor forces as arrows along their palmar normals, the
// lid from motion capture coloured by the forces projected onto it (glove.project_forces), the
// bottle body, and the ground-truth action segments.
#pragma once

#include "hand_model.h"

#include <pipe/scene_page.h>
#include <pipe/vocab/demonstrations.h>
#include <pipe/vocab/forces.h>
#include <pipe/vocab/glove.h>
#include <pipe/vocab/mesh.h>

#include <Eigen/Geometry>

#include <string>

namespace pipeline::glove {

struct DemoSceneInputs {
  const Demonstration* demo = nullptr;
  const HandPoseSeries* poses = nullptr;   // glove.hand_pose's series of the demonstration's recording
  const HandForceSeries* forces = nullptr; // glove.calibrate's
  const VertexForces* lid_forces = nullptr;  // optional: the projection, for the lid's colours
  const TriangleMesh* lid = nullptr;         // the lid's surface in its tracked frame
  const TriangleMesh* body = nullptr;        // optional: the bottle body in the bottle's tracked frame
  const HandModel* hand = nullptr;           // the palm's size
  std::string wrist = "wrist", lid_body = "lid", bottle_body = "bottle";  // motion-capture bodies
  Eigen::Isometry3d wrist_body_in_palm = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d mesh_in_object = Eigen::Isometry3d::Identity();
};

// Errors name the input at fault (a recording the series lack, a body never tracked, a
// projection of another mesh).
scene::Scene demo_scene(const DemoSceneInputs& in);

}  // namespace pipeline::glove
