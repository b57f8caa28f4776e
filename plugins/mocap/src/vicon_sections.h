// The section structure of the CSV files Vicon Nexus 2 and Vicon Tracker export, below the
// meaning of any column: a file is one or more sections separated by blank lines, each a
// five-line header and its data rows.
//
//   Segments                            the section's name (Nexus: Devices, Model Outputs,
//                                       Segments, Joints, Trajectories; Tracker: Objects)
//   100                                 the section's own capture rate, Hz
//   ,,Hand:wrist,,,,,,Bottle:lid,...    each block's name above its first column
//   Frame,Sub Frame,RX,RY,RZ,TX,...     the column names
//   ,,deg,deg,deg,mm,...                the units
//   1,0,-12.3,...                       rows until a blank line or the end of the file
//
// Lines may end in CRLF and cells may be quoted; trailing commas pad short lines.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace pipeline::mocap {

struct ViconRow {
  size_t line = 0;                 // 1-based line of the file, for errors
  std::vector<std::string> cells;  // trimmed, unquoted
};

struct ViconBlock {
  std::string name;   // as written, e.g. "Hand:wrist"
  size_t first = 0;   // column of its first cell
  size_t width = 0;   // columns up to the next block's name (or the end of the column line)
};

struct ViconSection {
  std::string name;
  double rate = 0;        // Hz
  size_t line = 0;        // line of the section's name
  std::vector<std::string> columns, units;
  std::vector<ViconBlock> blocks;
  std::vector<ViconRow> rows;
};

// Splits every section of the file. Throws pipeline::Error naming the file and line: a header cut
// short, a rate that is not a positive number, a column line not starting "Frame,Sub Frame".
std::vector<ViconSection> read_vicon_sections(const std::filesystem::path& file);

// Whether a name written "Subject:Segment" (or plain) is `wanted`: the whole name or either part.
bool vicon_name_matches(const std::string& written, const std::string& wanted);

}  // namespace pipeline::mocap
