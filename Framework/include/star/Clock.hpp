#pragma once
// Clocks for activities. Every wait of an activity goes through its clock, so that the
// simulated clock knows when all activities are idle and may jump to the next deadline:
// runs go as fast as the machine allows and are repeatable to the nanosecond.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <limits>
#include <mutex>
#include <vector>

namespace star {

using Duration = std::chrono::nanoseconds;
using Time = std::chrono::nanoseconds;  // since the clock's epoch
inline constexpr Time kForever = Time(std::numeric_limits<int64_t>::max());

inline double toSeconds(Duration d) { return std::chrono::duration<double>(d).count(); }
inline Duration fromSeconds(double s) {
  return std::chrono::duration_cast<Duration>(std::chrono::duration<double>(s));
}

// Per-waiter synchronisation. The realtime clock's waiter sleeps on `wakes` itself (a Linux
// futex): a wake-up is an increment and, only while a thread is asleep on the slot, one system
// call, and the woken thread leaves the kernel holding nothing. A condition variable would first
// retake its mutex and then pay another system call to release it, on the latency path of every
// sample (docs/performance.md measures both). The simulated clock uses its own lock and ignores it.
struct WaitSlot {
  std::atomic<uint32_t> wakes{0};     // bumped by every wake(); the futex word
  std::atomic<uint32_t> sleepers{0};  // threads asleep (or about to be) on this slot
};

class Clock {
 public:
  virtual ~Clock() = default;
  virtual Time now() const = 0;
  virtual const char* name() const = 0;
  // True when time passes by itself (a busy thread does not hold it still).
  virtual bool isRealTime() const = 0;

  // A thread that waits through this clock registers while it may wait. The simulated clock
  // only advances when every registered thread waits.
  virtual void attach() {}
  virtual void detach() {}

  // Blocks until ready() is true (returns true) or now() >= deadline (returns false).
  // A producer changes the state ready() reads (an atomic, or under its own lock) and then
  // calls wake(slot); ready() runs with no lock of the realtime clock held, and with the
  // simulated clock's lock held.
  virtual bool waitUntil(WaitSlot& slot, Time deadline, const std::function<bool()>& ready) = 0;
  virtual void wake(WaitSlot& slot) = 0;
  // The run has ended (a component said so, or failed): from now on time no longer passes by
  // itself, so that no component runs on between the end and the stop, and a simulated run
  // ends the same every time. The real-time clock cannot be held: a no-op.
  virtual void hold() {}
};

// steady_clock: monotonic, unaffected by wall-clock jumps.
class RealtimeClock final : public Clock {
 public:
  Time now() const override;
  const char* name() const override { return "realtime"; }
  bool isRealTime() const override { return true; }
  bool waitUntil(WaitSlot& slot, Time deadline, const std::function<bool()>& ready) override;
  void wake(WaitSlot& slot) override;
};

// Discrete-event clock: time stands still while any attached thread is busy, and jumps to the
// earliest deadline when all attached threads wait and none of them is ready.
class SimulatedClock final : public Clock {
 public:
  explicit SimulatedClock(Time start = Time(0)) : now_(start) {}
  Time now() const override;
  const char* name() const override { return "simulated"; }
  bool isRealTime() const override { return false; }
  void attach() override;
  void detach() override;
  bool waitUntil(WaitSlot& slot, Time deadline, const std::function<bool()>& ready) override;
  void wake(WaitSlot& slot) override;
  // Held, time moves only for a Participant waiting in sleepUntil (a test stepping time on).
  void hold() override;

  // Models work that takes time: the calling (attached, busy) thread moves time forward.
  void spend(Duration d);

  // A test or a driver thread that holds time: while it is busy, time does not advance;
  // sleepUntil lets the others run until exactly t.
  class Participant {
   public:
    explicit Participant(SimulatedClock& clock) : clock_(clock) { clock_.attach(); }
    ~Participant() { clock_.detach(); }
    Participant(const Participant&) = delete;
    Participant& operator=(const Participant&) = delete;
    void sleepUntil(Time t);
    void sleepFor(Duration d) { sleepUntil(clock_.now() + d); }

   private:
    SimulatedClock& clock_;
    WaitSlot slot_;
  };

 private:
  struct Waiter {
    Time deadline;
    const std::function<bool()>* ready;
    bool participant;  // a test's Participant, which may move held time
  };
  // Called with mutex_ held.
  void advanceIfAllIdle();
  bool wait(Time deadline, const std::function<bool()>& ready, bool participant);

  mutable std::mutex mutex_;
  std::condition_variable cv_;
  Time now_;
  int attached_ = 0;
  bool held_ = false;
  std::vector<Waiter*> waiters_;  // the waiting threads' own records, on their stacks
};

}  // namespace star
