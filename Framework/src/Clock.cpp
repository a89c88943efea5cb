#include "star/Clock.hpp"

#ifndef __linux__
#error "the realtime clock's wait slot is a Linux futex"
#endif
#include <linux/futex.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>

namespace star {

Time RealtimeClock::now() const {
  return std::chrono::duration_cast<Time>(std::chrono::steady_clock::now().time_since_epoch());
}

namespace {
static_assert(sizeof(std::atomic<uint32_t>) == sizeof(uint32_t) &&
                  std::atomic<uint32_t>::is_always_lock_free,
              "the futex word is the atomic's own storage");
// On 32-bit Linux SYS_futex reads a timespec of 32-bit fields, whatever this build's time_t is.
static_assert(sizeof(time_t) == 8 && sizeof(long) == 8, "the futex timeout is a 64-bit timespec");
uint32_t* futexWord(std::atomic<uint32_t>& a) { return reinterpret_cast<uint32_t*>(&a); }

// Sleeps while `word` still holds `seen`, at most until `deadline` (steady_clock, which is
// CLOCK_MONOTONIC, the bitset wait's clock; the caller has checked that it is ahead). Returns
// early on a wake, a signal or a change of the word.
void futexSleep(std::atomic<uint32_t>& word, uint32_t seen, Time deadline) {
  timespec until{};
  const timespec* timeout = nullptr;
  if (deadline != kForever) {
    until.tv_sec = time_t(deadline.count() / 1000000000);
    until.tv_nsec = long(deadline.count() % 1000000000);
    timeout = &until;
  }
  if (syscall(SYS_futex, futexWord(word), FUTEX_WAIT_BITSET_PRIVATE, seen, timeout, nullptr,
              FUTEX_BITSET_MATCH_ANY) == 0 ||
      errno == EINTR || errno == EAGAIN || errno == ETIMEDOUT)
    return;
  // Anything else means arguments this function got wrong: an assertion, not a run-time error
  // (left alone, every wait would turn into a loop that keeps a core busy).
  std::fprintf(stderr, "star: RealtimeClock: futex wait failed: %s\n", std::strerror(errno));
  std::abort();
}
}  // namespace

bool RealtimeClock::waitUntil(WaitSlot& slot, Time deadline, const std::function<bool()>& ready) {
  for (;;) {
    const uint32_t seen = slot.wakes.load();
    if (ready()) return true;
    if (deadline != kForever && now() >= deadline) return false;
    // Counted as a sleeper before the kernel compares the word: a wake() either sees the
    // sleeper and calls the kernel, or its increment came first (seq_cst on both sides) and the
    // kernel's compare with `seen` fails, so the sleep does not begin. A wake before `seen` was
    // read changed the state first, and ready() has seen it.
    slot.sleepers.fetch_add(1);
    futexSleep(slot.wakes, seen, deadline);
    slot.sleepers.fetch_sub(1);
  }
}

void RealtimeClock::wake(WaitSlot& slot) {
  // The increment before the look at `sleepers`: the other order would let a waiter count
  // itself and sleep in between, the word unchanged, and nobody would wake it.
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
  bool participantWaits = false;
  for (const Waiter* w : waiters_) {
    if ((*w->ready)()) return;  // someone can run now: time stands still
    earliest = std::min(earliest, w->deadline);
    participantWaits = participantWaits || w->participant;
  }
  if (held_ && !participantWaits) return;
  if (earliest != kForever && earliest > now_) {
    now_ = earliest;
    cv_.notify_all();
  }
}

bool SimulatedClock::waitUntil(WaitSlot& /*slot*/, Time deadline,
                               const std::function<bool()>& ready) {
  return wait(deadline, ready, false);
}

void SimulatedClock::hold() {
  std::lock_guard<std::mutex> lock(mutex_);
  held_ = true;
}

bool SimulatedClock::wait(Time deadline, const std::function<bool()>& ready, bool participant) {
  std::unique_lock<std::mutex> lock(mutex_);
  Waiter self{deadline, &ready, participant};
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
  clock_.wait(t, never, true);
}

}  // namespace star
