// The DDS transport (plugin star_transport_dds): a framework port whose cfg names transport
// "dds" is a DDS topic in the types ROS 2 puts on the wire, so that ROS 2 nodes and tools (ros2
// topic echo, RViz 2, rosbag2) on the same domain see and drive the arm without a bridge. The
// topic `name` is the DDS topic `rt/name`, a type pkg/msg/Name is pkg::msg::dds_::Name_, samples
// are plain CDR (final types). Cyclone DDS is the engine; nothing here is home-made beyond the
// conversions (DdsMessages) and the mapping of the framework's topic semantics to QoS:
// - every writer and reader is reliable;
// - a subscriber's `latest` is keep-last 1, `queue(N)` keep-last N (the framework's own queue
//   still drops and counts what overflows it); a writer keeps the last 10, as ROS 2's default;
// - the types that are "the current state" (arm_status, planned_trajectory, a viewer's path,
//   goal and robot_description) are transient-local on both sides, keep-last 1 on the writer:
//   a reader that joins late gets the last sample at once (what `initial="last"` asks for in
//   process, and what ROS 1 calls latched); the others are volatile, as ROS 2's default, so
//   that a ROS 2 node with default QoS matches them, and `initial="last"` on them holds the
//   newest sample that arrived after the reader matched.
// The domain is the property DomainId (0 to 232) when the deployment gives it, else ROS_DOMAIN_ID
// as for ROS 2 nodes (default 0); the network Cyclone uses is CYCLONEDDS_URI's (docs/ros2.md:
// localhost only). The participant publishes ROS 2's node graph (NodeGraph.hpp) with one node
// named after the deployment, and Cyclone's own log lines go into the transport's logger
// (CycloneLog.hpp).
#include <dds/dds.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>

#include "CycloneLog.hpp"
#include "DdsMessages.hpp"
#include "NodeGraph.hpp"
#include "star/Logging.hpp"
#include "star/Plugin.hpp"
#include "star/Property.hpp"
#include "star/Topic.hpp"

namespace star::dds_transport {

// The DDS type of a framework message type; kLatched: transient-local (see above).
template <class T>
struct Wire;
#define STAR_DDS_WIRE(T, D, DESC, LATCHED)                       \
  template <>                                                    \
  struct Wire<T> {                                               \
    using Dds = D;                                               \
    static const dds_topic_descriptor_t& desc() { return DESC; } \
    static constexpr bool kLatched = LATCHED;                    \
  }
STAR_DDS_WIRE(mm::JointState, JointStateDds, sensor_msgs_msg_dds__JointState__desc, false);
STAR_DDS_WIRE(mm::JointTrajectory, JointTrajectoryDds,
              trajectory_msgs_msg_dds__JointTrajectory__desc, false);
STAR_DDS_WIRE(mm::ToolMotionCommand, ToolMotionCommandDds,
              star_msgs_msg_dds__ToolMotionCommand__desc, false);
STAR_DDS_WIRE(mm::ArmStatus, ArmStatusDds, star_msgs_msg_dds__ArmStatus__desc, true);
STAR_DDS_WIRE(mm::PlannedTrajectory, PlannedTrajectoryDds,
              star_msgs_msg_dds__PlannedTrajectory__desc, true);
STAR_DDS_WIRE(mm::StopCommand, StopCommandDds, star_msgs_msg_dds__StopCommand__desc, false);
STAR_DDS_WIRE(mm::RecoverCommand, RecoverCommandDds, star_msgs_msg_dds__RecoverCommand__desc,
              false);
STAR_DDS_WIRE(mm::JogCommand, JogCommandDds, star_msgs_msg_dds__JogCommand__desc, false);
STAR_DDS_WIRE(view_msgs::Path, PathDds, nav_msgs_msg_dds__Path__desc, true);
STAR_DDS_WIRE(view_msgs::PoseStamped, PoseStampedDds, geometry_msgs_msg_dds__PoseStamped__desc,
              true);
STAR_DDS_WIRE(view_msgs::RobotDescription, StringDds, std_msgs_msg_dds__String__desc, true);
#undef STAR_DDS_WIRE

// Goals from ROS 2 (RViz 2's Goal Pose tool): read beside every ToolMotionCommand subscriber.
inline constexpr const char* kGoalPoseTopic = "rt/goal_pose";
// Their command ids start here, above any id a STAR sender counts to, so that answers on
// arm_status name them apart.
inline constexpr uint64_t kGoalPoseFirstId = uint64_t(1) << 32;
// What a joint-state writer carries in its user data: since when (wall clock, ns) its driver
// publishes, so that two drivers that find each other while both run agree on who came first.
inline constexpr const char* kSinceTag = "star_joint_states_since=";

// One DDS entity, deleted with its children when the holder goes.
class Entity {
 public:
  explicit Entity(dds_entity_t e = 0) : e_(e) {}
  Entity(Entity&& o) noexcept : e_(std::exchange(o.e_, 0)) {}
  Entity& operator=(Entity&& o) noexcept {
    std::swap(e_, o.e_);
    return *this;
  }
  ~Entity() {
    if (e_ > 0) dds_delete(e_);
  }
  dds_entity_t get() const { return e_; }
  bool ok() const { return e_ > 0; }

