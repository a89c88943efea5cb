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
  // An earlier call never returned: every later one is refused (make another caller).
  bool broken() const;

 private:
  struct Shared;
  std::shared_ptr<Shared> shared_;
};

// Calls on one worker thread without waiting for them, for a stream of setpoints: post() hands
// over the newest call (one not yet started is replaced: only the latest setpoint matters) and
// returns at once, so a slow robot never holds the control loop. What went wrong reaches the
// caller at its next post(): the last call's failure, or a call in flight for longer than the
// deadline (a node too slow to follow the stream).
class LatestCaller {
 public:
  LatestCaller();
  ~LatestCaller();
  LatestCaller(const LatestCaller&) = delete;
  LatestCaller& operator=(const LatestCaller&) = delete;

  // `call` returns an empty string on success, else why it failed.
  Status post(const std::string& what, std::function<std::string()> call,
              std::chrono::milliseconds deadline);
  // Forgets a failure and any call not yet started (a new session starts clean).
  void reset();
  // Drops the call not yet started; then waits (at most `timeout`) for the one in flight, if
  // any. True if a call was in flight: it may reach the robot after whatever was sent meanwhile.
  bool cancelAndWait(std::chrono::milliseconds timeout);

 private:
  struct Shared;
  std::shared_ptr<Shared> shared_;
};

}  // namespace star::ros_bridge
