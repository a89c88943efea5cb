#pragma once
// roscpp set-up shared by the bridge plugin and myp-sim-node: one process-wide node (roscpp's
// own global state), started on demand with a given master, and service calls with a timeout.
#include <ros/ros.h>

#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "star/Status.hpp"

namespace star::ros_bridge {

// Initialises roscpp once per process (no SIGINT handler: the runner owns signals) and checks
// that the master answers.
Status startRos(const std::string& nodeName, const std::string& masterUri);

// Runs calls on one worker thread and waits for each at most `timeout`. roscpp's service calls
// cannot time out by themselves; a call that does not come back leaves the caller with an
// error, and this object refuses every later call (the worker may still be stuck in roscpp, and
// it owns its state, so destroying this object is safe).
class TimedCaller {
 public:
  TimedCaller();
  ~TimedCaller();
  TimedCaller(const TimedCaller&) = delete;
  TimedCaller& operator=(const TimedCaller&) = delete;

  // `call` returns false when the transport failed (service gone, connection lost).
  Status run(const std::string& what, std::chrono::milliseconds timeout,
             const std::function<bool()>& call);

 private:
  struct Shared;
  std::shared_ptr<Shared> shared_;
};

}  // namespace star::ros_bridge
