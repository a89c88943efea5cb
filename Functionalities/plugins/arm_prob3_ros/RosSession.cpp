#include "RosSession.hpp"

#include <map>

namespace star::ros_bridge {

Status startRos(const std::string& nodeName, const std::string& masterUri) {
  if (!ros::isInitialized()) {
    std::map<std::string, std::string> remappings;
    if (!masterUri.empty()) remappings["__master"] = masterUri;
    ros::init(remappings, nodeName,
              ros::init_options::NoSigintHandler | ros::init_options::AnonymousName |
                  ros::init_options::NoRosout);
  }
  if (!ros::master::check())
    return Status::Failure("no ROS master answers at " + ros::master::getURI());
  if (!ros::isStarted()) ros::start();
  return Status::Ok();
}

struct TimedCaller::Shared {
  std::mutex mutex;
  std::condition_variable cv;
  std::function<bool()> task;
  bool hasTask = false, done = false, result = false, quit = false, broken = false;
  std::string brokenBy;
};

TimedCaller::TimedCaller() : shared_(std::make_shared<Shared>()) {
  std::thread([s = shared_] {
    std::unique_lock<std::mutex> lock(s->mutex);
    for (;;) {
      s->cv.wait(lock, [&] { return s->hasTask || s->quit; });
      if (s->quit) return;
      auto task = std::move(s->task);
      s->hasTask = false;
      lock.unlock();
      const bool ok = task();
      lock.lock();
      s->result = ok;
      s->done = true;
      s->cv.notify_all();
    }
  }).detach();
}

TimedCaller::~TimedCaller() {
  std::lock_guard<std::mutex> lock(shared_->mutex);
  shared_->quit = true;
  shared_->cv.notify_all();
}

Status TimedCaller::run(const std::string& what, std::chrono::milliseconds timeout,
                        const std::function<bool()>& call) {
  std::unique_lock<std::mutex> lock(shared_->mutex);
  if (shared_->broken)
    return Status::Failure(what + ": not attempted, an earlier call (" + shared_->brokenBy +
                           ") never returned");
  shared_->task = call;
  shared_->hasTask = true;
  shared_->done = false;
  shared_->cv.notify_all();
  if (!shared_->cv.wait_for(lock, timeout, [&] { return shared_->done; })) {
    shared_->broken = true;
    shared_->brokenBy = what;
    return Status::Failure(what + ": no answer within " + std::to_string(timeout.count()) + " ms");
  }
  if (!shared_->result) return Status::Failure(what + ": the call failed (service gone?)");
  return Status::Ok();
}

bool TimedCaller::broken() const {
  std::lock_guard<std::mutex> lock(shared_->mutex);
  return shared_->broken;
}

struct LatestCaller::Shared {
  using Clock = std::chrono::steady_clock;
  std::mutex mutex;
  std::condition_variable cv;
  std::function<std::string()> next;  // the newest call, not yet started
  std::string nextWhat, inFlightWhat, failure;
  bool inFlight = false, quit = false;
  Clock::time_point started{};
};

LatestCaller::LatestCaller() : shared_(std::make_shared<Shared>()) {
  // The thread owns the state with this object: a call stuck in roscpp outlives it safely.
  std::thread([s = shared_] {
    std::unique_lock<std::mutex> lock(s->mutex);
    for (;;) {
      s->cv.wait(lock, [&] { return s->next || s->quit; });
      if (s->quit) return;
      auto call = std::move(s->next);
      s->next = nullptr;
      s->inFlight = true;
      s->inFlightWhat = s->nextWhat;
      s->started = Shared::Clock::now();
      lock.unlock();
      std::string why = call();
      lock.lock();
      s->inFlight = false;
      s->cv.notify_all();
      if (!why.empty() && s->failure.empty()) s->failure = s->inFlightWhat + ": " + why;
    }
  }).detach();
}

LatestCaller::~LatestCaller() {
  std::lock_guard<std::mutex> lock(shared_->mutex);
  shared_->quit = true;
  shared_->cv.notify_all();
}

Status LatestCaller::post(const std::string& what, std::function<std::string()> call,
                          std::chrono::milliseconds deadline) {
  std::lock_guard<std::mutex> lock(shared_->mutex);
  if (!shared_->failure.empty()) return Status::Failure(shared_->failure);
  if (shared_->inFlight) {
    const auto busy = Shared::Clock::now() - shared_->started;
    if (busy > deadline) {
      const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(busy).count();
      return Status::Failure(shared_->inFlightWhat + ": no answer for " + std::to_string(ms) +
                             " ms (the deadline is " + std::to_string(deadline.count()) +
                             " ms): the robot's node is too slow to follow the setpoints");
    }
  }
  shared_->next = std::move(call);
  shared_->nextWhat = what;
  shared_->cv.notify_all();
  return Status::Ok();
}

bool LatestCaller::cancelAndWait(std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(shared_->mutex);
  shared_->next = nullptr;
  const bool wasInFlight = shared_->inFlight;
  shared_->cv.wait_for(lock, timeout, [&] { return !shared_->inFlight; });
  return wasInFlight;
}

void LatestCaller::reset() {
  std::lock_guard<std::mutex> lock(shared_->mutex);
  shared_->failure.clear();
  shared_->next = nullptr;
}

}  // namespace star::ros_bridge
