#include "ros_master.h"

#include "test_env.h"

#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <stdexcept>
#include <thread>

namespace pipe_test {

namespace {

int free_loopback_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t len = sizeof a;
  if (fd < 0 || ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) != 0)
    throw std::runtime_error("cannot find a free loopback port");
  const int port = ntohs(a.sin_port);
  ::close(fd);
  return port;
}

bool port_open(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = htons(static_cast<uint16_t>(port));
  const bool open = ::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  ::close(fd);
  return open;
}

int port_of(const std::string& uri) { return std::stoi(uri.substr(uri.rfind(':') + 1)); }

}  // namespace

std::string ros_loopback_environment() {
  static const TempDir home;
  static const std::string uri = [] {
    const std::filesystem::path& ros_home = home.path();
    const std::string u = "http://127.0.0.1:" + std::to_string(free_loopback_port());
    std::filesystem::create_directories(ros_home / "log");
    ::setenv("ROS_MASTER_URI", u.c_str(), 1);
    ::setenv("ROS_IP", "127.0.0.1", 1);
    ::setenv("ROS_HOSTNAME", "127.0.0.1", 1);
    ::setenv("ROS_HOME", ros_home.c_str(), 1);
    ::setenv("ROS_LOG_DIR", (ros_home / "log").c_str(), 1);
    return u;
  }();
  return uri;
}

ChildProcess::ChildProcess(const std::vector<std::string>& argv) {
  pid_ = ::fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
}

void ChildProcess::stop() {
  if (pid_ <= 0) return;
  ::kill(pid_, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  int status = 0;
  while (::waitpid(pid_, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  pid_ = -1;
}

ChildProcess::~ChildProcess() { stop(); }

RosMaster::RosMaster(const std::string& uri)
    : process_({"/usr/bin/rosmaster", "--core", "-p", std::to_string(port_of(uri)), "-w", "2"}) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!port_open(port_of(uri))) {
    if (std::chrono::steady_clock::now() > deadline) throw std::runtime_error("rosmaster did not start on " + uri);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

}  // namespace pipe_test
