// The mocap plugin's stages.
#pragma once

#include <pipe/sdk.h>
#include <pipe/vocab/demonstrations.h>
#include <pipe/vocab/force_types.h>
#include <pipe/vocab/glove.h>
#include <pipe/vocab/mocap.h>
#include <pipe/vocab/object_state.h>
#include <pipe/vocab/windows.h>

#include <filesystem>
#include <string>
#include <vector>

namespace pipeline::mocap {

struct ReadVicon : Stage {
  ReadVicon()
      : Stage("mocap.read_vicon",
              "Reads the named rigid bodies from Vicon Nexus 2 / Tracker CSV exports (<id>.vicon.csv: one or more "
              "sections -- Segments, Trajectories, Model Outputs, Joints, Devices, Objects -- each with its own rate; "
              "per body a helical rotation vector or quaternion and a translation, units from the file), on the Vicon "
              "clock (frame 1 at 0 s), and fills occlusion gaps up to max_gap by linear interpolation and slerp; "
              "longer gaps stay marked invalid.") {}
  Input<Path> directory = optional_input<Path>("directory", "A directory of recordings (overrides `path`).");
  Param<std::filesystem::path> path = param("path", std::filesystem::path(), "A .vicon.csv file or a directory of them.").existing();
  Param<std::vector<std::string>> bodies = param("bodies", std::vector<std::string>{"wrist", "bottle", "lid"},
                                                 "Rigid bodies to read; each must be in every file.");
  Param<std::vector<std::string>> sections =
      param("sections", std::vector<std::string>{"Segments", "Objects"},
            "Sections the bodies are read from (those a file has; Nexus writes segment poses in Segments, Tracker "
            "object poses in Objects; with Trajectories, a body without a pose is made from its subject's markers).");
  Param<double> max_gap = param("max_gap", 0.1, "Longest occlusion filled (0: none).").range(0, 10).unit("s");
  Output<MocapRecordings> recordings = output<MocapRecordings>("recordings", "Poses in metres, world frame.");
  void run(Context& ctx) const override;
};

struct Align : Stage {
  Align()
      : Stage("mocap.align",
              "Puts each glove recording and the mocap recording of the same id on the glove's clock: the offset "
              "between the clocks from the data (sync: imu, the lag of best correlation between the palm IMU's and "
              "the wrist body's angular speeds, which measure the same hand) or taken as recorded (sync: none, e.g. "
              "both stamped with ROS bag time); both cut to the time both ran, every rigid body interpolated at the "
              "glove's timestamps (valid only between two valid frames), the ground-truth segmentation clipped.") {}
  Input<GloveStreams> glove = input<GloveStreams>("glove", "Glove recordings (glove.read_stream).");
  Input<MocapRecordings> mocap = input<MocapRecordings>("mocap", "Mocap recordings (mocap.read_vicon).");
  Param<std::string> sync = param("sync", "imu", "imu: estimate each recording's clock offset from the data; none: the "
                                                 "clocks already agree.").choices({"imu", "none"});
  Param<std::string> sync_body = param("sync_body", "wrist", "Rigid body fixed to the back of the hand (sync: imu).");
  Param<double> max_lag = param("max_lag", 5.0, "Largest clock offset searched (sync: imu).").range(0.01, 600).unit("s");
  Param<double> window = param("window", 0.1, "Baseline of the angular speeds (sync: imu).").range(0.001, 10).unit("s");
  Param<double> step = param("step", 0.005, "Spacing of the lag grid, refined below it (sync: imu).").range(1e-4, 1).unit("s");
  Param<double> min_overlap =
      param("min_overlap", 0.5, "Lags are searched where at least this fraction of the shorter stream is paired (sync: imu).").range(0.01, 1);
  Param<double> min_correlation =
      param("min_correlation", 0.5, "Lowest accepted peak correlation of the angular speeds (sync: imu).").range(0, 1);
  Param<double> min_residual_ratio =
      param("min_residual_ratio", 2.0, "A second peak leaving less than this times the best's unexplained variance is "
                                       "ambiguous (sync: imu).").range(1, 1e6);
  Param<double> separation =
      param("separation", 0.5, "Distance from the peak beyond which a second peak is looked for (sync: imu).").range(0.001, 600).unit("s");
  Output<Demonstrations> demonstrations = output<Demonstrations>("demonstrations", "One per glove recording.");
  Output<Table> offsets = output<Table>("offsets", "Per recording: id, offset (s, added to the mocap clock), "
                                                   "correlation, side_peak, side_offset (s), residual_ratio, samples; zeros with sync: none.");
  void run(Context& ctx) const override;
};

struct ObjectState : Stage {
  ObjectState()
      : Stage("mocap.object_state",
              "The bottle's state (mirroring paper, eq. 4): distance d between lid and bottle and the lid's rotation "
              "angle theta about the bottle axis, unwrapped across turns; per frame, or averaged per ground-truth "
              "action segment, normalised to [0, 1] over the whole set. For force segments use mocap.segment_states.") {}
  Input<Demonstrations> demonstrations = input<Demonstrations>("demonstrations", "Aligned demonstrations (mocap.align).");
  Param<std::string> bottle = param("bottle", "bottle", "Rigid body of the bottle.");
  Param<std::string> lid = param("lid", "lid", "Rigid body of the lid.");
  Param<std::string> segments =
      param("segments", "action", "frame: one state per frame; action: averaged per ground-truth action segment.")
          .choices({"frame", "action"});
  Param<bool> normalise = param("normalise", true, "Scale d and theta to [0, 1] by the set's range.");
  Output<ObjectStates> states = output<ObjectStates>("states", "Per demonstration, the state series.");
  void run(Context& ctx) const override;
};

struct SegmentStates : Stage {
  SegmentStates()
      : Stage("mocap.segment_states",
              "Averages per-frame object states over the force segments of a clustering (mirroring paper, eq. 4: "
              "within each force segment the mean angle and distance), normalised to [0, 1] over the whole set; each "
              "entry keeps its segment's frames and force type.") {}
  Input<ObjectStates> states = input<ObjectStates>("states", "Per-frame, not normalised (mocap.object_state, segments: frame).");
  Input<ForceTypes> force_types = input<ForceTypes>("force_types", "Force segments of the same demonstrations' frames.");
  Param<bool> normalise = param("normalise", true, "Scale d and theta to [0, 1] by the set's range.");
  Output<ObjectStates> segment_states = output<ObjectStates>("segment_states", "One state per force segment.");
  void run(Context& ctx) const override;
};

struct WristTrajectory : Stage {
  WristTrajectory()
      : Stage("mocap.wrist_trajectory",
              "The demonstrator's wrist trajectory relative to the bottle, for the mirroring paper's trajectory-only "
              "baseline (section 4.4, baxter.trajectory_baseline): position in the bottle's frame, zero where the "
              "wrist comes closest to the closed lid (the hand is on the cap there), within `radius` of that point, and the "
              "wrist's heading about the bottle's axis, resampled to `rate`; with the hand poses, whether the hand is closed. No "
              "force information.") {}
  Input<Demonstrations> demonstrations = input<Demonstrations>("demonstrations", "Aligned demonstrations (mocap.align).");
  Input<HandPoses> hands = optional_input<HandPoses>("hands", "Hand poses of the demonstrations (glove.hand_pose): adds the column grip.");
  Param<std::string> demonstration = param("demonstration", "", "Id of the demonstration to follow (empty: the first).");
  Param<std::string> wrist = param("wrist", "wrist", "Rigid body of the wrist.");
  Param<std::string> bottle = param("bottle", "bottle", "Rigid body of the bottle.");
  Param<std::string> lid = param("lid", "lid", "Rigid body of the lid.");
  Param<double> rate = param("rate", 20.0, "Samples per second of the output.").range(0.1, 1000).unit("Hz");
  Param<double> radius = param("radius", 0.08, "Keep the samples this close to the cap: the manipulation, not the reach.").range(0.001, 10).unit("m");
  Param<double> grip_flexion = param("grip_flexion", 1.5, "Mean index and middle flexion (MCP + PIP + DIP) above which the hand counts as closed.").range(0.1, 4.5).unit("rad");
  Output<Table> trajectory = output<Table>("trajectory", "Columns time (s), x, y, z (m), yaw (rad); grip (0/1) with 'hands'.");
  void run(Context& ctx) const override;
};

}  // namespace pipeline::mocap
