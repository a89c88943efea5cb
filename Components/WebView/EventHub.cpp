#include "EventHub.hpp"

namespace star::web_view {

EventHub::Text EventHub::encode(const std::string& name, const std::string& json) {
  // One line of data: the JSON encoder never writes a raw newline.
  return std::make_shared<const std::string>("event: " + name + "\ndata: " + json + "\n\n");
}

void EventHub::publishLatest(const std::string& name, const std::string& json) {
  Text t = encode(name, json);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    latest_[name] = {++latestSeq_, std::move(t)};
  }
  cv_.notify_all();
}

void EventHub::publishEvery(const std::string& name, const std::string& json) {
  Text t = encode(name, json);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    every_.emplace_back(++everySeq_, t);
    if (every_.size() > history_) every_.pop_front();
    newestEvery_[name] = std::move(t);
  }
  cv_.notify_all();
}

void EventHub::close() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closed_ = true;
  }
  cv_.notify_all();
}

void EventHub::reopen() {
  std::lock_guard<std::mutex> lock(mutex_);
  closed_ = false;
}

bool EventHub::hasNews(const Cursor& c) const {
  if (!c.started) return true;
  if (everySeq_ > c.every) return true;
  for (const auto& kv : latest_)
    if (kv.second.first > c.latest) return true;
  return false;
}

EventHub::Next EventHub::next(Cursor& c, std::vector<Text>& out, Clock::time_point deadline) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (!cv_.wait_until(lock, deadline, [&] { return closed_ || hasNews(c); })) return Next::Idle;
  if (closed_) return Next::Closed;
  if (!c.started) {
    for (const auto& kv : newestEvery_) out.push_back(kv.second);
    for (const auto& kv : latest_) out.push_back(kv.second.second);
    c.started = true;
    c.every = everySeq_;
    c.latest = latestSeq_;
    return Next::Events;
  }
  if (!every_.empty() && every_.front().first > c.every + 1)
    out.push_back(encode(
        "lagged", "{\"missed\":" + std::to_string(every_.front().first - c.every - 1) + "}"));
  for (const auto& e : every_)
    if (e.first > c.every) out.push_back(e.second);
  for (const auto& kv : latest_)
    if (kv.second.first > c.latest) out.push_back(kv.second.second);
  c.every = everySeq_;
  c.latest = latestSeq_;
  return Next::Events;
}

bool EventHub::pause(Clock::time_point until) {
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait_until(lock, until, [&] { return closed_; });
  return !closed_;
}

}  // namespace star::web_view
