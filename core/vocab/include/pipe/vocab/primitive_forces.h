// Simulated force responses of the robot's primitives (mirroring paper, eq. 9-10): for each
// primitive, the force it exerts at every surface vertex of the object. Any simulator that
// makes this type can replace the FEM plugin.
#pragma once

#include <pipe/value.h>
#include <pipe/vocab/register.h>

#include <Eigen/Core>

#include <string>
#include <vector>

namespace pipeline {
inline namespace v0 {

struct PrimitiveForce {
  std::string primitive;   // "a1".."a10" or a descriptive name
  Eigen::MatrixX3d force;  // per vertex force vector, newtons
  Eigen::VectorXd magnitude;
  Eigen::Vector3d total_force = Eigen::Vector3d::Zero();
  Eigen::Vector3d total_torque = Eigen::Vector3d::Zero();
  int iterations = 0;      // solver iterations used
};

struct PIPE_VOCAB_API PrimitiveForces : Value {
  PIPE_VALUE_TYPE("PrimitiveForces");
  ~PrimitiveForces() override;
  std::string mesh_name;      // same vertex set as VertexForces of that mesh
  Eigen::MatrixX3d vertices;
  std::vector<PrimitiveForce> primitives;
};

}  // namespace v0
}  // namespace pipeline
