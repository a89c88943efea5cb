// How many heap allocations roscpp makes per message, on each side of a topic: a
// sensor_msgs/JointState of 6 joints (as the ROS transport sends the arm's state) published at
// 1 kHz to a subscriber in another process over loopback TCPROS, every allocation of each
// process counted (test/realtime/AllocationCounter.hpp) after a warm-up. A measurement for
// docs/performance.md, not a test: roscpp allocates by design (a serialisation buffer per
// publish, a message per receive), and the numbers say how much.
// Run: build/bin/ros_allocations (needs a master: source scripts/ros-master.sh).
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "AllocationCounter.hpp"

namespace {

using namespace std::chrono_literals;
using startest::realtime::AllocationCounter;
using startest::realtime::AllocationReport;

constexpr int kWarmUp = 200, kCounted = 2000;

sensor_msgs::JointState jointState() {
  sensor_msgs::JointState m;
  for (int j = 1; j <= 6; ++j) m.name.push_back("prob3_joint" + std::to_string(j));
  m.position.assign(6, 0.1);
  m.velocity.assign(6, 0.0);
  m.effort.assign(6, 0.0);
  return m;
}

// Receives kWarmUp + kCounted messages; counts the allocations of this process while the last
// kCounted arrive and are handed to the callback. Writes received count and allocations to fd.
int subscriberMain(int fd) {
  int argc = 0;
  ros::init(argc, nullptr, "star_alloc_sub",
            ros::init_options::AnonymousName | ros::init_options::NoSigintHandler);
  ros::NodeHandle nh;
  AllocationCounter counter;
  int received = 0;
  auto sub = nh.subscribe<sensor_msgs::JointState>(
      "/star_alloc", 100,
      [&](const sensor_msgs::JointState::ConstPtr&) {
        if (++received == kWarmUp) counter.start();
      },
      ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  const auto until = std::chrono::steady_clock::now() + 60s;
  while (received < kWarmUp + kCounted && std::chrono::steady_clock::now() < until)
    ros::spinOnce(), std::this_thread::sleep_for(50us);
  const AllocationReport r = counter.stop();
  const long counted = received - kWarmUp;
  const unsigned long long allocations = r.allocations;
  if (write(fd, &counted, sizeof counted) < 0 || write(fd, &allocations, sizeof allocations) < 0)
    return 1;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::string(argv[1]) == "--subscriber")
    return subscriberMain(std::atoi(argv[2]));
  int fd[2];
  if (pipe(fd) != 0) return 1;
  const pid_t child = fork();  // before ros::init: a fork after it inherits a dead roscpp
  if (child == 0) {
    close(fd[0]);
    const std::string out = std::to_string(fd[1]);
    execl("/proc/self/exe", "ros_allocations", "--subscriber", out.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  close(fd[1]);
  int rosArgc = 0;
  ros::init(rosArgc, nullptr, "star_alloc_pub",
            ros::init_options::AnonymousName | ros::init_options::NoSigintHandler);
  ros::NodeHandle nh;
  ros::Publisher pub = nh.advertise<sensor_msgs::JointState>("/star_alloc", 100);
  const auto until = std::chrono::steady_clock::now() + 20s;
  while (pub.getNumSubscribers() == 0 && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(10ms);
  if (pub.getNumSubscribers() == 0) {
    std::fprintf(stderr,
                 "ros_allocations: no subscriber (no ROS master? source "
                 "scripts/ros-master.sh)\n");
    kill(child, SIGTERM);
    waitpid(child, nullptr, 0);
    return 1;
  }
  std::this_thread::sleep_for(200ms);  // let the connection settle
  sensor_msgs::JointState msg = jointState();
  AllocationCounter counter;
  for (int i = 0; i < kWarmUp + kCounted; ++i) {
    if (i == kWarmUp) counter.start();
    msg.header.seq = static_cast<uint32_t>(i);
    msg.position[0] = 0.001 * i;
    pub.publish(msg);
    std::this_thread::sleep_for(1ms);
  }
  const AllocationReport published = counter.stop();
  long received = 0;
  unsigned long long receivedAllocations = 0;
  const bool got = read(fd[0], &received, sizeof received) == sizeof received &&
                   read(fd[0], &receivedAllocations, sizeof receivedAllocations) > 0;
  close(fd[0]);
  waitpid(child, nullptr, 0);
  std::printf("publisher: %d messages, %s: %.2f allocations per message\n", kCounted,
              published.describe().c_str(), double(published.allocations) / kCounted);
  if (!got || received <= 0) {
    std::printf("subscriber: no result\n");
    return 1;
  }
  std::printf("subscriber: %ld messages, %llu allocations: %.2f per message\n", received,
              receivedAllocations, double(receivedAllocations) / double(received));
  return 0;
}
