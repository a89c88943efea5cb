#pragma once
// Activities: the threads of a component. Hooks, in the activity's thread unless noted:
//   configureHook()  at configure time, in the configuring thread;
//   startHook()      once after start, before the first update or callback;
//   updateHook(c)    every Period (PeriodicActivity) / the registered callback per sample
//                    (SporadicActivity);
//   overrunHook(l)   after an updateHook() that overran its next deadline (PeriodicActivity);
//   stopHook()       once after the last update, when stopping.
// The component's own steps have the same names (configure, start, stop, cleanup), and so do a
// functionality's hooks (configureHook, cleanupHook): one vocabulary, as in Orocos RTT.
// A hook that returns a failure or throws puts the activity, and its component, in Error.
#include <atomic>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "star/Clock.hpp"
#include "star/Functionality.hpp"
#include "star/Logging.hpp"
#include "star/Property.hpp"
#include "star/Status.hpp"
#include "star/Topic.hpp"

namespace star {

class StarComponent;
class Runtime;

enum class State { Created, Configured, Running, Stopped, Error };

// What a periodic activity hands each updateHook(), read once per cycle (as ros2_control's
// update(time, period)): the steps of an update and the functionalities they call use these
// instead of reading the clock again, so that one cycle sees one time.
struct Cycle {
  Time time;        // when this update began (read once, after the wake-up)
  Duration period;  // the activity's Period
};
const char* toString(State s);

class VariantActivity {
 public:
  using Callback = std::function<void(VariantActivity*)>;

  VariantActivity(StarComponent& owner, std::string name);
  virtual ~VariantActivity();
  VariantActivity(const VariantActivity&) = delete;
  VariantActivity& operator=(const VariantActivity&) = delete;

  const std::string& name() const { return name_; }
  std::string path() const;  // Component.Activity
  State state() const { return state_.load(); }
  // Ok, or what put the activity in Error (kept until recover()).
  Status error() const;

  PropertySet& properties() { return properties_; }
  PortBase* findPort(const std::string& name, PortBase::Direction dir) const;
  FunctionalitySlot* findFunctionality(const std::string& name) const;
  const std::vector<PortBase*>& ports() const { return ports_; }
  const std::vector<FunctionalitySlot*>& functionalities() const { return functionalities_; }

  // Its thread exists and has not finished (it may be in Error and still running stopHook()).
  bool threadActive() const;

  // Marks the activity failed (as if the running hook had failed); the reason is reported.
  void fail(std::string reason);
  bool stopRequested() const { return stop_.load(); }

 protected:
  virtual Status configureHook() { return Status::Ok(); }
  virtual Status startHook() { return Status::Ok(); }
  virtual Status stopHook() { return Status::Ok(); }

  // Each takes one or more: registerProperty(a_, b_, c_).
  template <class... T>
  void registerProperty(VProperty<T>&... p) {
    (properties_.add(p), ...);
  }
  template <class... T>
  void registerPublisher(VPublisher<T>&... p) {
    (ports_.push_back(&p), ...);
  }
  template <class T>
  void registerSubscriber(VSubscriber<T>& s, Callback cb = {}) {
    addSubscriber(s, std::move(cb));
  }
  template <class... I>
  void registerFunctionality(VFunctionality<I>&... f) {
    (functionalities_.push_back(&f), ...);
  }

  Clock& clock() const { return *clock_; }
  const Logger& logger() const { return logger_; }
  StarComponent& component() const { return owner_; }
  Runtime& runtime() const { return *runtime_; }

  // The body of the thread between startHook() and stopHook(); returns when stop is requested.
  virtual void run() = 0;
  // Runs a hook, turning a failure or an exception into Error. Returns false on failure.
  bool guard(const char* hook, const std::function<Status()>& f);

  // Installs functionalities offered for a run-time swap (FunctionalitySlot::offer). The
  // activity's own thread calls it before each updateHook() or callback (the run loops of the
  // activity kinds); the component only while it does not run.
  void installPendingFunctionalities();

  // Subclasses wait through this slot and the clock; requestStop() wakes it.
  WaitSlot slot_;

  virtual void addSubscriber(SubscriberBase& s, Callback cb);

