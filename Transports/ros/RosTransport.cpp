// The ROS transport (plugin star_transport_ros): a framework port whose cfg names transport
// "ros" is a ROS 1 topic of the same name. Standard types where they exist, so that rostopic,
// rosbag and RViz work on the same topics: joint_state as sensor_msgs/JointState,
// joint_trajectory as trajectory_msgs/JointTrajectory; ToolMotionCommand, ArmStatus,
// PlannedTrajectory, StopCommand, RecoverCommand and JogCommand as the project's
// star_manipulation_msgs. A
// viewer's messages (star::view_msgs, published by TcpView) go out as what RViz draws:
// nav_msgs/Path, geometry_msgs/PoseStamped, visualization_msgs/MarkerArray, and the robot's
// URDF as the parameter robot_description. ROS is the distributed engine; nothing here is
// home-made beyond the conversions.
#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <star_manipulation_msgs/ArmStatus.h>
#include <star_manipulation_msgs/JogCommand.h>
#include <star_manipulation_msgs/PlannedTrajectory.h>
#include <star_manipulation_msgs/RecoverCommand.h>
#include <star_manipulation_msgs/StopCommand.h>
#include <star_manipulation_msgs/ToolMotionCommand.h>
#include <std_msgs/Header.h>
#include <trajectory_msgs/JointTrajectory.h>
#include <visualization_msgs/MarkerArray.h>

#include <array>
#include <boost/array.hpp>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "star/Plugin.hpp"
#include "star/Topic.hpp"
#include "star/eigen/EigenFrames.hpp"
#include "star/manipulation_msgs/ArmStatus.hpp"
#include "star/manipulation_msgs/DriverCommands.hpp"
#include "star/manipulation_msgs/JogCommand.hpp"
#include "star/manipulation_msgs/JointState.hpp"
#include "star/manipulation_msgs/JointTrajectory.hpp"
#include "star/manipulation_msgs/PlannedTrajectory.hpp"
#include "star/manipulation_msgs/ToolMotionCommand.hpp"
#include "star/ros/MasterUri.hpp"
#include "star/view_msgs/Path.hpp"
#include "star/view_msgs/PoseStamped.hpp"
#include "star/view_msgs/RobotDescription.hpp"
#include "star/view_msgs/Shapes.hpp"

