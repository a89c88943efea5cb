#pragma once
// Waits for an event, not for time: `done` is polled until it holds or `bound` passes (the bound
// only keeps a broken peer from hanging the test).
#include <chrono>
#include <thread>

namespace startest {

template <typename Done>
bool waitUntil(Done done, std::chrono::milliseconds bound) {
  const auto until = std::chrono::steady_clock::now() + bound;
  while (!done()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

}  // namespace startest
