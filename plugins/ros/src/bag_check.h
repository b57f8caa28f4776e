// The record structure of a bag, checked before rosbag_storage opens it. rosbag trusts every length
// and position in the file: a record header claiming 2 GB is allocated as such, an index offset
// outside its chunk is read from, so a damaged or truncated bag would crash or exhaust the process
// instead of being refused (found by fuzz/targets/rosbag.cpp). Format 2.0 as ROS documents it
// (wiki.ros.org/Bags/Format/2.0), the only one rosbag has written since 2010.
#pragma once

#include <filesystem>

namespace pipeline::rosbridge {

// Throws pipeline::Error naming the file, the byte offset and what is wrong: the version line; any
// record, header field or data running past the end (of the file, or of its chunk); a bag header,
// chunk, chunk info, index or connection record without its fields or of the wrong size; an index
// position, chunk position or message offset that is not the start of a record of the right kind;
// an encrypted bag; an unknown compression or connection.
void check_bag_structure(const std::filesystem::path& file);

}  // namespace pipeline::rosbridge