namespace star::ros_transport {

namespace mm = manipulation_msgs;

// --- conversions ---------------------------------------------------------------------------
geometry_msgs::Pose toRos(const Transform3D& t) {
  geometry_msgs::Pose p;
  p.position.x = t.position()[0];
  p.position.y = t.position()[1];
  p.position.z = t.position()[2];
  const Eigen::Quaterniond q(eigenRotation(t));
  p.orientation.w = q.w(), p.orientation.x = q.x(), p.orientation.y = q.y(),
  p.orientation.z = q.z();
  return p;
}

Transform3D fromRos(const geometry_msgs::Pose& p) {
  const auto& o = p.orientation;
  return fromPositionQuaternion({p.position.x, p.position.y, p.position.z},
                                Eigen::Quaterniond(o.w, o.x, o.y, o.z));
}

// Stamps of received samples are the local steady clock at arrival (the RealtimeClock's time
// base), so that "how old is this state" means the same as in process.
double arrival() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// When a command was issued travels as wall-clock time, as ROS stamps do, so that the order of a
// stop and a command holds between machines whose clocks are synchronised (NTP): the local steady
// clock's stamp is moved to the wall clock on the way out and back on the way in. 0 stays 0
// ("unknown": the driver takes the time it reads the message).
ros::Time issuedToRos(double steady) {
  if (!(steady > 0)) return ros::Time(0);
  const double wall = steady - arrival() + ros::WallTime::now().toSec();
  return wall > 0 ? ros::Time(wall) : ros::Time(0);
}
double issuedFromRos(const ros::Time& t) {
  if (t.isZero()) return 0;
  const double steady = t.toSec() - ros::WallTime::now().toSec() + arrival();
  return steady > 0 ? steady : 0;
}

template <bool kToRos, class From, class To>
void copyField(const From& from, To& to);

sensor_msgs::JointState toRos(const mm::JointState& s) {
  sensor_msgs::JointState m;
  m.header.stamp = ros::Time::now();
  m.name = s.names;
  m.position = s.positions;
  m.velocity = s.velocities;
  return m;
}
mm::JointState fromRos(const sensor_msgs::JointState& m) {
  return mm::JointState{arrival(), m.name, m.position, m.velocity};
}

// command_id and straight_line travel in header.frame_id ("star:<id>:line" or "star:<id>:joint"),
// since roscpp overwrites header.seq.
trajectory_msgs::JointTrajectory toRos(const mm::JointTrajectory& t) {
  trajectory_msgs::JointTrajectory m;
  // The stamp is when the command it executes was issued (the driver's stop fence reads it).
  m.header.stamp = t.issued_at > 0 ? issuedToRos(t.issued_at) : ros::Time::now();
  m.header.frame_id =
      "star:" + std::to_string(t.command_id) + (t.straight_line ? ":line" : ":joint");
  m.joint_names = t.joint_names;
  copyField<true>(t.points, m.points);
  return m;
}
mm::JointTrajectory fromRos(const trajectory_msgs::JointTrajectory& m) {
  mm::JointTrajectory t;
  const std::string& f = m.header.frame_id;
  if (f.rfind("star:", 0) == 0) {
    t.command_id = std::strtoull(f.c_str() + 5, nullptr, 10);
    t.straight_line = f.size() >= 5 && f.compare(f.size() - 5, 5, ":line") == 0;
  }
  t.issued_at = issuedFromRos(m.header.stamp);
  t.joint_names = m.joint_names;
  copyField<false>(m.points, t.points);
  return t;
}

// --- the messages that name their fields as their ROS types do ----------------------------
// One list of those names serves both sides and both directions (fields()); copyField converts
// one field into the other side's type, a listed message field by field.
template <class T, class... U>
constexpr bool kOneOf = (std::is_same_v<T, U> || ...);

template <class M>
auto fields(M& m) {
  using T = std::remove_const_t<M>;
  namespace sm = star_manipulation_msgs;
  if constexpr (kOneOf<T, mm::ToolMotionCommand, sm::ToolMotionCommand>)
    return std::tie(m.id, m.target, m.motion, m.speed_scale, m.mode, m.issued_at);
  else if constexpr (kOneOf<T, mm::ArmStatus, sm::ArmStatus>)
    return std::tie(m.state, m.command_id, m.waypoint, m.waypoints, m.progress, m.tcp,
                    m.distance_to_goal_m, m.max_path_deviation_m, m.planned_max_path_deviation_m,
                    m.duration_s, m.planned_duration_s, m.joints, m.reason);
  else if constexpr (kOneOf<T, mm::PlannedTrajectory, sm::PlannedTrajectory>)
    return std::tie(m.id, m.awaiting_execute, m.start_joints, m.trajectory, m.tcp_path);
  else if constexpr (kOneOf<T, mm::StopCommand, sm::StopCommand>)  // who asked and when
    return std::tie(m.source, m.issued_at);
  else if constexpr (kOneOf<T, mm::RecoverCommand, sm::RecoverCommand>)  // who asked
    return std::tie(m.source);
  else if constexpr (kOneOf<T, mm::JogCommand, sm::JogCommand>)
    return std::tie(m.frame, m.velocities, m.twist, m.speed, m.source, m.issued_at);
  else if constexpr (kOneOf<T, mm::JointTrajectoryPoint, trajectory_msgs::JointTrajectoryPoint>)
    return std::tie(m.positions, m.velocities, m.time_from_start);
  else
    return std::tuple<>();  // not listed: a toRos and a fromRos of its own
}

template <class T>
constexpr bool kListed = !std::is_same_v<decltype(fields(std::declval<T&>())), std::tuple<>>;

// A jog's twist: std::array here, boost::array in roscpp's float64[6].
template <class T>
struct IsFixedArray : std::false_type {};
template <class T, size_t N>
struct IsFixedArray<std::array<T, N>> : std::true_type {};
template <class T, size_t N>
struct IsFixedArray<boost::array<T, N>> : std::true_type {};

template <class T>
struct IsVector : std::false_type {};
template <class T, class A>
struct IsVector<std::vector<T, A>> : std::true_type {};

template <bool kToRos, class From, class To, size_t... I>
void copyFields(const From& from, const To& to, std::index_sequence<I...>);

template <bool kToRos, class From, class To>
void copyField(const From& from, To& to) {
  if constexpr (std::is_same_v<From, To>) {
    to = from;
  } else if constexpr (std::is_same_v<To, mm::ArmStatus::State>) {
    // A state outside the enumerators is an error, never taken for another.
    to = from <= uint8_t(To::Error) ? To(from) : To::Error;
  } else if constexpr (std::is_same_v<To, ros::Time>) {
    to = issuedToRos(from);  // the only times they carry: when a command was issued
  } else if constexpr (std::is_same_v<From, ros::Time>) {
    to = issuedFromRos(from);
  } else if constexpr (std::is_same_v<To, ros::Duration>) {
    to = ros::Duration(from);
  } else if constexpr (std::is_same_v<From, ros::Duration>) {
    to = from.toSec();
  } else if constexpr (std::is_arithmetic_v<To> || std::is_enum_v<To>) {
    // A count, a flag, an enumerator: carried as it came (the driver refuses a motion or a mode
    // outside the enumerators, with its number).
    to = static_cast<To>(from);
  } else if constexpr (IsFixedArray<To>::value) {
    static_assert(sizeof(from) == sizeof(to), "fixed-size arrays of one length");
    for (size_t i = 0; i < to.size(); ++i) copyField<kToRos>(from[i], to[i]);
  } else if constexpr (IsVector<To>::value) {
    to.resize(from.size());
    for (size_t i = 0; i < from.size(); ++i) copyField<kToRos>(from[i], to[i]);
  } else if constexpr (kListed<From>) {
    const auto f = fields(from);
    copyFields<kToRos>(f, fields(to), std::make_index_sequence<std::tuple_size_v<decltype(f)>>());
  } else if constexpr (kToRos) {
    to = toRos(from);
  } else {
    to = fromRos(from);
  }
}

template <bool kToRos, class From, class To, size_t... I>
void copyFields(const From& from, const To& to, std::index_sequence<I...>) {
  (copyField<kToRos>(std::get<I>(from), std::get<I>(to)), ...);
}

// --- a viewer's messages (TcpView), publish only ------------------------------------------
// Stamp 0 ("the latest transform"): they are latched, and a latched message's send time is
// older than anything in the TF buffer of an RViz started after it, which would drop it as too
// old to transform.
std_msgs::Header toRos(const view_msgs::Header& h) {
  std_msgs::Header m;
  m.stamp = ros::Time(0);
  m.frame_id = h.frame;
  return m;
}

geometry_msgs::PoseStamped toRos(const view_msgs::PoseStamped& p) {
  geometry_msgs::PoseStamped m;
  m.header = toRos(p.header);
  m.pose = toRos(p.pose);
  return m;
}

nav_msgs::Path toRos(const view_msgs::Path& p) {
  nav_msgs::Path m;
  m.header = toRos(p.header);
  m.poses.resize(p.poses.size());
  for (size_t i = 0; i < p.poses.size(); ++i) {
    m.poses[i].header = m.header;
    m.poses[i].pose = toRos(p.poses[i]);
  }
  return m;
}

// The array replaces what the topic drew before: DELETEALL first, then one marker per shape
// (namespace: the shape's name, which RViz lists; id: its index), so a scene that lost an
// obstacle loses its marker. No `text`: RViz flags text on a solid marker as ignored.
visualization_msgs::MarkerArray toRos(const view_msgs::Shapes& s, const std::string& topic) {
  visualization_msgs::MarkerArray m;
  visualization_msgs::Marker clear;
  clear.header = toRos(s.header);
  clear.ns = topic;
  clear.action = visualization_msgs::Marker::DELETEALL;
  clear.pose.orientation.w = 1;  // RViz warns about a zero quaternion, even on DELETEALL
  m.markers.push_back(clear);
  for (size_t i = 0; i < s.shapes.size(); ++i) {
    const view_msgs::Shape& shape = s.shapes[i];
    visualization_msgs::Marker k;
    k.header = clear.header;
    k.ns = shape.name;
    k.id = int32_t(i);
    using K = view_msgs::Shape::Kind;
    k.type = shape.kind == K::Box      ? visualization_msgs::Marker::CUBE
             : shape.kind == K::Sphere ? visualization_msgs::Marker::SPHERE
                                       : visualization_msgs::Marker::CYLINDER;
    k.action = visualization_msgs::Marker::ADD;
    k.pose = toRos(shape.pose);
    k.scale.x = shape.size[0], k.scale.y = shape.size[1], k.scale.z = shape.size[2];
    k.color.r = shape.rgba[0], k.color.g = shape.rgba[1], k.color.b = shape.rgba[2];
    k.color.a = shape.rgba[3];
    m.markers.push_back(std::move(k));
  }
  return m;
}

template <class T, class RosT>
class RosViewSink final : public VPublisher<T>::Sink {
 public:
  RosViewSink(const ros::Publisher& pub, std::string topic) : pub_(pub), topic_(std::move(topic)) {}
  void write(const T& sample) override {
    if constexpr (std::is_same_v<T, view_msgs::Shapes>)
      pub_.publish(toRos(sample, topic_));
    else
      pub_.publish(toRos(sample));
  }
  size_t subscribers() const override { return pub_.getNumSubscribers(); }

