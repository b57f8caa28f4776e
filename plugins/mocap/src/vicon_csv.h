// Reader of Vicon Tracker / Nexus "Objects" CSV exports of rigid bodies.
//
// Layout (one header block, then one row per frame):
//   Objects                                     the export kind ("Objects" or "Segments")
//   100                                         capture rate in Hz
//   ,,wrist,,,,,,bottle,,,,,,lid,,,,,           one name per body, above its first column
//   Frame,Sub Frame,RX,RY,RZ,TX,TY,TZ,...       per body: rotation, then translation
//   ,,deg,deg,deg,mm,mm,mm,...                  units: deg or rad; mm or m
//   1,0,-12.3,...                               empty cells: the body was occluded
//
// Rotation convention: a body has either three rotation columns RX RY RZ, the helical (rotation
// vector) form Vicon exports by default -- the axis times the angle, body to world -- or four
// columns RX RY RZ RW, a unit quaternion (x, y, z, w). Euler angles are not accepted: their
// axis order is not in the file. Names written "Subject:Segment" are matched by either part.
// A file <stem>.json beside it may give {"start_time": seconds}: the clock time of the first
// frame (the glove's clock), 0 otherwise. time = start_time + (Frame - first Frame) / rate; rigid
// bodies have Sub Frame 0 (sub frames belong to analog devices).
#pragma once

#include <pipe/vocab/mocap.h>

#include <filesystem>
#include <string>
#include <vector>

namespace pipeline::mocap {

// Reads the named bodies (all of them when `bodies` is empty). Throws pipeline::Error naming the
// file and line or column at fault: missing header rows, an unknown body name, unknown units,
// a wrong column count, a non-number or non-finite cell, frames going backwards, a partly
// empty body block.
MocapRecording read_vicon_csv(const std::filesystem::path& file, const std::vector<std::string>& bodies = {});

// The *.vicon.csv files of a directory (sorted), or the one file given.
std::vector<std::filesystem::path> list_vicon_files(const std::filesystem::path& file_or_directory);

}  // namespace pipeline::mocap
