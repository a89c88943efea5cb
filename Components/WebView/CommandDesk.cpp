#include "CommandDesk.hpp"

#include <algorithm>

namespace star::web_view {

namespace {
// Moving reports come every ProgressInterval (0.25 s by default): after this long without one
// the driver has stopped talking about the motion (gone, restarted) and it no longer blocks.
constexpr auto kMotionSilence = std::chrono::seconds(2);
// A claimed Execute that the driver has neither started nor refused within this is let go.
constexpr auto kClaimTimeout = std::chrono::seconds(5);
}  // namespace

uint64_t CommandDesk::newId() {
  const auto us = std::chrono::duration_cast<std::chrono::microseconds>(
                      std::chrono::system_clock::now().time_since_epoch())
                      .count();
  std::lock_guard<std::mutex> lock(mutex_);
  lastId_ = std::max(lastId_ + 1, uint64_t(us));
  return lastId_;
}

void CommandDesk::onPlanned(uint64_t id, const std::string& json) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = pending_.find(id);
  if (it == pending_.end() || it->second.kind != Answer::Kind::None) return;
  it->second = {Answer::Kind::Planned, json};
  cv_.notify_all();
}

void CommandDesk::onSent(uint64_t id) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = pending_.find(id);
  if (it == pending_.end() || it->second.kind != Answer::Kind::None) return;
  it->second = {Answer::Kind::Sent, {}};
  cv_.notify_all();
}

void CommandDesk::onStatus(const manipulation_msgs::ArmStatus& s) {
  using State = manipulation_msgs::ArmStatus::State;
  std::lock_guard<std::mutex> lock(mutex_);
  const auto now = Clock::now();
  if (s.state == State::Moving) {
    moving_ = s.command_id;
    movingSeen_ = now;
    if (claimed_ == s.command_id) claimed_ = 0;  // from now on the motion itself blocks
  } else {
    if (s.command_id == moving_) moving_ = 0;
    if (s.command_id == claimed_) claimed_ = 0;
  }
  if (s.state == State::Error) {
    auto it = pending_.find(s.command_id);
    if (it != pending_.end() && it->second.kind == Answer::Kind::None) {
      it->second = {Answer::Kind::Refused, s.reason};
      cv_.notify_all();
    }
  }
}

void CommandDesk::close() {
  std::lock_guard<std::mutex> lock(mutex_);
  closed_ = true;
  cv_.notify_all();
}

void CommandDesk::reopen() {
  std::lock_guard<std::mutex> lock(mutex_);
  closed_ = false;
  pending_.clear();
  moving_ = claimed_ = 0;
}

void CommandDesk::expect(uint64_t id) {
  std::lock_guard<std::mutex> lock(mutex_);
  pending_[id] = Answer{};
}

CommandDesk::Answer CommandDesk::wait(uint64_t id, Clock::duration timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait_for(lock, timeout, [&] {
    auto it = pending_.find(id);
    return closed_ || it == pending_.end() || it->second.kind != Answer::Kind::None;
  });
  Answer a;
  if (auto it = pending_.find(id); it != pending_.end()) {
    a = std::move(it->second);
    pending_.erase(it);
  }
  if (closed_ && a.kind == Answer::Kind::None) a.kind = Answer::Kind::Closed;
  return a;
}

bool CommandDesk::motionRunning(Clock::time_point now) const {
  return moving_ != 0 && now - movingSeen_ < kMotionSilence;
}

std::string CommandDesk::claimExecute(uint64_t id, const std::string& page) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto now = Clock::now();
  if (motionRunning(now))
    return "motion " + std::to_string(moving_) +
           " is running: wait until it ends, or stop it, before executing another";
  if (claimed_ != 0 && now - claimedAt_ < kClaimTimeout)
    return std::string("an execute of plan ") + std::to_string(claimed_) + " from " +
           (claimedBy_ == page ? "this page" : "another page") + " is on its way";
  claimed_ = id;
  claimedBy_ = page;
  claimedAt_ = now;
  return {};
}

void CommandDesk::releaseClaim(uint64_t id) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (claimed_ == id) claimed_ = 0;
}

}  // namespace star::web_view