 private:
  dds_entity_t e_;
};

using Qos = std::unique_ptr<dds_qos_t, void (*)(dds_qos_t*)>;

Qos qos(bool latched, int32_t depth) {
  Qos q(dds_create_qos(), dds_delete_qos);
  dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, depth);
  dds_qset_durability(q.get(), latched ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  return q;
}

Status failure(const std::string& what, dds_return_t rc) {
  return Status::Failure(what + ": " + dds_strretcode(rc));
}

// Takes every sample `reader` holds, up to kMax at a time, and hands each to `use` with whether
// it holds data (not only a key: an instance that went); the loans go back to Cyclone.
template <class F>
void takeEach(dds_entity_t reader, F use) {
  constexpr int kMax = 16;
  void* samples[kMax] = {};
  dds_sample_info_t infos[kMax];
  for (int n; (n = dds_take(reader, samples, infos, kMax, kMax)) > 0;) {
    for (int i = 0; i < n; ++i) use(samples[i], infos[i].valid_data);
    dds_return_loan(reader, samples, n);
    std::fill(samples, samples + kMax, nullptr);  // null: loan again, never write into it
  }
}

// Set once a driver that came first was found (DdsTransport::checkSecondDriver): from then on
// nothing is sent or delivered. Shared, since a publisher may keep its sink a little longer.
using Refused = std::shared_ptr<const std::atomic<bool>>;

template <class T>
class DdsSink final : public VPublisher<T>::Sink {
 public:
  DdsSink(Entity writer, Logger logger, std::string topic, Refused refused)
      : writer_(std::move(writer)),
        logger_(std::move(logger)),
        topic_(std::move(topic)),
        refused_(std::move(refused)) {}
  // Under the publisher's lock: out_ is never shared between two writes.
  void write(const T& sample) override {
    if (refused_->load(std::memory_order_relaxed)) return;
    typename Wire<T>::Dds m{};
    toDds(sample, out_, m);
    if (const dds_return_t rc = dds_write(writer_.get(), &m); rc < 0 && failures_++ == 0)
      logger_->warn("{}: a write failed ({}); later failures are not logged", topic_,
                    dds_strretcode(rc));
  }
  size_t subscribers() const override {
    dds_publication_matched_status_t s{};
    dds_get_publication_matched_status(writer_.get(), &s);
    return s.current_count;
  }

 private:
  Entity writer_;
  Logger logger_;
  std::string topic_;
  Refused refused_;
  Outgoing out_;
  uint64_t failures_ = 0;
};

// A reader and what it delivers to: samples taken in Cyclone's listener thread, converted and
// checked, delivered or refused with a log line.
class ReaderBase {
 public:
  virtual ~ReaderBase() = default;
  virtual dds_entity_t entity() const = 0;
};

template <class T, class D>
class Reader final : public ReaderBase {
 public:
  using Convert = std::function<Status(const D&, T&)>;
  Reader(VSubscriber<T>& sub, Logger logger, std::string topic, Convert convert, Refused refused)
      : sub_(sub),
        logger_(std::move(logger)),
        topic_(std::move(topic)),
        convert_(std::move(convert)),
        refused_(std::move(refused)) {}
  // The reader first, which waits for a listener call under way: nothing uses this after.
  ~Reader() override { reader_ = Entity(); }
  dds_entity_t entity() const override { return reader_.get(); }

