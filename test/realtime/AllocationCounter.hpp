#pragma once
// Counts the heap allocations of the whole process while it is on: every thread, the
// framework's, the plugins' and the test's own. Linking the library star_realtime_harness
// replaces the global operator new and operator delete (all forms) with counting ones and, in
// a build without a sanitizer, also malloc, calloc, realloc and free (a sanitizer owns malloc:
// there only operator new is counted, which is what C++ code allocates through).
//
//   startest::realtime::AllocationCounter counter;
//   ... warm up: run the loop until it has done everything once ...
//   counter.start();
//   ... at least 2000 cycles of the loop ...
//   const startest::realtime::AllocationReport r = counter.stop();
//   EXPECT_EQ(r.allocations, 0u) << r.describe();
//
// Between start() and stop() the test's own thread must not allocate either (it is counted
// like any other); waitUntil() waits without allocating, and an Uncounted scope exempts the
// calling thread where a test cannot avoid it. To find a counted allocation, run the test with
// STAR_ABORT_ON_ALLOCATION=1: the first one aborts, and the core or gdb shows its stack.
#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>
#include <thread>

namespace startest::realtime {

struct AllocationReport {
  uint64_t allocations = 0;            // operator new of every form, and malloc & co. where counted
  uint64_t deallocations = 0;          // operator delete, and free where counted
  std::array<size_t, 8> firstSizes{};  // bytes of the first allocations, to recognise them
  // "no allocation" or "3 allocations (first sizes 24, 24, 64 bytes), 1 deallocation"
  std::string describe() const;
};

// One at a time per process. Destroying a running counter stops it.
class AllocationCounter {
 public:
  AllocationCounter() = default;
  ~AllocationCounter();
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;

  void start();  // from zero
  AllocationReport stop();
  // Whether malloc itself is counted (a build without a sanitizer) or only operator new.
  static bool countsMalloc();

 private:
  bool running_ = false;
};

// While one lives, the calling thread's allocations are not counted.
class Uncounted {
 public:
  Uncounted();
  ~Uncounted();
  Uncounted(const Uncounted&) = delete;
  Uncounted& operator=(const Uncounted&) = delete;
};

// Polls `done` every 100 us without allocating; false when `bound` passed first (a hang: the
// caller reports it, nothing here measures time against a goal).
template <class Done>
bool waitUntil(Done done, std::chrono::seconds bound = std::chrono::seconds(120)) {
  const auto until = std::chrono::steady_clock::now() + bound;
  while (!done()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::microseconds(100));
  }
  return true;
}

}  // namespace startest::realtime
