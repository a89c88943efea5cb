#include "star/Clock.hpp"

#include <algorithm>

namespace star {

Time RealtimeClock::now() const {
  return std::chrono::duration_cast<Time>(std::chrono::steady_clock::now().time_since_epoch());
}

bool RealtimeClock::waitUntil(WaitSlot& slot, Time deadline, const std::function<bool()>& ready) {
  std::unique_lock<std::mutex> lock(slot.mutex);
  if (deadline == kForever) {
    slot.cv.wait(lock, ready);
    return true;
  }
  const std::chrono::steady_clock::time_point tp(
      std::chrono::duration_cast<std::chrono::steady_clock::duration>(deadline));
  return slot.cv.wait_until(lock, tp, ready);
}

void RealtimeClock::wake(WaitSlot& slot) {
  // Taking the lock orders the producer's change before the waiter's next check of ready().
  { std::lock_guard<std::mutex> lock(slot.mutex); }
  slot.cv.notify_one();  // one thread waits on a slot: its activity's
}

void RealtimeClock::wakeChanged(WaitSlot& slot) { slot.cv.notify_one(); }

Time SimulatedClock::now() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return now_;
}

void SimulatedClock::attach() {
  std::lock_guard<std::mutex> lock(mutex_);
  ++attached_;
  waiters_.reserve(static_cast<size_t>(attached_) + 8);
}

void SimulatedClock::detach() {
  std::lock_guard<std::mutex> lock(mutex_);
  --attached_;
  advanceIfAllIdle();
  cv_.notify_all();
}

void SimulatedClock::advanceIfAllIdle() {
  if (waiters_.empty() || static_cast<int>(waiters_.size()) < attached_) return;
  Time earliest = kForever;
  for (const Waiter* w : waiters_) {
    if ((*w->ready)()) return;  // someone can run now: time stands still
    earliest = std::min(earliest, w->deadline);
  }
  if (earliest != kForever && earliest > now_) {
    now_ = earliest;
    cv_.notify_all();
  }
}

bool SimulatedClock::waitUntil(WaitSlot& /*slot*/, Time deadline,
                               const std::function<bool()>& ready) {
  std::unique_lock<std::mutex> lock(mutex_);
  Waiter self{deadline, &ready};
  waiters_.push_back(&self);
  bool result = false;
  for (;;) {
    if (ready()) {
      result = true;
      break;
    }
    if (now_ >= deadline) break;
    advanceIfAllIdle();
    if (now_ >= deadline) break;
    cv_.wait(lock);
  }
  waiters_.erase(std::find(waiters_.begin(), waiters_.end(), &self));
  return result;
}

void SimulatedClock::wake(WaitSlot& /*slot*/) {
  std::lock_guard<std::mutex> lock(mutex_);
  cv_.notify_all();
}

void SimulatedClock::spend(Duration d) {
  std::lock_guard<std::mutex> lock(mutex_);
  now_ += d;
  cv_.notify_all();
}

void SimulatedClock::Participant::sleepUntil(Time t) {
  const std::function<bool()> never = [] { return false; };
  clock_.waitUntil(slot_, t, never);
}

}  // namespace star
