// Tactile glove data (glove thesis, ch. 2): raw recordings, calibrated forces and hand poses.
//
// A raw recording holds what the glove's controller logs: 15 BNO055 orientations (global frame,
// unit quaternions w x y z) and 26 Velostat divider voltages, about 40 samples a second.
// Sensor order is the firmware's (glove/calibration.yaml): 10 finger sensors (thumb, index,
// middle, ring, pinky; proximal then distal), then the 4x4 palm grid row by row.
#pragma once

#include <pipe/value.h>
#include <pipe/vocab/register.h>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace pipeline {
inline namespace v0 {

// The glove's fixed layout.
struct GloveLayout {
  static constexpr int kImus = 15;
  static constexpr int kForceSensors = 26;
  static constexpr int kJoints = 19;  // 4 fingers x (beta, theta1, theta2, theta3) + thumb x 3
  // IMU / hand link order: the palm, the thumb's two phalanges, then each finger's three.
  static constexpr std::array<const char*, kImus> kLinks = {
    "palm",          "thumb_proximal", "thumb_distal",  "index_proximal", "index_middle",
    "index_distal",  "middle_proximal", "middle_middle", "middle_distal", "ring_proximal",
    "ring_middle",   "ring_distal",    "pinky_proximal", "pinky_middle",  "pinky_distal"};
  // Joint order of HandPoseSeries::joint_angles: thumb (beta, theta1, theta2), then per finger
  // index, middle, ring, pinky: (beta, theta1, theta2, theta3).
};

// One action of a ground-truth segmentation, on the recording's clock.
struct ActionSegment {
  std::string action;  // a name of kHumanActions (windows.h)
  double t_begin = 0;  // seconds, inclusive
  double t_end = 0;    // seconds, exclusive
};

// What a recording's force readings are. The controller logs the divider voltages (its CSV
// files, the simulated demonstrator); the glove's ROS driver applies the firmware law
// (calibration.yaml's constants) itself and publishes that law's output, which must not go
// through the law again. The driver calls its output newtons; glove.calibrate gives it the unit
// it gives its own output of that law (the glove plugin's README, "Calibration").
enum class ForceUnit { volts, firmware };
PIPE_VOCAB_API const char* to_string(ForceUnit unit);  // "V", "firmware"
// Throws pipeline::Error naming `where` for anything but "V" or "firmware".
PIPE_VOCAB_API ForceUnit parse_force_unit(const std::string& text, const std::string& where);

struct GloveRecording {
  std::string id;
  nlohmann::json info = nlohmann::json::object();  // recording header (bottle, strategy, ...)
  Eigen::VectorXd time;                // seconds, strictly increasing
  Eigen::MatrixXd quaternions;         // frames x 60: per IMU in kLinks order w, x, y, z
  Eigen::MatrixXd voltages;            // frames x 26 in `force_unit`, firmware sensor order
  ForceUnit force_unit = ForceUnit::volts;
  std::vector<ActionSegment> segments; // ground-truth segmentation, empty when unknown
};

// A set of raw glove recordings.
struct PIPE_VOCAB_API GloveStreams : Value {
  PIPE_VALUE_TYPE("GloveStreams");
  ~GloveStreams() override;
  std::vector<GloveRecording> recordings;
};

struct HandForceSeries {
  std::string id;
  Eigen::VectorXd time;   // seconds
  Eigen::MatrixXd force;  // frames x 26, newtons, firmware sensor order
};

// Calibrated Velostat forces.
struct PIPE_VOCAB_API HandForces : Value {
  PIPE_VALUE_TYPE("HandForces");
  ~HandForces() override;
  std::string law;  // "exponential" (firmware), "logarithmic", "power"
  std::vector<HandForceSeries> recordings;
};

struct HandPoseSeries {
  std::string id;
  Eigen::VectorXd time;              // seconds
  Eigen::MatrixXd joint_angles;      // frames x 19, radians, clamped to the joint limits
  Eigen::MatrixXd link_poses;        // frames x 15*7: per link (GloveLayout::kLinks) x y z qw qx qy qz, wrist frame
  Eigen::MatrixXd sensor_positions;  // frames x 26*3: each force sensor's centre, wrist frame, metres
  Eigen::MatrixXd sensor_normals;    // frames x 26*3: unit palmar normal (the direction the sensor pushes)
};

// Hand poses by forward kinematics, in the wrist (palm IMU) frame: x along the middle finger,
// y to the left of the hand, z out of the back of the hand.
struct PIPE_VOCAB_API HandPoses : Value {
  PIPE_VALUE_TYPE("HandPoses");
  ~HandPoses() override;
  std::vector<HandPoseSeries> recordings;
};

// Codec building blocks, shared with the Demonstrations codec: a recording as .npy files named
// <prefix>_*.npy in `dir`, described by the returned JSON entry.
namespace vocab_io {
PIPE_VOCAB_API nlohmann::json write_glove_recording(const std::filesystem::path& dir, const std::string& prefix,
                                                    const GloveRecording& recording);
PIPE_VOCAB_API GloveRecording read_glove_recording(const std::filesystem::path& dir, const nlohmann::json& entry);
}  // namespace vocab_io

}  // namespace v0
}  // namespace pipeline