  Status open(dds_entity_t participant, dds_entity_t topic, const dds_qos_t* q) {
    std::unique_ptr<dds_listener_t, void (*)(dds_listener_t*)> l(dds_create_listener(this),
                                                                 dds_delete_listener);
    dds_lset_data_available(
        l.get(), [](dds_entity_t r, void* self) { static_cast<Reader*>(self)->take(r); });
    dds_lset_requested_incompatible_qos(
        l.get(), [](dds_entity_t, const dds_requested_incompatible_qos_status_t s, void* self) {
          static_cast<Reader*>(self)->logger_->warn(
              "{}: a writer offers incompatible QoS (policy {}), not matched",
              static_cast<Reader*>(self)->topic_, s.last_policy_id);
        });
    reader_ = Entity(dds_create_reader(participant, topic, q, l.get()));
    if (!reader_.ok()) return failure(topic_ + ": creating the reader", reader_.get());
    return Status::Ok();
  }

 private:
  void take(dds_entity_t r) {
    takeEach(r, [this](const void* raw, bool valid) {
      if (!valid) return;
      // A driver that found it came second delivers nothing more: its arm must not move.
      if (refused_->load(std::memory_order_relaxed)) return;
      T sample;
      if (const Status s = convert_(*static_cast<const D*>(raw), sample); s)
        sub_.deliver(sample);
      else
        logger_->warn("{}: refused a sample: {}", topic_, s.message());
    });
  }

  VSubscriber<T>& sub_;
  Logger logger_;
  std::string topic_;
  Convert convert_;
  Refused refused_;
  Entity reader_;
};

class DdsTransport final : public Transport {
 public:
  DdsTransport() {
    registerProperty(domainId_);
    registerProperty(discoveryWait_);
  }

  const char* name() const override { return "dds"; }

  Status connect(PortBase& port) override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (Status s = start(); !s) return s.prefixed("port '" + port.path() + "'");
    const Status s = bindAny(port);
    return s ? s : s.prefixed("port '" + port.path() + "'");
  }

