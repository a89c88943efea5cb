#pragma once
// What a client sends is written to the driver's log only as printable text, and refusals of
// untrusted requests at a bounded rate: a header with terminal escapes must not repaint the
// operator's terminal, and a client sending a thousand bad requests a second must not write a
// thousand lines a second.
#include <chrono>
#include <mutex>
#include <string>
#include <string_view>

#include "star/Logging.hpp"

namespace star::web_view {

// `text` with every byte outside printable ASCII (control characters, escapes, bytes of 0x7f and
// above) replaced by '?', and cut to `max` characters ("..." marks a cut).
std::string printable(std::string_view text, size_t max = 80);

// Warnings, at most `perSecond` lines a second; the first line after a quiet spell says how
// many were left out. Safe to call from any thread.
class RateLimitedLog {
 public:
  RateLimitedLog(Logger logger, int perSecond)
      : logger_(std::move(logger)), perSecond_(perSecond) {}
  void warn(const std::string& line);

 private:
  using Clock = std::chrono::steady_clock;
  Logger logger_;
  const int perSecond_;
  std::mutex mutex_;
  Clock::time_point windowStart_{};
  int inWindow_ = 0;
  long leftOut_ = 0;
};

}  // namespace star::web_view
