#pragma once
// Between the pages and the driver: a page's Plan or Execute request waits here, bounded, for
// the driver's answer to its command id (the plan on planned_trajectory, the trajectory on
// joint_trajectory, or a refusal on arm_status), and one motion runs at a time: an Execute is
// refused while any motion runs (whoever started it) or another page's Execute is on its way.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>

#include "star/manipulation_msgs/ArmStatus.hpp"

namespace star::web_view {

class CommandDesk {
 public:
  using Clock = std::chrono::steady_clock;
  struct Answer {
    enum class Kind { None, Planned, Sent, Refused, Closed } kind = Kind::None;
    std::string detail;  // Planned: the plan as JSON; Refused: the reason
  };

  // A new command id: microseconds of the system clock, so that ids stay unique across
  // restarts of the deployment (a page may hold an old one) and never meet ToolInput's 1, 2, ...
  uint64_t newId();

  // The activity's side.
  void onPlanned(uint64_t id, const std::string& json);
  void onSent(uint64_t id);
  void onStatus(const manipulation_msgs::ArmStatus& s);
  void close();  // every waiting request gets Closed
  void reopen();

  // The HTTP side. expect() before the command goes out, so that the answer cannot be missed;
  // wait() then returns it, or None after `timeout`, and forgets the id.
  void expect(uint64_t id);
  Answer wait(uint64_t id, Clock::duration timeout);
  // Empty: this page may execute now, and the claim holds off every other Execute until the
  // motion has ended (or the driver has been silent about it for a while); else why not.
  std::string claimExecute(uint64_t id, const std::string& page);
  void releaseClaim(uint64_t id);

 private:
  bool motionRunning(Clock::time_point now) const;  // with mutex_ held

  std::mutex mutex_;
  std::condition_variable cv_;
  bool closed_ = false;
  uint64_t lastId_ = 0;
  std::map<uint64_t, Answer> pending_;
  // The motion arm_status last reported Moving, and when.
  uint64_t moving_ = 0;
  Clock::time_point movingSeen_{};
  // The Execute on its way (claimed, not yet seen moving or ended), by which page, since when.
  uint64_t claimed_ = 0;
  std::string claimedBy_;
  Clock::time_point claimedAt_{};
};

}  // namespace star::web_view
