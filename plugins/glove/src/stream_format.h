// The raw glove stream format: one recording in three files side by side.
//
//   <id>.glove.csv      header row, then one row per sample:
//                       time (seconds, strictly increasing),
//                       <link>_qw,<link>_qx,<link>_qy,<link>_qz for the 15 IMUs in GloveLayout::kLinks
//                       order (global-frame unit quaternions as the BNO055 fuses them),
//                       <sensor>_v for the 26 Velostat sensors in firmware order (volts).
//   <id>.glove.json     optional: {"format": "pipe-glove-stream", "version": 1, "id": ..., "info": {...}}
//   <id>.segments.csv   optional ground truth: action,t_begin,t_end (seconds, action names of the
//                       13-entry vocabulary).
#pragma once

#include <pipe/vocab/glove.h>

#include <filesystem>
#include <string>
#include <vector>

namespace pipeline::glove {

// The 26 sensor names in firmware order, as calibration.yaml lists them.
const std::vector<std::string>& sensor_names();
// The 101 column names of a .glove.csv file.
std::vector<std::string> stream_columns();

void write_glove_stream(const std::filesystem::path& directory, const GloveRecording& recording);

// Reads <id>.glove.csv and, when present, its .glove.json and .segments.csv. Throws pipeline::Error
// naming the file and the row or column at fault (missing or extra columns, text or non-finite
// values, time not strictly increasing, a zero quaternion, unknown actions, bad segments).
GloveRecording read_glove_stream(const std::filesystem::path& csv_file);

// All *.glove.csv of a directory (sorted by name), or the one file given.
std::vector<std::filesystem::path> list_glove_streams(const std::filesystem::path& file_or_directory);

void write_segments(const std::filesystem::path& file, const std::vector<ActionSegment>& segments);
std::vector<ActionSegment> read_segments(const std::filesystem::path& file);

}  // namespace pipeline::glove
