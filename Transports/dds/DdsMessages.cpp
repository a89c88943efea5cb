#include "DdsMessages.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "star/eigen/EigenFrames.hpp"

namespace star::dds_transport {

namespace {

// A DDS sequence that views `n` elements at `data` without owning them (_release false: the
// serializer only reads, and nothing frees what the sample owns).
template <class Seq, class E>
void view(Seq& seq, const E* data, size_t n) {
  seq._maximum = seq._length = uint32_t(n);
  seq._buffer = const_cast<E*>(data);
  seq._release = false;
}

template <class Seq>
void viewDoubles(Seq& seq, const std::vector<double>& v) {
  view(seq, v.data(), v.size());
}

template <class Seq>
std::vector<double> doubles(const Seq& seq) {
  return std::vector<double>(seq._buffer, seq._buffer + seq._length);
}

// The names' pointers go into out.names from `first` on; their sequence views that range.
template <class Seq>
void viewNames(Seq& seq, const std::vector<std::string>& names, Outgoing& out) {
  out.names.clear();
  for (const std::string& n : names) out.names.push_back(const_cast<char*>(n.c_str()));
  view(seq, out.names.data(), out.names.size());
}

std::vector<std::string> names(const dds_sequence_string& seq) {
  std::vector<std::string> v;
  v.reserve(seq._length);
  for (uint32_t i = 0; i < seq._length; ++i) v.emplace_back(seq._buffer[i] ? seq._buffer[i] : "");
  return v;
}

char* text(const std::string& s) { return const_cast<char*>(s.c_str()); }
std::string text(const char* s) { return s ? s : ""; }

HeaderDds header(double wall_s, const std::string& frame) { return {toTime(wall_s), text(frame)}; }

bool sizeFits(size_t size, size_t expected) { return size == 0 || size == expected; }

// A command's issue time, in a field list: it crosses between the clocks (issuedToDds).
template <class D>
struct IssuedAt {
  D& seconds;
};
template <class D>
IssuedAt<D> issuedAt(D& seconds) {
  return {seconds};
}

// One field's crossing, each way. The field lists below name each field once for both
// directions; what has no overload here crosses as a number (an enum as its number).
struct Out {  // framework -> DDS: sequences and strings view the message, nothing is copied
  template <class A, class B>
  void operator()(const A& a, B& b) const {
    b = B(a);
  }
  void operator()(const Transform3D& a, PoseDds& b) const { b = toDds(a); }
  void operator()(const std::vector<double>& a, dds_sequence_double& b) const { viewDoubles(b, a); }
  void operator()(const std::string& a, char*& b) const { b = text(a); }
  void operator()(const std::array<double, 6>& a, double (&b)[6]) const {
    std::copy(a.begin(), a.end(), b);
  }
  void operator()(IssuedAt<const double> a, TimeDds& b) const { b = issuedToDds(a.seconds); }
};

struct In {  // DDS -> framework
  template <class A, class B>
  void operator()(A& a, const B& b) const {
    a = A(b);
  }
  void operator()(Transform3D& a, const PoseDds& b) const { a = fromDds(b); }
  void operator()(std::vector<double>& a, const dds_sequence_double& b) const { a = doubles(b); }
  void operator()(std::string& a, char* const& b) const { a = text(b); }
  void operator()(std::array<double, 6>& a, const double (&b)[6]) const {
    std::copy(b, b + 6, a.begin());
  }
  void operator()(IssuedAt<double> a, const TimeDds& b) const { a.seconds = issuedFromDds(b); }
};

// The field lists: `s` a framework message, `m` its DDS sample, `f` Out or In.
#define STAR_DDS_FIELDS(name)          \
  template <class S, class M, class F> \
  void name(S& s, M& m, F f)
STAR_DDS_FIELDS(commandFields) {
  f(s.id, m.id), f(s.target, m.target), f(s.motion, m.motion);
  f(s.speed_scale, m.speed_scale), f(s.mode, m.mode), f(issuedAt(s.issued_at), m.issued_at);
}

STAR_DDS_FIELDS(armStatusFields) {
  f(s.command_id, m.command_id), f(s.waypoint, m.waypoint), f(s.waypoints, m.waypoints);
  f(s.progress, m.progress), f(s.tcp, m.tcp), f(s.distance_to_goal_m, m.distance_to_goal_m);
  f(s.max_path_deviation_m, m.max_path_deviation_m);
  f(s.planned_max_path_deviation_m, m.planned_max_path_deviation_m);
  f(s.duration_s, m.duration_s), f(s.planned_duration_s, m.planned_duration_s);
  f(s.joints, m.joints), f(s.reason, m.reason);
}

STAR_DDS_FIELDS(planFields) {
  f(s.id, m.id), f(s.awaiting_execute, m.awaiting_execute), f(s.start_joints, m.start_joints);
}

STAR_DDS_FIELDS(stopFields) { f(s.source, m.source), f(issuedAt(s.issued_at), m.issued_at); }

STAR_DDS_FIELDS(jogFields) {
  f(s.frame, m.frame), f(s.velocities, m.velocities), f(s.twist, m.twist);
  f(s.speed, m.speed), f(s.source, m.source), f(issuedAt(s.issued_at), m.issued_at);
}

STAR_DDS_FIELDS(recoverFields) { f(s.source, m.source); }
#undef STAR_DDS_FIELDS

// toDds and fromDds of a message whose fields all cross by its field list.
#define STAR_DDS_LISTED(T, D, FIELDS)               \
  void toDds(const T& s, Outgoing& /*out*/, D& m) { \
    m = D{};                                        \
    FIELDS(s, m, Out{});                            \
  }                                                 \
  Status fromDds(const D& m, T& s) {                \
    s = T{};                                        \
    FIELDS(s, m, In{});                             \
    return Status::Ok();                            \
  }

}  // namespace

double wallNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

double steadyNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

TimeDds toTime(double wall_s) {
  if (!(wall_s > 0)) return {0, 0};
  double sec = std::floor(wall_s);
  auto nanosec = uint32_t(std::llround((wall_s - sec) * 1e9));
  if (nanosec >= 1000000000u) sec += 1, nanosec -= 1000000000u;
  return {int32_t(sec), nanosec};
}

double fromTime(const TimeDds& t) { return double(t.sec) + double(t.nanosec) * 1e-9; }

TimeDds issuedToDds(double steady_s) {
  if (!(steady_s > 0)) return {0, 0};
  return toTime(steady_s - steadyNow() + wallNow());
}

double issuedFromDds(const TimeDds& t) {
  if (t.sec == 0 && t.nanosec == 0) return 0;
  const double steady = fromTime(t) - wallNow() + steadyNow();
  return steady > 0 ? steady : 0;
}

DurationDds toDuration(double s) {
  const double sec = std::floor(s);
  auto nanosec = uint32_t(std::llround((s - sec) * 1e9));
  if (nanosec >= 1000000000u) return {int32_t(sec) + 1, nanosec - 1000000000u};
  return {int32_t(sec), nanosec};
}

double fromDuration(const DurationDds& d) { return double(d.sec) + double(d.nanosec) * 1e-9; }

PoseDds toDds(const Transform3D& t) {
  const Eigen::Quaterniond q(eigenRotation(t));
  const auto& p = t.position();
  return {{p[0], p[1], p[2]}, {q.x(), q.y(), q.z(), q.w()}};
}

Transform3D fromDds(const PoseDds& p) {
  const auto& o = p.orientation;
  return fromPositionQuaternion({p.position.x, p.position.y, p.position.z},
                                Eigen::Quaterniond(o.w, o.x, o.y, o.z));
}

void toDds(const mm::JointState& s, Outgoing& out, JointStateDds& m) {
  out.frame.clear();
  m.header = header(wallNow(), out.frame);
  viewNames(m.name, s.names, out);
  viewDoubles(m.position, s.positions);
  viewDoubles(m.velocity, s.velocities);
  view(m.effort, static_cast<const double*>(nullptr), 0);
}

Status fromDds(const JointStateDds& m, mm::JointState& s) {
  if (m.position._length != m.name._length || !sizeFits(m.velocity._length, m.name._length))
    return Status::Failure("joint state: " + std::to_string(m.name._length) + " names, " +
                           std::to_string(m.position._length) + " positions and " +
                           std::to_string(m.velocity._length) + " velocities");
  s = mm::JointState{steadyNow(), names(m.name), doubles(m.position), doubles(m.velocity)};
  return Status::Ok();
}

void toDds(const mm::JointTrajectory& t, Outgoing& out, JointTrajectoryDds& m) {
  out.frame = "star:" + std::to_string(t.command_id) + (t.straight_line ? ":line" : ":joint");
  m.header = {t.issued_at > 0 ? issuedToDds(t.issued_at) : toTime(wallNow()), text(out.frame)};
  viewNames(m.joint_names, t.joint_names, out);
  out.points.resize(t.points.size());
  for (size_t i = 0; i < t.points.size(); ++i) {
    TrajectoryPointDds& p = out.points[i];
    p = TrajectoryPointDds{};
    viewDoubles(p.positions, t.points[i].positions);
    viewDoubles(p.velocities, t.points[i].velocities);
    p.time_from_start = toDuration(t.points[i].time_from_start);
  }
  view(m.points, out.points.data(), out.points.size());
}

Status fromDds(const JointTrajectoryDds& m, mm::JointTrajectory& t) {
  t = mm::JointTrajectory{};
  const std::string frame = text(m.header.frame_id);
  if (frame.rfind("star:", 0) == 0) {
    t.command_id = std::strtoull(frame.c_str() + 5, nullptr, 10);
    t.straight_line = frame.size() >= 5 && frame.compare(frame.size() - 5, 5, ":line") == 0;
  }
  t.issued_at = issuedFromDds(m.header.stamp);
  t.joint_names = names(m.joint_names);
  for (uint32_t i = 0; i < m.points._length; ++i) {
    const TrajectoryPointDds& p = m.points._buffer[i];
    if (p.positions._length != m.joint_names._length ||
        !sizeFits(p.velocities._length, m.joint_names._length))
      return Status::Failure("joint trajectory: point " + std::to_string(i) + " has " +
                             std::to_string(p.positions._length) + " positions and " +
                             std::to_string(p.velocities._length) + " velocities for " +
                             std::to_string(m.joint_names._length) + " joints");
    t.points.push_back(
        {doubles(p.positions), doubles(p.velocities), fromDuration(p.time_from_start)});
  }
  return Status::Ok();
}

// A motion or mode outside the enumerators is carried as it came: the driver refuses it with
// its number (the driver contract), never taken for another one.
STAR_DDS_LISTED(mm::ToolMotionCommand, ToolMotionCommandDds, commandFields)
STAR_DDS_LISTED(mm::StopCommand, StopCommandDds, stopFields)
STAR_DDS_LISTED(mm::JogCommand, JogCommandDds, jogFields)
STAR_DDS_LISTED(mm::RecoverCommand, RecoverCommandDds, recoverFields)
#undef STAR_DDS_LISTED

Status goalFromDds(const PoseStampedDds& m, uint64_t id, mm::ToolMotionCommand& c) {
  const std::string frame = text(m.header.frame_id);
  if (!frame.empty() && frame != kBaseFrame)
    return Status::Failure("goal pose in frame '" + frame + "': goals are taken in " + kBaseFrame +
                           " (or with no frame) only");
  const auto& o = m.pose.orientation;
  const double n2 = o.x * o.x + o.y * o.y + o.z * o.z + o.w * o.w;
  if (!std::isfinite(n2) || n2 < 1e-12)
    return Status::Failure("goal pose: the orientation (" + std::to_string(o.x) + ", " +
                           std::to_string(o.y) + ", " + std::to_string(o.z) + ", " +
                           std::to_string(o.w) + ") is no rotation");
  c = mm::ToolMotionCommand{};
  c.id = id;
  c.target = fromDds(m.pose);
  c.issued_at = issuedFromDds(m.header.stamp);
  return Status::Ok();
}

void toDds(const mm::ArmStatus& s, Outgoing& /*out*/, ArmStatusDds& m) {
  m = ArmStatusDds{};
  m.state = uint8_t(s.state);
  armStatusFields(s, m, Out{});
}

Status fromDds(const ArmStatusDds& m, mm::ArmStatus& s) {
  using State = mm::ArmStatus::State;
  s = mm::ArmStatus{};
  armStatusFields(s, m, In{});
  // A state outside the enumerators is an error, never taken for another.
  s.state = m.state <= uint8_t(State::Error) ? State(m.state) : State::Error;
  if (m.state > uint8_t(State::Error))
    s.reason = "unknown state " + std::to_string(m.state) + ": " + s.reason;
  return Status::Ok();
}

void toDds(const mm::PlannedTrajectory& p, Outgoing& out, PlannedTrajectoryDds& m) {
  m = PlannedTrajectoryDds{};
  planFields(p, m, Out{});
  toDds(p.trajectory, out, m.trajectory);
  out.tcp.resize(p.tcp_path.size());
  for (size_t i = 0; i < p.tcp_path.size(); ++i) out.tcp[i] = toDds(p.tcp_path[i]);
  view(m.tcp_path, out.tcp.data(), out.tcp.size());
}

Status fromDds(const PlannedTrajectoryDds& m, mm::PlannedTrajectory& p) {
  p = mm::PlannedTrajectory{};
  if (Status s = fromDds(m.trajectory, p.trajectory); !s) return s.prefixed("planned trajectory");
  planFields(p, m, In{});
  for (uint32_t i = 0; i < m.tcp_path._length; ++i)
    p.tcp_path.push_back(fromDds(m.tcp_path._buffer[i]));
  return Status::Ok();
}

void toDds(const view_msgs::Path& p, Outgoing& out, PathDds& m) {
  out.frame = p.header.frame;
  m.header = header(wallNow(), out.frame);
  out.poses.resize(p.poses.size());
  for (size_t i = 0; i < p.poses.size(); ++i) out.poses[i] = {m.header, toDds(p.poses[i])};
  view(m.poses, out.poses.data(), out.poses.size());
}

void toDds(const view_msgs::PoseStamped& p, Outgoing& out, PoseStampedDds& m) {
  out.frame = p.header.frame;
  m = {header(wallNow(), out.frame), toDds(p.pose)};
}

void toDds(const view_msgs::RobotDescription& d, Outgoing& /*out*/, StringDds& m) {
  m = {text(d.urdf)};
}

void toDds(const ParticipantNodes& p, Outgoing& out, ParticipantEntitiesInfoDds& m) {
  auto gids = [](const std::vector<dds_guid_t>& guids, std::vector<GidDds>& to) {
    to.resize(guids.size());
    for (size_t i = 0; i < guids.size(); ++i)
      std::memcpy(to[i].data, guids[i].v, sizeof to[i].data);
  };
  gids(p.readers, out.readers);
  gids(p.writers, out.writers);
  // Bounded strings (string<256>) are arrays in the sample: a longer name is cut at 256.
  out.node = NodeEntitiesInfoDds{};
  p.node_namespace.copy(out.node.node_namespace, sizeof out.node.node_namespace - 1);
  p.node_name.copy(out.node.node_name, sizeof out.node.node_name - 1);
  view(out.node.reader_gid_seq, out.readers.data(), out.readers.size());
  view(out.node.writer_gid_seq, out.writers.data(), out.writers.size());
  m = ParticipantEntitiesInfoDds{};
  std::memcpy(m.gid.data, p.participant.v, sizeof m.gid.data);
  view(m.node_entities_info_seq, &out.node, 1);
}

}  // namespace star::dds_transport
