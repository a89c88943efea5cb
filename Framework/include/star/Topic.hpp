#pragma once
// Typed topics. A publisher writes a sample; every connected subscriber gets a copy under its
// own short lock, so a slow reader never blocks a writer. Subscribers choose their semantics:
// `latest` (keep the newest value) or `queue(N)` (FIFO of N, a full queue drops the new sample
// and counts it).
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <typeindex>
#include <typeinfo>
#include <vector>

#include "star/Logging.hpp"
#include "star/Property.hpp"
#include "star/Status.hpp"
#include "star/TopicTypeName.hpp"

namespace star {

struct Semantics {
  enum class Kind { Latest, Queue };
  Kind kind = Kind::Latest;
  size_t depth = 1;  // for Queue

  static Semantics latest() { return {Kind::Latest, 1}; }
  static Semantics queue(size_t n) { return {Kind::Queue, n}; }
  // "latest" or "queue(N)" with 1 <= N <= 100000.
  static Expected<Semantics> parse(const std::string& text);
};

enum class ReadResult { NoData, OldData, NewData };

// What a subscriber holds when its activity starts. None: samples that arrived while it was not
// running are gone. Last: it starts with the newest of them, as if it had just arrived (a
// callback runs for it), like a latched ROS topic or an RTT connection with init.
enum class Initial { None, Last };
Expected<Initial> parseInitial(const std::string& text);  // "none" or "last"

class SampleListener;  // the activity that runs a callback per sample

class PortBase {
 public:
  enum class Direction { Publisher, Subscriber };
  PortBase(std::string name, Direction dir, std::type_index type, std::string typeName)
      : name_(std::move(name)),
        topic_(name_),
        direction_(dir),
        type_(type),
        typeName_(std::move(typeName)) {}
  virtual ~PortBase() = default;
  PortBase(const PortBase&) = delete;
  PortBase& operator=(const PortBase&) = delete;

  const std::string& name() const { return name_; }    // logical name in code
  const std::string& topic() const { return topic_; }  // bound by the cfg
  const std::string& transport() const { return transport_; }
  const std::string& path() const { return path_; }  // Component.Activity.port
  Direction direction() const { return direction_; }
  std::type_index type() const { return type_; }
  const std::string& typeName() const { return typeName_; }

  void bind(std::string topic, std::string transport) {
    topic_ = std::move(topic);
    transport_ = std::move(transport);
  }
  void setPath(std::string path) { path_ = std::move(path); }

  // Publishers link to subscribers of the same type (checked by the caller).
  virtual void linkSubscriber(PortBase& /*sub*/, bool /*on*/) {}
  // A publisher: how many subscribers its samples reach now, in process and over its other
  // transport (e.g. ROS nodes subscribed to the topic), so that "nobody listens" can be said.
  // 0 for a subscriber.
  virtual size_t subscriberCount() const { return 0; }

 private:
  std::string name_, topic_, transport_ = "inprocess", path_;
  Direction direction_;
  std::type_index type_;
  std::string typeName_;
};

class SubscriberBase : public PortBase {
 public:
  SubscriberBase(std::string name, std::type_index type, std::string typeName, Semantics s)
      : PortBase(std::move(name), Direction::Subscriber, type, std::move(typeName)),
        semantics_(s) {}

  const Semantics& semantics() const { return semantics_; }
  // Only before the port is connected (configure time).
  virtual void setSemantics(Semantics s) = 0;

  // Samples that arrive while inactive, and those of the last run that were not read, are not
  // replayed at start, except the newest one when initial() is Last.
  virtual void setActive(bool active) = 0;
  bool active() const { return active_.load(); }
  Initial initial() const { return initial_; }
  // Only before the port is connected (configure time).
  void setInitial(Initial i) { initial_ = i; }
  uint64_t dropped() const { return dropped_.load(); }
  uint64_t received() const { return received_.load(); }

  void setListener(SampleListener* l) { listener_ = l; }
  SampleListener* listener() const { return listener_; }
  void setLogger(Logger logger) { logger_ = std::move(logger); }

