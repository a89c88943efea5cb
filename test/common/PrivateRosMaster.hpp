#pragma once
// A ROS master of a test's own, on a free loopback port, for the cases that kill or restart it
// (the suite's shared master must live on). ROS_MASTER_URI points at it while it exists, so
// the children a test starts meanwhile use it.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "ChildProcess.hpp"

namespace startest {

// Something accepts connections on 127.0.0.1:port (a master that has started).
inline bool listeningOnLoopback(int port) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const bool ok = connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  close(fd);
  return ok;
}

class PrivateRosMaster {
 public:
  PrivateRosMaster() : port_(freePort()), uri_("http://127.0.0.1:" + std::to_string(port_)) {
    const char* old = std::getenv("ROS_MASTER_URI");
    saved_ = old ? old : "";
    setenv("ROS_MASTER_URI", uri_.c_str(), 1);
    start();
  }
  ~PrivateRosMaster() {
    master_.reset();
    if (saved_.empty())
      unsetenv("ROS_MASTER_URI");
    else
      setenv("ROS_MASTER_URI", saved_.c_str(), 1);
  }
  void start() {
    master_ = std::make_unique<startest::ChildProcess>(
        std::vector<std::string>{"/usr/bin/rosmaster", "--core", "-p", std::to_string(port_)},
        ::testing::TempDir() + "/rosmaster_" + std::to_string(port_) + ".log");
    // It answers once its XML-RPC port takes connections.
    for (int i = 0; i < 200 && !listeningOnLoopback(port_); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  const std::string& uri() const { return uri_; }
  void kill() {
    if (master_) ::kill(master_->pid(), SIGKILL);
    master_.reset();
  }

 private:
  static int freePort() {
    const int fd = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
    socklen_t len = sizeof a;
    getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
    close(fd);
    return ntohs(a.sin_port);
  }
  int port_;
  std::string uri_, saved_;
  std::unique_ptr<startest::ChildProcess> master_;
};

}  // namespace startest
