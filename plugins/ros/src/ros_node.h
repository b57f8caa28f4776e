// The process's one ROS node. roscpp allows a single node per process, so every backend of a
// run shares it: the first connection initialises roscpp (node name pipe_<pid>, no signal
// handler of its own, no /rosout) against a master URI; later ones must name the same master.
#pragma once

#include <string>

namespace pipeline::rosbridge {

// `master_uri` "" means ROS_MASTER_URI. Throws pipeline::Error when neither is set, when the
// master does not answer within `timeout` seconds (it never waits longer), or when this process
// is already connected to another master. Returns the master URI in use.
std::string connect_to_master(const std::string& master_uri, double timeout);

}  // namespace pipeline::rosbridge
