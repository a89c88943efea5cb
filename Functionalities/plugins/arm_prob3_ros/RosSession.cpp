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

}  // namespace star::ros_bridge