  void disconnect(PortBase& port) override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (auto it = endpoints_.find(&port); it != endpoints_.end()) {
      for (dds_entity_t e : it->second) graph_.remove(e);
      endpoints_.erase(it);
    }
    readers_.erase(&port);
    if (auto it = clearers_.find(&port); it != clearers_.end()) {
      it->second();
      clearers_.erase(it);
    }
  }

 private:
  Expected<dds_domainid_t> chosenDomain() const {
    if (domainId_.isSet()) return dds_domainid_t(domainId_());
    return domainFromEnvironment();
  }

  Status start() {
    if (participant_.ok()) return Status::Ok();
    // The property's bounds were checked when the deployment gave it; the environment's here.
    const Expected<dds_domainid_t> domain = chosenDomain();
    if (!domain) return domain.status();
    if (!cycloneLog_) cycloneLog_ = std::make_unique<CycloneLog>(logger_);
    // ROS 2 nodes' participants say their security enclave; ROS 2's graph expects one.
    Qos q(dds_create_qos(), dds_delete_qos);
    dds_qset_userdata(q.get(), "enclave=/;", std::strlen("enclave=/;"));
    participant_ = Entity(dds_create_participant(*domain, q.get(), nullptr));
    if (!participant_.ok())
      return failure("the dds transport: creating a participant on domain " +
                         std::to_string(*domain) + " (see CYCLONEDDS_URI)",
                     participant_.get());
    domain_ = *domain;
    dds_get_guid(participant_.get(), &guid_);
    const std::string node = rosNodeName(context().node);
    logger_->info("DDS participant on domain {}, ROS 2 node /{}", domain_, node);
    Status s = graph_.open(participant_.get(), node);
    if (s) s = watchPublications();
    if (!s) participant_ = Entity();  // the next port tries again, and fails the same way
    return s;
  }

  // A peer's writer on a topic read here but of another type never matches, and a second
  // driver's joint states on ours would mix with them: both are seen in DCPSPublication.
  Status watchPublications() {
    std::unique_ptr<dds_listener_t, void (*)(dds_listener_t*)> l(dds_create_listener(this),
                                                                 dds_delete_listener);
    dds_lset_data_available(l.get(), [](dds_entity_t r, void* self) {
      auto* t = static_cast<DdsTransport*>(self);
      takeEach(r, [t](const void* e, bool valid) {
        t->checkPublication(*static_cast<const dds_builtintopic_endpoint_t*>(e), valid);
      });
    });
    watch_ = Entity(
        dds_create_reader(participant_.get(), DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, l.get()));
    if (!watch_.ok()) return failure("the dds transport: reading DCPSPublication", watch_.get());
    return Status::Ok();
  }

  // One endpoint in DCPSPublication: `valid` false when it went (only its key is there).
  void checkPublication(const dds_builtintopic_endpoint_t& e, bool valid) {
    std::lock_guard<std::mutex> lock(typesMutex_);
    if (!valid) {
      for (auto& [topic, writers] : jointStateWriters_) writers.erase(guidText(e.key));
      return;
    }
    if (!e.topic_name || !e.type_name) return;
    if (std::memcmp(e.participant_key.v, guid_.v, sizeof guid_.v) == 0) return;  // ours
    const auto it = readTypes_.find(e.topic_name);
    if (it != readTypes_.end() && it->second != e.type_name)
      logger_->warn("a peer publishes {} as {}; it is read here as {}: its samples are ignored",
                    e.topic_name, e.type_name, it->second);
    if (std::strcmp(e.type_name, sensor_msgs_msg_dds__JointState__desc.m_typename) != 0) return;
    const ForeignWriter w{e.participant_key, sinceOf(e.qos)};
    // Kept, for a topic we begin to publish joint states on later (claimJointStates).
    jointStateWriters_[e.topic_name][guidText(e.key)] = w;
    if (const auto own = jointStatesSince_.find(e.topic_name); own != jointStatesSince_.end())
      checkSecondDriver(e.topic_name, w, own->second);
  }

  struct ForeignWriter {
    dds_guid_t participant{};
    std::optional<int64_t> since;  // none: not a STAR driver's
  };

  static std::string guidText(const dds_guid_t& g) {
    return std::string(reinterpret_cast<const char*>(g.v), sizeof g.v);
  }

  // Two drivers of one arm that find each other while both run (started at once, or a network
  // joined): the one that began publishing later refuses, the other goes on alone. Under
  // typesMutex_.
  void checkSecondDriver(const std::string& topic, const ForeignWriter& w, int64_t ownSince) {
    const std::string where = topic + " on DDS domain " + std::to_string(domain_);
    if (!w.since) {
      logger_->warn(
          "a peer that is no STAR driver also publishes {}: two arm states on one "
          "topic; this driver goes on",
          where);
      return;
    }
    const bool otherFirst =
        *w.since < ownSince ||
        (*w.since == ownSince && std::memcmp(w.participant.v, guid_.v, sizeof guid_.v) < 0);
    if (!otherFirst) {
      logger_->warn(
          "a second driver appeared: it publishes {}, {:.3f} s after this one; it "
          "refuses, this driver goes on",
          where, double(*w.since - ownSince) * 1e-9);
      return;
    }
    if (refused_->exchange(true)) return;
    const std::string why = "another driver has published " + where + " since " +
                            std::to_string(double(ownSince - *w.since) * 1e-9) +
                            " s before this one (a second driver for this arm): this one "
                            "refuses to go on and takes no more commands";
    logger_->error("{}", why);
    if (context().fail) context().fail(why);
  }

  static std::optional<int64_t> sinceOf(const dds_qos_t* q) {
    void* data = nullptr;
    size_t size = 0;
    if (!q || !dds_qget_userdata(q, &data, &size) || !data) return std::nullopt;
    const std::string text(static_cast<const char*>(data), size);
    dds_free(data);
    const size_t at = text.find(kSinceTag);
    if (at == std::string::npos) return std::nullopt;
    return std::strtoll(text.c_str() + at + std::strlen(kSinceTag), nullptr, 10);
  }

  static Expected<dds_domainid_t> domainFromEnvironment() {
    const char* env = std::getenv("ROS_DOMAIN_ID");
    if (!env || !*env) return dds_domainid_t(0);
    char* end = nullptr;
    const long id = std::strtol(env, &end, 10);
    if (*end || id < 0 || id > kLastDomain)
      return Status::Failure("the dds transport: environment variable ROS_DOMAIN_ID='" +
                             std::string(env) + "' is not a domain id from 0 to 232");
    return dds_domainid_t(id);
  }

  Status bindAny(PortBase& port) {
    const auto& t = port.type();
    if (t == typeid(mm::JointState)) return bind<mm::JointState>(port);
    if (t == typeid(mm::JointTrajectory)) return bind<mm::JointTrajectory>(port);
    if (t == typeid(mm::ToolMotionCommand)) return bind<mm::ToolMotionCommand>(port);
    if (t == typeid(mm::ArmStatus)) return bind<mm::ArmStatus>(port);
    if (t == typeid(mm::PlannedTrajectory)) return bind<mm::PlannedTrajectory>(port);
    if (t == typeid(mm::StopCommand)) return bind<mm::StopCommand>(port);
    if (t == typeid(mm::RecoverCommand)) return bind<mm::RecoverCommand>(port);
    if (t == typeid(mm::JogCommand)) return bind<mm::JogCommand>(port);
    if (t == typeid(view_msgs::Path)) return publishOnly<view_msgs::Path>(port);
    if (t == typeid(view_msgs::PoseStamped)) return publishOnly<view_msgs::PoseStamped>(port);
    if (t == typeid(view_msgs::RobotDescription))
      return publishOnly<view_msgs::RobotDescription>(port);
    return Status::Failure("the dds transport has no DDS type for " + port.typeName());
  }

  static std::string ddsTopic(const std::string& topic) {
    return "rt/" + (topic.rfind('/', 0) == 0 ? topic.substr(1) : topic);
  }

  Expected<Entity> topic(const dds_topic_descriptor_t& desc, const std::string& name) {
    Entity t(dds_create_topic(participant_.get(), &desc, name.c_str(), nullptr, nullptr));
    if (!t.ok()) return failure(name + ": creating the topic (" + desc.m_typename + ")", t.get());
    return t;
  }

  template <class T>
  Status bind(PortBase& port) {
    if (port.direction() == PortBase::Direction::Publisher) return advertise<T>(port);
    auto& sub = static_cast<VSubscriber<T>&>(port);
    using D = typename Wire<T>::Dds;
    const Status s = subscribe<T, D>(sub, ddsTopic(port.topic()), Wire<T>::desc(),
                                     [](const D& m, T& out) { return fromDds(m, out); });
    if (!s || !std::is_same_v<T, mm::ToolMotionCommand>) return s;
    // Beside the project's command type, the standard goal of ROS 2 tools.
    return subscribe<T, PoseStampedDds>(
        sub, kGoalPoseTopic, geometry_msgs_msg_dds__PoseStamped__desc,
        [next = kGoalPoseFirstId](const PoseStampedDds& m, T& out) mutable {
          if constexpr (std::is_same_v<T, mm::ToolMotionCommand>) {
            const Status ok = goalFromDds(m, next, out);
            if (ok) ++next;
            return ok;
          } else {
            return Status::Failure("not a command port");
          }
        });
  }

  template <class T>
  Status publishOnly(PortBase& port) {
    if (port.direction() == PortBase::Direction::Publisher) return advertise<T>(port);
    return Status::Failure("the dds transport sends " + port.typeName() +
                           " to viewers such as RViz 2 but receives none");
  }

  template <class T>
  Status advertise(PortBase& port) {
    const std::string name = ddsTopic(port.topic());
    Expected<Entity> t = topic(Wire<T>::desc(), name);
    if (!t) return t.status();
    const Qos q = qos(Wire<T>::kLatched, Wire<T>::kLatched ? 1 : 10);
    if constexpr (std::is_same_v<T, mm::JointState>)
      if (Status s = claimJointStates(t->get(), name, q.get()); !s) return s;
    Entity w(dds_create_writer(participant_.get(), t->get(), q.get(), nullptr));
    if (!w.ok()) return failure(name + ": creating the writer", w.get());
    endpoints_[&port].push_back(w.get());
    graph_.add(w.get(), false);
    auto& pub = static_cast<VPublisher<T>&>(port);
    pub.addSink(std::make_unique<DdsSink<T>>(std::move(w), logger_, name, refused_));
    clearers_[&port] = [&pub] { pub.clearSinks(); };
    topics_.push_back(std::move(*t));
    return Status::Ok();
  }

  // A publisher of joint states: none other may be on its topic (checkNoOtherWriter), and its
  // writer says since when it publishes (kSinceTag), for a driver that appears later.
  Status claimJointStates(dds_entity_t topic, const std::string& name, dds_qos_t* q) {
    if (Status s = checkNoOtherWriter(topic, name); !s) return s;
    std::lock_guard<std::mutex> lock(typesMutex_);
    if (!jointStateWriters_[name].empty()) return secondDriverAtStart(name);
    const auto since = std::chrono::duration_cast<std::chrono::nanoseconds>(
                           std::chrono::system_clock::now().time_since_epoch())
                           .count();
    const std::string tag = kSinceTag + std::to_string(since) + ";";
    dds_qset_userdata(q, tag.data(), tag.size());
    jointStatesSince_.emplace(name, since);
    return Status::Ok();
  }

  template <class T, class D>
  Status subscribe(VSubscriber<T>& sub, const std::string& name, const dds_topic_descriptor_t& desc,
                   typename Reader<T, D>::Convert convert) {
    Expected<Entity> t = topic(desc, name);
    if (!t) return t.status();
    const Semantics& sem = sub.semantics();
    const auto depth = int32_t(sem.kind == Semantics::Kind::Latest ? 1 : sem.depth);
    const Qos q = qos(Wire<T>::kLatched && std::is_same_v<D, typename Wire<T>::Dds>, depth);
    auto reader = std::make_unique<Reader<T, D>>(sub, logger_, name, std::move(convert), refused_);
    if (Status s = reader->open(participant_.get(), t->get(), q.get()); !s) return s;
    endpoints_[&sub].push_back(reader->entity());
    graph_.add(reader->entity(), true);
    readers_[&sub].push_back(std::move(reader));
    topics_.push_back(std::move(*t));
    std::lock_guard<std::mutex> types(typesMutex_);
    readTypes_[name] = desc.m_typename;
    return Status::Ok();
  }

  // Two arms' states on one topic would mix: a publisher of joint states that finds another
  // participant's writer on its topic within DiscoveryWait refuses to start (a second driver
  // for the same arm).
  Status checkNoOtherWriter(dds_entity_t topic, const std::string& name) {
    const Qos q = qos(false, 1);
    Entity probe(dds_create_reader(participant_.get(), topic, q.get(), nullptr));
    if (!probe.ok()) return failure(name + ": creating the discovery probe", probe.get());
    const auto end =
        std::chrono::steady_clock::now() + std::chrono::duration<double>(discoveryWait_());
    while (std::chrono::steady_clock::now() < end) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      if (otherWriterMatched(probe.get())) return secondDriverAtStart(name);
    }
    return Status::Ok();
  }

  Status secondDriverAtStart(const std::string& name) const {
    return Status::Failure("another participant on DDS domain " + std::to_string(domain_) +
                           " already publishes " + name +
                           " (a second driver for this arm?): refusing to publish a second arm "
                           "state on it");
  }

  bool otherWriterMatched(dds_entity_t probe) const {
    dds_instance_handle_t handles[16];
    const dds_return_t n = dds_get_matched_publications(probe, handles, 16);
    for (dds_return_t i = 0; i < n && i < 16; ++i) {
      dds_builtintopic_endpoint_t* e = dds_get_matched_publication_data(probe, handles[i]);
      if (!e) continue;
      const bool foreign = std::memcmp(e->participant_key.v, guid_.v, sizeof guid_.v) != 0;
      dds_builtintopic_free_endpoint(e);
      if (foreign) return true;
    }
    return false;
  }

  // 232 is the last domain whose RTPS ports fit in 16 bits.
  static constexpr int kLastDomain = 232;

  std::mutex mutex_;
  Logger logger_ = makeLogger("dds");
  VProperty<int> domainId_{"DomainId", 0, "",
                           "the DDS domain, as ROS 2's ROS_DOMAIN_ID (which is used when this is "
                           "not set)",
                           valid::inRange(0, kLastDomain)};
  VProperty<double> discoveryWait_{
      "DiscoveryWait", 1.0, "s",
      "how long a publisher of joint states looks for another driver's on its topic before it "
      "publishes (a later one is noticed while running too)",
      valid::inRange(0.0, 10.0)};
  std::unique_ptr<CycloneLog> cycloneLog_;  // before the participant: it logs until the end
  Entity participant_;
  dds_domainid_t domain_ = 0;
  dds_guid_t guid_{};
  std::shared_ptr<std::atomic<bool>> refused_ = std::make_shared<std::atomic<bool>>(false);
  NodeGraph graph_;  // after the participant: deleted before it
  std::vector<Entity> topics_;
  std::map<PortBase*, std::vector<std::unique_ptr<ReaderBase>>> readers_;
  std::map<PortBase*, std::vector<dds_entity_t>> endpoints_;  // for the node graph
  std::map<PortBase*, std::function<void()>> clearers_;
  std::mutex typesMutex_;  // the publication watch reads these in Cyclone's thread
  std::map<std::string, std::string> readTypes_;     // topic -> the DDS type read on it
  std::map<std::string, int64_t> jointStatesSince_;  // topic -> since when we publish on it
  // topic -> others' joint-state writers on it, by their GUID
  std::map<std::string, std::map<std::string, ForeignWriter>> jointStateWriters_;
  Entity watch_;  // last: deleted first, before what its listener uses
};

}  // namespace star::dds_transport

STAR_EXPORT_PLUGIN(star::dds_transport::DdsTransport, star::Transport)