 protected:
  Semantics semantics_;
  Initial initial_ = Initial::None;
  std::atomic<bool> active_{false};
  std::atomic<uint64_t> dropped_{0};
  std::atomic<uint64_t> received_{0};
  uint64_t burstDrops_ = 0;  // guarded by the subclass's mutex
  SampleListener* listener_ = nullptr;
  Logger logger_;
};

// Implemented by SporadicActivity: told (outside any subscriber lock) that a sample was accepted.
class SampleListener {
 public:
  virtual ~SampleListener() = default;
  virtual void onSample(SubscriberBase& sub) = 0;
};

template <class T>
class VSubscriber final : public SubscriberBase {
 public:
  explicit VSubscriber(std::string name, Semantics s = Semantics::latest())
      : SubscriberBase(std::move(name), typeid(T), TopicTypeName<T>::get(), s) {
    allocate();
  }

  void setSemantics(Semantics s) override {
    std::lock_guard<std::mutex> lock(mutex_);
    semantics_ = s;
    allocate();
  }

  // latest: NewData once per new value, then OldData; queue: pops the oldest sample.
  ReadResult read(T& out) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (semantics_.kind == Semantics::Kind::Latest) {
      if (!hasValue_) return ReadResult::NoData;
      out = ring_[0];
      const bool fresh = fresh_;
      fresh_ = false;
      return fresh ? ReadResult::NewData : ReadResult::OldData;
    }
    if (count_ == 0) return ReadResult::NoData;
    out = ring_[head_];
    head_ = (head_ + 1) % ring_.size();
    --count_;
    return ReadResult::NewData;
  }

  size_t queued() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return semantics_.kind == Semantics::Kind::Latest ? (fresh_ ? 1 : 0) : count_;
  }

  // Called by publishers (any thread). Never blocks beyond the short copy.
  void deliver(const T& sample) {
    if (!active() && initial_ == Initial::None) return;
    bool accepted = true;
    uint64_t endedBurst = 0;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      // Checked again under the lock: setActive(true) releases the held sample under it, so a
      // newer sample can never be overtaken by the held one.
      if (!active()) {
        if (initial_ == Initial::Last) {
          held_ = sample;
          hasHeld_ = true;
        }
        return;
      }
      accepted = store(sample, endedBurst);
    }
    if (accepted)
      afterAccepted(endedBurst);
    else
      dropped_.fetch_add(1);
  }

  void setActive(bool active) override {
    bool released = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      // Samples of the last run that nobody read are not replayed in the next: their activity's
      // events are gone, so a full queue would stay full and a callback would read samples
      // behind the one it was called for. A latest port keeps its value, as OldData.
      if (active && !active_.load()) {
        head_ = count_ = 0;
        fresh_ = false;
      }
      if (active && hasHeld_) {
        uint64_t endedBurst = 0;
        released = store(held_, endedBurst);
      }
      hasHeld_ = false;
      active_.store(active);
    }
    if (released) afterAccepted(0);
  }

 private:
  void allocate() {
    ring_.assign(semantics_.kind == Semantics::Kind::Latest ? 1 : semantics_.depth, T{});
    head_ = count_ = 0;
    hasValue_ = fresh_ = false;
  }

  // With mutex_ held. False: a full queue dropped it.
  bool store(const T& sample, uint64_t& endedBurst) {
    if (semantics_.kind == Semantics::Kind::Latest) {
      ring_[0] = sample;
      hasValue_ = true;
      fresh_ = true;
      return true;
    }
    if (count_ == ring_.size()) {
      if (burstDrops_++ == 0 && logger_)
        logger_->warn("port '{}' (topic '{}'): queue({}) full, dropping new samples", name(),
                      topic(), ring_.size());
      return false;
    }
    ring_[(head_ + count_) % ring_.size()] = sample;
    ++count_;
    endedBurst = burstDrops_;
    burstDrops_ = 0;
    return true;
  }
  // Outside the lock: the listener takes its own.
  void afterAccepted(uint64_t endedBurst) {
    received_.fetch_add(1);
    if (endedBurst && logger_)
      logger_->warn("port '{}' (topic '{}'): dropped {} samples in the last burst", name(), topic(),
                    endedBurst);
    if (listener_) listener_->onSample(*this);
  }

  mutable std::mutex mutex_;
  std::vector<T> ring_;  // preallocated: steady-state delivery reuses the slots
  size_t head_ = 0, count_ = 0;
  bool hasValue_ = false, fresh_ = false;
  T held_{};  // the newest sample while inactive (Initial::Last only)
  bool hasHeld_ = false;
};