 private:
  // The lifecycle is the component's to drive (StarComponent keeps its guards).
  friend class StarComponent;
  Status configure(Runtime& runtime);
  // A component prepares every activity (subscribers accept samples from then on) before it
  // launches any thread, so that nothing a component publishes at start is lost.
  Status prepareStart();
  Status launch();
  void requestStop();
  // Waits up to `bound` (real time) for the thread to end; a hang is reported, not waited out.
  Status join(std::chrono::milliseconds bound);
  Status recover();
  void cleanup();
  // Called in prepareStart(), before subscribers are activated and the thread is spawned.
  virtual void prepareRun() {}
  void threadMain();
  void setError(const std::string& reason);

  StarComponent& owner_;
  std::string name_;
  Logger logger_;
  Clock* clock_ = nullptr;
  Runtime* runtime_ = nullptr;
  PropertySet properties_;
  std::vector<PortBase*> ports_;
  std::vector<FunctionalitySlot*> functionalities_;

  std::atomic<State> state_{State::Created};
  mutable std::mutex errorMutex_;
  std::string error_;
  std::string pendingFailure_;  // set by fail() during a hook
  // Lets guard() skip errorMutex_ in the common case (no fail() during the hook).
  std::atomic<bool> failurePending_{false};

  std::atomic<bool> stop_{false};
  std::thread thread_;
  mutable std::mutex doneMutex_;
  std::condition_variable doneCv_;
  bool done_ = true;
};

class PeriodicActivity : public VariantActivity {
 public:
  PeriodicActivity(StarComponent& owner, std::string name, double defaultPeriodSeconds);
  uint64_t cycles() const { return cycles_.load(); }
  uint64_t overruns() const { return overruns_.load(); }
  Duration period() const { return fromSeconds(period_.get()); }
  // The deadline the running updateHook() was released for (its wake-up lateness is
  // now() - this); the same as the Cycle's time.
  Time currentDeadline() const { return Time(deadline_.load()); }

 protected:
  virtual Status updateHook(const Cycle& cycle) = 0;
  // After an updateHook() that ended past its next deadline; `late` is by how much.
  virtual void overrunHook(Duration /*late*/) {}

 private:
  void run() override;
  VProperty<double> period_;
  VProperty<std::string> overrunPolicy_;
  std::atomic<uint64_t> cycles_{0}, overruns_{0};
  std::atomic<int64_t> deadline_{0};
};

class SporadicActivity : public VariantActivity, public SampleListener {
 public:
  SporadicActivity(StarComponent& owner, std::string name);
  uint64_t callbacks() const { return callbacks_.load(); }
  // Times the thread found the next sample while polling (SpinWindow), without sleeping.
  uint64_t spinHits() const { return spinHits_.load(); }

  void onSample(SubscriberBase& sub) override;

 protected:
  // A timeout without a thread of its own: `cb` runs in this activity's thread once `after`
  // has passed on its clock, unless a sample's callback cancels or restarts it first (the
  // thread sleeps until the earlier of the next sample and the timer; it never polls for it).
  // One timer per activity: a later start replaces it. Only from the activity's own thread
  // (startHook() or a callback).
  void startTimer(Duration after, Callback cb);
  void cancelTimer();
  bool timerRunning() const { return timerDeadline_ != kForever; }

 private:
  void run() override;
  void addSubscriber(SubscriberBase& s, Callback cb) override;
  void prepareRun() override;
  // Polls for an event until `until` (steady_clock) or stop; true if one arrived.
  bool spinUntil(std::chrono::steady_clock::time_point until);

  // Waking a sleeping thread costs microseconds (a futex and, on a VM, an IPI through the
  // hypervisor); polling after each callback catches a sample that follows soon, at the price
  // of a core while polling. Real-time clock only: on the simulated clock a polling thread
  // would be busy and hold time still.
  VProperty<double> spinWindow_;

  struct Trigger {
    SubscriberBase* sub;
    Callback cb;
    bool pending = false;  // latest: one event stands for all values since the last callback
  };
  std::vector<Trigger> triggers_;
  // Arrival-ordered events (indices into triggers_), a ring sized for every queue slot.
  std::vector<size_t> events_;
  size_t head_ = 0;
  std::mutex eventsMutex_;
  // Events in the ring. Changed only under eventsMutex_; atomic so that the wait predicate and
  // the poll loop may read it without the lock.
  std::atomic<size_t> queued_{0};
  std::atomic<uint64_t> callbacks_{0}, spinHits_{0};
  // Read and written by the activity's thread only.
  Time timerDeadline_ = kForever;
  Callback timerCallback_;
};

}  // namespace star