 private:
  ros::Publisher pub_;
  std::string topic_;
};

// robot_description is a parameter, not a topic, in ROS 1: robot_state_publisher and RViz's
// RobotModel read it from the parameter server. Set on each write; no node subscribes to it.
class RosParameterSink final : public VPublisher<view_msgs::RobotDescription>::Sink {
 public:
  explicit RosParameterSink(std::string name) : name_(std::move(name)) {}
  void write(const view_msgs::RobotDescription& d) override { ros::param::set(name_, d.urdf); }
  size_t subscribers() const override { return 0; }

 private:
  std::string name_;
};

// --- the transport -------------------------------------------------------------------------
template <class T, class RosT>
class RosSink final : public VPublisher<T>::Sink {
 public:
  explicit RosSink(const ros::Publisher& pub) : pub_(pub) {}  // ros::Publisher only copies
  void write(const T& sample) override {
    RosT m;
    copyField<true>(sample, m);
    pub_.publish(m);
  }
  // roscpp counts the subscriber links of this process's publisher (remote nodes and, through
  // the intraprocess path, subscribers of this node).
  size_t subscribers() const override { return pub_.getNumSubscribers(); }

 private:
  ros::Publisher pub_;
};

class RosTransport final : public Transport {
 public:
  const char* name() const override { return "ros"; }

