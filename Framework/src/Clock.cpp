#include "star/Clock.hpp"

#ifndef __linux__
#error "the realtime clock's wait slot is a Linux futex"
#endif
#include <linux/futex.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <climits>
#include <ctime>

namespace star {

Time RealtimeClock::now() const {
  return std::chrono::duration_cast<Time>(std::chrono::steady_clock::now().time_since_epoch());
}

namespace {
static_assert(sizeof(std::atomic<uint32_t>) == sizeof(uint32_t) &&
                  std::atomic<uint32_t>::is_always_lock_free,
              "the futex word is the atomic's own storage");
uint32_t* futexWord(std::atomic<uint32_t>& a) { return reinterpret_cast<uint32_t*>(&a); }

// Sleeps while `word` still holds `seen`, at most until `deadline` (steady_clock, which is
// CLOCK_MONOTONIC, the bitset wait's clock). Returns early on a wake, a signal or a change.
void futexSleep(std::atomic<uint32_t>& word, uint32_t seen, Time deadline) {
  timespec until{};
  const timespec* timeout = nullptr;
  if (deadline != kForever) {
    until.tv_sec = time_t(deadline.count() / 1000000000);
    until.tv_nsec = long(deadline.count() % 1000000000);
    timeout = &until;
  }
  syscall(SYS_futex, futexWord(word), FUTEX_WAIT_BITSET_PRIVATE, seen, timeout, nullptr,
          FUTEX_BITSET_MATCH_ANY);
}
}  // namespace

bool RealtimeClock::waitUntil(WaitSlot& slot, Time deadline, const std::function<bool()>& ready) {
  // Announced before the first sleep: a wake() either finds the sleeper and calls the kernel,
  // or its increment came first (seq_cst on both sides) and the kernel, which compares the word
  // with `seen` before it sleeps, returns at once. A wake before `seen` was read changed the
  // state first, so ready() sees it.
  slot.sleepers.fetch_add(1);
  bool result = false;
  for (;;) {
    const uint32_t seen = slot.wakes.load();
    if (ready()) {
      result = true;
      break;
    }
    if (deadline != kForever && now() >= deadline) break;
    futexSleep(slot.wakes, seen, deadline);
  }
  slot.sleepers.fetch_sub(1);
  return result;
}

void RealtimeClock::wake(WaitSlot& slot) {
  slot.wakes.fetch_add(1);
  if (slot.sleepers.load() > 0)
    syscall(SYS_futex, futexWord(slot.wakes), FUTEX_WAKE_PRIVATE, INT_MAX, nullptr, nullptr, 0);
}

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
