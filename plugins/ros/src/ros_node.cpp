#include "ros_node.h"

#include <pipe/error.h>

#include <ros/master.h>
#include <ros/ros.h>

#include <fmt/format.h>

#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <future>
#include <memory>
#include <mutex>
#include <thread>

namespace pipeline::rosbridge {

namespace {

std::mutex node_mutex;

// ros::master::check() can block on an unreachable host; it runs on its own thread so that the
// caller waits at most `timeout`.
bool master_answers(double timeout) {
  auto answer = std::make_shared<std::promise<bool>>();
  std::future<bool> result = answer->get_future();
  std::thread([answer] { answer->set_value(ros::master::check()); }).detach();
  return result.wait_for(std::chrono::duration<double>(timeout)) == std::future_status::ready && result.get();
}

}  // namespace

std::string connect_to_master(const std::string& master_uri, double timeout) {
  std::lock_guard<std::mutex> lock(node_mutex);
  std::string uri = master_uri;
  if (uri.empty()) {
    const char* env = std::getenv("ROS_MASTER_URI");
    if (!env || !*env) throw Error("no ROS master: set the parameter master_uri or the environment variable ROS_MASTER_URI");
    uri = env;
  }
  if (!ros::isInitialized()) {
    ros::M_string remappings{{"__master", uri}};
    ros::init(remappings, fmt::format("pipe_{}", ::getpid()),
              ros::init_options::NoSigintHandler | ros::init_options::NoRosout);
  } else if (ros::master::getURI() != uri) {
    throw Error(fmt::format("this process is connected to the ROS master {}; cannot also use {}", ros::master::getURI(), uri));
  }
  // Calls that wait for the master (advertise, subscribe) give up after the same timeout.
  ros::master::setRetryTimeout(ros::WallDuration(timeout));
  if (!master_answers(timeout))
    throw Error(fmt::format("no ROS master answers at {} (within {} s): start roscore or set master_uri / ROS_MASTER_URI",
                            uri, timeout));
  return uri;
}

}  // namespace pipeline::rosbridge