  Status connect(PortBase& port) override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (Status s = start(); !s) return s.prefixed("port '" + port.path() + "'");
    if (port.type() == typeid(mm::JointState))
      return bind<mm::JointState, sensor_msgs::JointState>(port, false);
    if (port.type() == typeid(mm::JointTrajectory))
      return bind<mm::JointTrajectory, trajectory_msgs::JointTrajectory>(port, false);
    if (port.type() == typeid(mm::ToolMotionCommand))
      return bind<mm::ToolMotionCommand, star_manipulation_msgs::ToolMotionCommand>(port, false);
    if (port.type() == typeid(mm::ArmStatus))  // latched: a late subscriber learns the state
      return bind<mm::ArmStatus, star_manipulation_msgs::ArmStatus>(port, true);
    if (std::optional<Status> s = connectView(port)) return *s;
    if (std::optional<Status> s = bindDriverContract(port)) return *s;
    return Status::Failure("port '" + port.path() + "': the ros transport has no ROS type for " +
                           port.typeName());
  }

  void disconnect(PortBase& port) override {
    std::lock_guard<std::mutex> lock(mutex_);
    subscribers_.erase(&port);
    auto it = clearers_.find(&port);
    if (it != clearers_.end()) {
      it->second();
      clearers_.erase(it);
    }
  }

  ~RosTransport() override {
    if (spinner_) spinner_->stop();
  }

 private:
  Status start() {
    if (nh_) return Status::Ok();
    if (!ros::isInitialized()) {
      // roscpp ends the process (ROS_BREAK) on a missing or malformed master URI.
      const char* env = std::getenv("ROS_MASTER_URI");
      if (!env)
        return Status::Failure(
            "the ros transport needs the environment variable ROS_MASTER_URI (e.g. "
            "http://localhost:11311; source scripts/ros-master.sh for a local master)");
      if (const Status bad = ros_master::checkMasterUri(env); !bad)
        return bad.prefixed("the ros transport: environment variable ROS_MASTER_URI");
      int argc = 0;
      ros::init(argc, nullptr, "star",
                ros::init_options::NoSigintHandler | ros::init_options::AnonymousName |
                    ros::init_options::NoRosout);
    }
    if (!ros::master::check())
      return Status::Failure("the ros transport finds no ROS master at " + ros::master::getURI() +
                             " (set ROS_MASTER_URI)");
    if (!ros::isStarted()) ros::start();
    nh_ = std::make_unique<ros::NodeHandle>();
    spinner_ = std::make_unique<ros::AsyncSpinner>(1);
    spinner_->start();
    return Status::Ok();
  }

