// The glove plugin's stages. Each class documents itself through its spec (pipe describe).
#pragma once

#include "projection.h"

#include <pipe/sdk.h>
#include <pipe/vocab/demonstrations.h>
#include <pipe/vocab/forces.h>
#include <pipe/vocab/glove.h>
#include <pipe/vocab/mesh.h>
#include <pipe/vocab/object_state.h>
#include <pipe/vocab/windows.h>

#include <filesystem>
#include <string>
#include <vector>

namespace pipeline::glove {

// The default of a pose parameter (x y z qx qy qz qw): two frames that coincide.
inline const std::vector<double> kIdentityPose{0, 0, 0, 0, 0, 0, 1};

struct ReadWindows : Stage {
  ReadWindows()
      : Stage("glove.read_windows",
              "Reads the human demonstration windows (MATLAB 5 <action>_windows.mat files, e.g. the recordings in "
              "openbottle/human) into labelled pre/post-condition pairs: 159 features (133 hand pose, 26 Velostat "
              "force), the action of the file and the next action from column 162, in the 13-entry vocabulary.") {}
  Param<std::filesystem::path> path =
      param("path", std::filesystem::path(), "A *_windows.mat file, or a directory whose *_windows.mat files are all read.").existing()
          .required();
  Output<HumanWindows> windows = output<HumanWindows>("windows", "The labelled window pairs, files in name order.");
  void run(Context& ctx) const override;
};

struct StreamWindows : Stage {
  StreamWindows()
      : Stage("glove.windows",
              "Builds the feeling-the-force paper's pre/post-condition windows from streams, in the layout of the real "
              "openbottle/human/*_windows.mat rows, so new recordings feed the networks trained on those: for each "
              "action segment, the frame at its start and the last frame before its end, each as 19 poses (the palm "
              "in the motion-capture frame; the bottle, the lid, the wrist body and the glove's 15 links in the palm "
              "frame; x y z qx qy qz qw) and the 26 forces in grams-force; the next action is the next segment's, "
              "'end' after the last.") {}
  Input<Demonstrations> demonstrations =
      input<Demonstrations>("demonstrations", "Aligned glove and mocap with action segments (mocap.align).");
  Input<HandPoses> poses = input<HandPoses>("poses", "Hand poses (glove.hand_pose).");
  Input<HandForces> forces = input<HandForces>("forces", "Calibrated forces (glove.calibrate).");
  Param<std::string> wrist = param("wrist", "wrist", "Rigid body on the back of the glove.");
  Param<std::string> bottle = param("bottle", "bottle", "Rigid body of the bottle.");
  Param<std::string> lid = param("lid", "lid", "Rigid body of the lid.");
  Param<std::vector<double>> wrist_body_in_palm = param(
      "wrist_body_in_palm", kIdentityPose,
      "The wrist body's pose in the palm frame, x y z (m) qx qy qz qw: window frame 3. The identity is this "
      "project's glove model (glove.hand_pose's palm frame is the wrist body's); the real recordings hold about "
      "0 0 -0.02 and -90 degrees about z.");
  Param<double> max_pose_gap =
      param("max_pose_gap", 0.5, "An untracked body takes its nearest tracked pose within this time.").range(0, 10).unit("s");
  Output<HumanWindows> windows = output<HumanWindows>("windows", "One pair per action segment, demonstrations in input order.");
  void run(Context& ctx) const override;
};

struct ReadStream : Stage {
  ReadStream()
      : Stage("glove.read_stream",
              "Reads raw glove recordings (<id>.glove.csv with its .glove.json header and .segments.csv ground truth): "
              "timestamps, 15 IMU quaternions in the global frame and 26 Velostat voltages. Give a file or directory as "
              "`path`, or connect a recordings directory (glove.simulate).") {}
  Input<Path> directory = optional_input<Path>("directory", "A directory of recordings (overrides `path`).");
  Param<std::filesystem::path> path = param("path", std::filesystem::path(), "A .glove.csv file or a directory of them.").existing();
  Output<GloveStreams> streams = output<GloveStreams>("streams", "The recordings, in file name order.");
  void run(Context& ctx) const override;
};

struct Calibrate : Stage {
  Calibrate()
      : Stage("glove.calibrate",
              "Turns Velostat voltages into forces (newtons) with the firmware's per-sensor exponential law of "
              "calibration.yaml, or the glove thesis' logarithmic or power law (fitted in kilograms, converted). "
              "Recordings that already hold the firmware law's output (the glove driver's ROS bags) are not "
              "calibrated again: under the exponential law they only get its unit, under the others they are "
              "refused.") {}
  Input<GloveStreams> streams = input<GloveStreams>("streams", "Raw glove recordings.");
  Param<std::filesystem::path> calibration =
      param("calibration", std::filesystem::path(), "The glove's calibration.yaml.").required().existing();
  Param<std::string> law = param("law", "exponential", "Calibration law.").choices({"exponential", "logarithmic", "power"});
  Param<bool> firmware_quirk = param("firmware_quirk", false,
                                     "Copy forces 20 and 21 into 24 and 25 as the glove firmware did (a wiring quirk).");
  Param<std::string> outside_fit =
      param("outside_fit", "warn",
            "Readings outside the forces the law was fitted on (the thesis' laws: 0.1-2.0 kg): warn, naming each "
            "sensor and its first frame, or refuse.")
          .choices({"warn", "refuse"});
  Output<HandForces> forces = output<HandForces>("forces", "Per recording, frames x 26 forces in newtons.");
  Output<GloveStreams> firmware_streams = output<GloveStreams>(
      "firmware_streams",
      "The recordings as the glove's ROS driver publishes them: readings through the firmware law (wiring copy as "
      "firmware_quirk), for ros.write_bag.");
  void run(Context& ctx) const override;
};

struct FitCalibration : Stage {
  FitCalibration()
      : Stage("glove.fit_calibration",
              "Re-fits one Velostat sensor's law from (known load, voltage) pairs by least squares and reports R^2, "
              "as the glove thesis does for its 0.1-2.0 kg weights.") {}
  Input<Table> samples = input<Table>(
      "samples", "Columns `voltage` (V) and either `force` (N) or `weight` (kg, converted with g = 9.80665).");
  Param<std::string> law = param("law", "logarithmic", "Law to fit.").choices({"exponential", "logarithmic", "power"});
  Param<double> bias = param("bias", 0.0, "Exponential law only: the sensor's bias voltage, held fixed.").range(0, 10).unit("V");
  Param<int> max_iterations = param("max_iterations", 200, "Iteration cap of the nonlinear fits.").range(1, 100000);
  Output<Json> fit = output<Json>("fit", "{law, coefficients, r_squared, rmse_newtons, iterations, points}.");
  Output<Table> curve = output<Table>("curve", "voltage, measured and fitted force per sample.");
  void run(Context& ctx) const override;
};

struct HandPoseStage : Stage {
  HandPoseStage()
      : Stage("glove.hand_pose",
              "Reconstructs the hand pose of every frame: IMU orientations relative to the flat calibration pose (the "
              "first frames), joint angles clamped to the thesis' limits, forward kinematics with the D-H table of "
              "hand.yaml; phalanx poses, force-sensor positions and palmar normals in the wrist frame.") {}
  Input<GloveStreams> streams = input<GloveStreams>("streams", "Raw glove recordings starting in the calibration pose.");
  Param<std::filesystem::path> hand = param("hand", std::filesystem::path(), "The glove's hand.yaml.").required().existing();
  Param<int> calibration_frames =
      param("calibration_frames", 1, "Frames at the start of each recording averaged as the flat calibration pose.")
          .range(1, 10000);
  Output<HandPoses> poses = output<HandPoses>("poses", "Per recording: joint angles, link poses, sensor frames.");
  void run(Context& ctx) const override;
};

struct ProjectForces : Stage {
  ProjectForces()
      : Stage("glove.project_forces",
              "Projects the hand's contact forces onto an object mesh (mirroring paper, eq. 1): with the wrist and "
              "object poses from motion capture, each sensed force, of its magnitude along its sensor's palmar normal, "
              "is moved into the object frame and, where its sensor touches the surface and faces it, spread over "
              "the nearby vertices as a vector, so that each frame's projected total equals its sensed contact "
              "total. Frames in an occlusion longer than max_pose_gap get no force.") {}
  Input<HandForces> forces = input<HandForces>("forces", "Calibrated forces (glove.calibrate).");
  Input<HandPoses> poses = input<HandPoses>("poses", "Hand poses (glove.hand_pose).");
  Input<Demonstrations> demonstrations = input<Demonstrations>("demonstrations", "Aligned glove and mocap (mocap.align).");
  Input<TriangleMesh> mesh = input<TriangleMesh>("mesh", "The object's surface in its tracked frame.");
  Param<std::string> object = param("object", "lid", "Rigid body whose frame the mesh is in.");
  Param<std::string> wrist = param("wrist", "wrist", "Rigid body on the back of the glove.");
  Param<std::vector<double>> wrist_body_in_palm = param(
      "wrist_body_in_palm", kIdentityPose,
      "The wrist body's pose in the palm frame of glove.hand_pose, x y z (m) qx qy qz qw (as glove.windows "
      "takes it). The identity is this project's glove model, where the body's frame is the palm IMU's.");
  Param<std::vector<double>> mesh_in_object = param(
      "mesh_in_object", kIdentityPose,
      "The mesh frame's pose in the tracked object body's frame, x y z (m) qx qy qz qw. The identity: the "
      "mesh is in the body's frame (glove.bottle_mesh's lid frame, the centre of its underside, is the one "
      "the simulated Vicon lid body reports).");
  Param<double> contact_distance =
      param("contact_distance", 0.015, "A sensor farther from the surface does not touch it.").range(0, 1).unit("m");
  Param<double> spread_sigma = param("spread_sigma", 0.005, "Gaussian width of the spread.").range(1e-5, 1).unit("m");
  Param<double> spread_radius = param("spread_radius", 0.015, "Vertices beyond this get nothing.").range(1e-5, 1).unit("m");
  Param<double> min_force = param("min_force", 0.05, "Smaller readings are not projected.").range(0, 1e4).unit("N");
  Param<double> max_pose_gap =
      param("max_pose_gap", 0.5, "Where the wrist or object is untracked for at most this long, the wrist's pose "
                                 "relative to the object is interpolated across the gap (a hand holding a lid "
                                 "keeps its grip; the simulated occlusions last up to 0.3 s); longer gaps get no force.")
          .range(0, 10)
          .unit("s");
  Param<double> min_facing =
      param("min_facing", kMinFacing, "Least cosine between a sensor's normal and the surface's inward normal for the "
                               "sensor to press on it (0.5: within 60 degrees).")
          .range(-1, 1);
  Output<VertexForces> vertex_forces = output<VertexForces>("vertex_forces", "Per demonstration, frames x vertices, N: magnitudes and force vectors.");
  Output<Matrix> points = output<Matrix>(
      "points", "The 4-D view (x, y, z, magnitude) per vertex, magnitude averaged over all frames of all demonstrations.");
  void run(Context& ctx) const override;
};

struct BottleMesh : Stage {
  BottleMesh()
      : Stage("glove.bottle_mesh",
              "Generates closed, outward-oriented triangle meshes of a bottle's lid and body: the papers' bottle1..5 "
              "or a robot bottle of bottles.yaml (bottle64 ...), cap height and grasp height from that file.") {}
  Param<std::string> bottle = param("bottle", "bottle1", "bottle1..bottle5, or a name in bottles.yaml.");
  Param<std::filesystem::path> bottles = param("bottles", std::filesystem::path(), "bottles.yaml.").required().existing();
  Param<int> segments = param("segments", 32, "Vertices around the circumference.").range(8, 1024);
  Output<TriangleMesh> lid = output<TriangleMesh>("lid", "The lid, frame at the centre of its underside.");
  Output<TriangleMesh> body = output<TriangleMesh>("body", "The bottle body, frame at the centre of its base.");
  void run(Context& ctx) const override;
};

struct LoadMesh : Stage {
  LoadMesh()
      : Stage("glove.load_mesh",
              "Reads an OBJ, STL or PLY mesh (any format assimp reads), welds duplicate vertices and checks it is a "
              "closed, consistently oriented surface.") {}
  Param<std::filesystem::path> file = param("file", std::filesystem::path(), "Mesh file.").required().existing();
  Param<double> scale = param("scale", 1.0, "Factor to metres (0.001 for millimetres).").range(1e-9, 1e9);
  Output<TriangleMesh> mesh = output<TriangleMesh>("mesh", "The mesh.");
  void run(Context& ctx) const override;
};

struct Simulate : Stage {
  Simulate()
      : Stage("glove.simulate",
              "Simulates human demonstrations of opening the papers' bottles with the tactile glove under Vicon "
              "motion capture: per bottle and strategy (1, 3, 4 push_twist; 2 pinch_twist; 5 twist, push_twist, "
              "pinch_twist) N trials, with lock mechanics (a push lid turns only under enough axial force, a pinch "
              "lid only while squeezed, the lid comes off after enough rotation and a pull). Writes raw glove "
              "streams (40 Hz), Vicon CSV (100 Hz, with occlusion gaps) and the ground-truth segmentation.") {}
  Param<std::vector<std::string>> bottles =
      param("bottles", std::vector<std::string>{"bottle1", "bottle2", "bottle3", "bottle4", "bottle5"},
            "Bottles to demonstrate, each with all its strategies.");
  Param<int> trials = param("trials", 3, "Demonstrations per bottle and strategy.").range(1, 1000);
  Param<std::filesystem::path> hand = param("hand", std::filesystem::path(), "The glove's hand.yaml.").required().existing();
  Param<std::filesystem::path> calibration =
      param("calibration", std::filesystem::path(), "calibration.yaml (the law the simulated sensors follow).").required().existing();
  Param<std::filesystem::path> bottles_file = param("bottles_file", std::filesystem::path(), "bottles.yaml.").required().existing();
  Param<std::filesystem::path> output_dir =
      param("output_dir", std::filesystem::path(), "Where to write the recordings; empty: the stage's artifact directory.");
  Param<double> mocap_offset =
      param("mocap_offset", 0.12, "Glove-clock time of the first Vicon frame.").range(0, 10).unit("s");
  Param<double> gap_rate = param("gap_rate", 0.2, "Occlusions per second per rigid body.").range(0, 100).unit("1/s");
  Param<double> max_gap = param("max_gap", 0.3, "Longest occlusion drawn.").range(0.02, 10).unit("s");
  Param<double> voltage_noise = param("voltage_noise", 0.004, "Velostat voltage noise (sd).").range(0, 1).unit("V");
  Param<double> imu_drift = param("imu_drift", 0.05, "Spread of the IMUs' yaw drift rates (sd).").range(0, 10).unit("deg/s");
  Output<Path> directory = output<Path>("directory", "The recordings: <id>.glove.csv/.json, .segments.csv, .vicon.csv/.json.");
  Output<Table> summary = output<Table>("summary", "Per demonstration: id, bottle, strategy, opened, lid_turns, seconds.");
  void run(Context& ctx) const override;
};

struct Plot : Stage {
  Plot()
      : Stage("glove.plot",
              "Draws, per demonstration, the projected force on the object and the lid's angle over time into one SVG "
              "(in the stage's artifact directory).") {}
  Input<VertexForces> forces = input<VertexForces>("forces", "Projected forces (glove.project_forces).");
  Input<ObjectStates> states = input<ObjectStates>("states", "Per-frame object states (mocap.object_state).");
  Param<int> max_demos = param("max_demos", 6, "Demonstrations drawn, in order.").range(1, 100);
  Output<Path> plot = output<Path>("plot", "The SVG file.");
  void run(Context& ctx) const override;
};

}  // namespace pipeline::glove
