// Writes motion capture in the Vicon Tracker / Nexus "Objects" CSV export layout, the format
// the mocap plugin reads (see plugins/mocap/README.md for the layout):
//
//   Objects
//   100                                   capture rate, Hz
//   ,,wrist,,,,,,bottle,,,,,,lid,,,,,     one name per 6-column block
//   Frame,Sub Frame,RX,RY,RZ,TX,TY,TZ,... rotation vector (axis * angle) and translation
//   ,,deg,deg,deg,mm,mm,mm,...            units
//   1,0,...                               one row per frame; an occluded body's cells are empty
//
// plus the simulator's ground truth <id>.vicon.json {"start_time": t}, the glove-clock time of
// frame 1, which no reader uses (mocap.align estimates it from the data) and tests check against.
#pragma once

#include <pipe/vocab/mocap.h>

#include <filesystem>

namespace pipeline::glove {

void write_vicon_csv(const std::filesystem::path& file, const MocapRecording& recording, double rate_hz);

}  // namespace pipeline::glove
