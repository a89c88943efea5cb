#include "UntrustedText.hpp"

namespace star::web_view {

std::string printable(std::string_view text, size_t max) {
  const bool cut = text.size() > max;
  std::string out(text.substr(0, max));
  for (char& c : out)
    if (c < 0x20 || c > 0x7e) c = '?';  // char is signed here: bytes of 0x80 and above too
  if (cut) out += "...";
  return out;
}

void RateLimitedLog::warn(const std::string& line) {
  long leftOut = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto now = Clock::now();
    if (now - windowStart_ >= std::chrono::seconds(1)) {
      windowStart_ = now;
      inWindow_ = 0;
    }
    if (inWindow_ >= perSecond_) {
      ++leftOut_;
      return;
    }
    ++inWindow_;
    leftOut = leftOut_;
    leftOut_ = 0;
  }
  if (leftOut > 0)
    logger_->warn("{} (and {} more such lines left out: at most {} a second)", line, leftOut,
                  perSecond_);
  else
    logger_->warn("{}", line);
}

}  // namespace star::web_view
