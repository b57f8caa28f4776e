// Motion-capture recordings: rigid-body poses (wrist, bottle, lid, ...) tracked by Vicon.
#pragma once

#include <pipe/value.h>
#include <pipe/vocab/register.h>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace pipeline {
inline namespace v0 {

struct RigidBodyTrack {
  std::string name;
  Eigen::MatrixX3d position;     // frames x 3, metres, world (capture volume) frame
  Eigen::MatrixX4d orientation;  // frames x 4, unit quaternion w x y z, body-to-world
  std::vector<bool> valid;       // per frame: false where the body was occluded and not filled
};

struct MocapRecording {
  std::string id;
  Eigen::VectorXd time;                // seconds, strictly increasing
  std::vector<RigidBodyTrack> bodies;
  // The track called `name`; throws pipeline::Error naming the recording and the body otherwise.
  PIPE_VOCAB_API const RigidBodyTrack& body(const std::string& name) const;
};

struct PIPE_VOCAB_API MocapRecordings : Value {
  PIPE_VALUE_TYPE("MocapRecordings");
  ~MocapRecordings() override;
  std::vector<MocapRecording> recordings;
};

namespace vocab_io {
PIPE_VOCAB_API nlohmann::json write_mocap_recording(const std::filesystem::path& dir, const std::string& prefix,
                                                    const MocapRecording& recording);
PIPE_VOCAB_API MocapRecording read_mocap_recording(const std::filesystem::path& dir, const nlohmann::json& entry);
}  // namespace vocab_io

}  // namespace v0
}  // namespace pipeline
