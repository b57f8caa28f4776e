// Rigid-body poses from the CSV files Vicon Nexus 2 and Vicon Tracker export (the sections are
// split by vicon_sections.h; plugins/mocap/README.md documents the layouts and their sources).
//
// A pose block is a named block whose columns begin RX RY RZ TX TY TZ -- the helical (rotation
// vector) form Vicon exports by default, axis times angle, body to world -- or RX RY RZ RW TX TY
// TZ, a unit quaternion (x, y, z, w). Euler angles are refused: their axis order is not in the
// file. Nexus writes such blocks in its Segments section (one per subject:segment), Tracker in
// Objects; Joints may hold them too; Trajectories (markers: X Y Z), Devices and most Model
// Outputs hold none.
// Names written "Subject:Segment" are matched by either part. A body with no pose block is made
// from its subject's markers (X Y Z blocks "Body:Marker", e.g. of a Trajectories section asked
// for): the least-squares rigid motion of the visible markers from the first frame that sees them
// all, where the body's origin is their centroid and its axes the world's; invalid below three.
//
// Clock: time = (Frame - 1) / rate, the section's own rate; frame 1 is the start of the capture.
// No Vicon program writes the glove's clock into the export: mocap.align puts the two streams
// on one clock from the data (clock_sync.h). Rigid bodies have Sub Frame 0 (sub frames belong to
// analog devices).
#pragma once

#include <pipe/vocab/mocap.h>

#include <filesystem>
#include <string>
#include <vector>

namespace pipeline::mocap {

// The sections a rigid body is looked for in unless told otherwise.
inline const std::vector<std::string> kPoseSections = {"Segments", "Objects"};

// Reads the named bodies (all pose blocks of the sections when `bodies` is empty) from the
// sections called `sections` (those present; at least one must be). Bodies of several sections
// must share their frames. Throws pipeline::Error naming the file and line or column at fault:
// no such section, an unknown body name (saying where else it is, e.g. as a marker), unknown
// units, a wrong column count, a non-number or non-finite cell, frames going backwards, a
// partly empty body block.
MocapRecording read_vicon_csv(const std::filesystem::path& file, const std::vector<std::string>& bodies = {},
                              const std::vector<std::string>& sections = kPoseSections);

// The *.vicon.csv files of a directory (sorted), or the one file given.
std::vector<std::filesystem::path> list_vicon_files(const std::filesystem::path& file_or_directory);

}  // namespace pipeline::mocap