  // A viewer's ports: publishers only (RViz is the reader), latched so that an RViz started
  // later draws the last plan, goal and scene at once. nullopt: not a viewer's type.
  std::optional<Status> connectView(PortBase& port) {
    if (port.type() == typeid(view_msgs::Path))
      return advertiseView<view_msgs::Path, nav_msgs::Path>(port);
    if (port.type() == typeid(view_msgs::PoseStamped))
      return advertiseView<view_msgs::PoseStamped, geometry_msgs::PoseStamped>(port);
    if (port.type() == typeid(view_msgs::Shapes))
      return advertiseView<view_msgs::Shapes, visualization_msgs::MarkerArray>(port);
    if (port.type() != typeid(view_msgs::RobotDescription)) return std::nullopt;
    if (Status s = publishOnly(port); !s) return s;
    auto& pub = static_cast<VPublisher<view_msgs::RobotDescription>&>(port);
    pub.addSink(std::make_unique<RosParameterSink>(port.topic()));
    clearers_[&port] = [&pub] { pub.clearSinks(); };
    return Status::Ok();
  }

  static Status publishOnly(const PortBase& port) {
    if (port.direction() == PortBase::Direction::Publisher) return Status::Ok();
    return Status::Failure("port '" + port.path() + "': the ros transport sends " +
                           port.typeName() + " to viewers such as RViz but receives none");
  }

  template <class T, class RosT>
  Status advertiseView(PortBase& port) {
    if (Status s = publishOnly(port); !s) return s;
    auto& pub = static_cast<VPublisher<T>&>(port);
    pub.addSink(std::make_unique<RosViewSink<T, RosT>>(
        nh_->advertise<RosT>(port.topic(), 10, /*latch=*/true), port.topic()));
    clearers_[&port] = [&pub] { pub.clearSinks(); };
    return Status::Ok();
  }

  // The plan / execute / stop / recover types; nullopt: not one of them.
  std::optional<Status> bindDriverContract(PortBase& port) {
    // Latched: a view that connects after the plan was made still sees it.
    if (port.type() == typeid(mm::PlannedTrajectory))
      return bind<mm::PlannedTrajectory, star_manipulation_msgs::PlannedTrajectory>(port, true);
    // Not latched: a stop or recover is for now, never for a driver that starts later.
    if (port.type() == typeid(mm::StopCommand))
      return bind<mm::StopCommand, star_manipulation_msgs::StopCommand>(port, false);
    if (port.type() == typeid(mm::RecoverCommand))
      return bind<mm::RecoverCommand, star_manipulation_msgs::RecoverCommand>(port, false);
    // Not latched either: a jog is "move while I hold", never for a driver that starts later.
    if (port.type() == typeid(mm::JogCommand))
      return bind<mm::JogCommand, star_manipulation_msgs::JogCommand>(port, false);
    return std::nullopt;
  }

  template <class T, class RosT>
  Status bind(PortBase& port, bool latch) {
    if (port.direction() == PortBase::Direction::Publisher) {
      auto& pub = static_cast<VPublisher<T>&>(port);
      pub.addSink(
          std::make_unique<RosSink<T, RosT>>(nh_->advertise<RosT>(port.topic(), 100, latch)));
      clearers_[&port] = [&pub] { pub.clearSinks(); };
      return Status::Ok();
    }
    auto& sub = static_cast<VSubscriber<T>&>(port);
    const auto& sem = sub.semantics();
    const uint32_t depth = sem.kind == Semantics::Kind::Latest ? 1 : uint32_t(sem.depth);
    subscribers_[&port] =
        nh_->subscribe<RosT>(port.topic(), depth, [&sub](const typename RosT::ConstPtr& m) {
          T sample;
          copyField<false>(*m, sample);
          sub.deliver(sample);
        });
    return Status::Ok();
  }

  std::mutex mutex_;
  std::unique_ptr<ros::NodeHandle> nh_;
  std::unique_ptr<ros::AsyncSpinner> spinner_;
  std::map<PortBase*, ros::Subscriber> subscribers_;
  std::map<PortBase*, std::function<void()>> clearers_;
};

}  // namespace star::ros_transport

STAR_EXPORT_PLUGIN(star::ros_transport::RosTransport, star::Transport)
