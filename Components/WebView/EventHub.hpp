#pragma once
// What the pages stream: each sample is encoded once (in the web view's activity thread) as a
// server-sent event, and every page's own HTTP thread reads it from here at its own pace. The
// writer only appends under a short lock: a slow or vanished page never holds up the activity,
// and so never a publisher or the control loop.
//
// Two kinds of stream. A `latest` one (joint_state, 100 Hz) keeps only its newest event: a page
// gets at most one per send, and sends are at least MinInterval apart, so a page sees it at most
// at 1 / MinInterval. An `every` one (arm_status, plans, trajectories, commands: a few per
// motion) keeps its last `history` events in order; a page that falls further behind than that
// is told so ("lagged") and goes on from the oldest kept. A page that connects first gets the
// newest event of every stream, so that it starts from the current state.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace star::web_view {

class EventHub {
 public:
  using Text = std::shared_ptr<const std::string>;
  using Clock = std::chrono::steady_clock;

  explicit EventHub(size_t history) : history_(history) {}

  // The writer side (one thread).
  void publishLatest(const std::string& name, const std::string& json);
  void publishEvery(const std::string& name, const std::string& json);
  // Wakes every reader for good: next() returns Closed from then on.
  void close();
  void reopen();

  // One reader's position. A new cursor starts with the newest event of every stream.
  struct Cursor {
    bool started = false;
    uint64_t every = 0;   // sequence number of the last `every` event sent
    uint64_t latest = 0;  // of the last `latest` event sent
  };
  enum class Next { Events, Idle, Closed };
  // Waits until `deadline` for events newer than `cursor`; appends their text to `out` and
  // advances the cursor. Idle: nothing new by the deadline.
  Next next(Cursor& cursor, std::vector<Text>& out, Clock::time_point deadline);
  // Sleeps until `until` unless the hub closes first; false once closed.
  bool pause(Clock::time_point until);

 private:
  static Text encode(const std::string& name, const std::string& json);
  bool hasNews(const Cursor& c) const;  // with mutex_ held

  const size_t history_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  bool closed_ = false;
  uint64_t everySeq_ = 0, latestSeq_ = 0;
  std::deque<std::pair<uint64_t, Text>> every_;              // the last history_ `every` events
  std::map<std::string, std::pair<uint64_t, Text>> latest_;  // per `latest` stream
  std::map<std::string, Text> newestEvery_;                  // per `every` stream, for new readers
};

}  // namespace star::web_view