template <class T>
class VPublisher final : public PortBase {
 public:
  explicit VPublisher(std::string name)
      : PortBase(std::move(name), Direction::Publisher, typeid(T), TopicTypeName<T>::get()) {}

  void write(const T& sample) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (VSubscriber<T>* s : subscribers_) s->deliver(sample);
    for (auto& sink : sinks_) sink->write(sample);
  }

  // Another transport's outgoing side (e.g. a ROS publisher) for this port.
  class Sink {
   public:
    virtual ~Sink() = default;
    virtual void write(const T& sample) = 0;
    // The subscribers it reaches (e.g. the ROS nodes connected to the topic).
    virtual size_t subscribers() const = 0;
  };

  size_t subscriberCount() const override {
    std::lock_guard<std::mutex> lock(mutex_);
    size_t n = subscribers_.size();
    for (const auto& sink : sinks_) n += sink->subscribers();
    return n;
  }

  void linkSubscriber(PortBase& sub, bool on) override {
    auto* s = static_cast<VSubscriber<T>*>(&sub);
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = subscribers_.begin(); it != subscribers_.end();)
      it = (*it == s) ? subscribers_.erase(it) : it + 1;
    if (on) subscribers_.push_back(s);
  }
  void addSink(std::unique_ptr<Sink> sink) {
    std::lock_guard<std::mutex> lock(mutex_);
    sinks_.push_back(std::move(sink));
  }
  void clearSinks() {
    std::lock_guard<std::mutex> lock(mutex_);
    sinks_.clear();
  }

 private:
  mutable std::mutex mutex_;
  std::vector<VSubscriber<T>*> subscribers_;
  std::vector<std::unique_ptr<Sink>> sinks_;
};

// How ports on one topic find each other. "inprocess" is built in; other transports (ROS) are
// chosen per port in the cfg. A publisher always delivers in process too (so that subscribers
// of its own process get it); another transport adds a way out. A subscriber listens on its
// transport only.
// What the runtime hands a transport before its first connect.
struct TransportContext {
  std::string node;  // the deployment's name: how the process names itself to peers
  // Ends the deployment as failed with this reason (a transport that must not go on).
  std::function<void(const std::string&)> fail;
};

class Transport {
 public:
  // Transports other than inprocess are plugins: library star_transport_<name>.
  static constexpr const char* kInterfaceName = "star::Transport";
  virtual ~Transport() = default;
  virtual const char* name() const = 0;
  virtual Status connect(PortBase& port) = 0;
  virtual void disconnect(PortBase& port) = 0;

  // A deployment's <transport name="..."> gives these, as a cfg gives a plugin's.
  PropertySet& properties() { return properties_; }
  // Framework side: once, after the properties were applied, before the first connect.
  Status configure(TransportContext context) {
    context_ = std::move(context);
    return configureHook();
  }

 protected:
  // Reads the properties; a value the transport cannot use fails here, before anything starts.
  virtual Status configureHook() { return Status::Ok(); }
  template <class T>
  void registerProperty(VProperty<T>& p) {
    properties_.add(p);
  }
  const TransportContext& context() const { return context_; }

 private:
  PropertySet properties_;
  TransportContext context_;
};

// The in-process broker: ports of one topic must carry the same type.
class InProcessTransport final : public Transport {
 public:
  const char* name() const override { return "inprocess"; }
  Status connect(PortBase& port) override;
  void disconnect(PortBase& port) override;

 private:
  struct TopicEntry {
    std::type_index type = typeid(void);
    std::string typeName;
    std::vector<PortBase*> ports;
  };
  std::mutex mutex_;
  std::vector<std::pair<std::string, TopicEntry>> topics_;
};

}  // namespace star
