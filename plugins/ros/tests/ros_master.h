// A private ROS master for a test: rosmaster on 127.0.0.1 at a free port, with ROS_MASTER_URI,
// ROS_IP, ROS_HOSTNAME on loopback and ROS_HOME / ROS_LOG_DIR under the test's temporary
// directory (so nothing is written to the home directory), and child processes that inherit
// that environment. Everything started is stopped by its PID.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace pipe_test {

// Sets the loopback ROS environment of this process once (roscpp reads it once per process),
// with ROS_HOME in a temporary directory that lives as long as the process, and returns the
// master URI, http://127.0.0.1:<free port>.
std::string ros_loopback_environment();

// A child process started with the current environment; stopped (SIGTERM, then SIGKILL after
// 2 s) and reaped when the object goes away.
class ChildProcess {
 public:
  explicit ChildProcess(const std::vector<std::string>& argv);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  int pid() const { return pid_; }
  void stop();

 private:
  int pid_ = -1;
};

// rosmaster --core on the URI's port; waits (up to 10 s) until it answers.
class RosMaster {
 public:
  explicit RosMaster(const std::string& uri);
  int pid() const { return process_.pid(); }

 private:
  ChildProcess process_;
};

}  // namespace pipe_test
