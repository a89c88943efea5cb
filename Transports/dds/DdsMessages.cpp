#include "DdsMessages.hpp"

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

void toDds(const mm::ToolMotionCommand& c, Outgoing& /*out*/, ToolMotionCommandDds& m) {
  m = {c.id,          toDds(c.target), uint8_t(c.motion),
       c.speed_scale, uint8_t(c.mode), issuedToDds(c.issued_at)};
}

// A motion or mode outside the enumerators is carried as it came: the driver refuses it with
// its number (the driver contract), never taken for another one.
Status fromDds(const ToolMotionCommandDds& m, mm::ToolMotionCommand& c) {
  c = mm::ToolMotionCommand{m.id,
                            fromDds(m.target),
                            mm::ToolMotionCommand::Motion(m.motion),
                            m.speed_scale,
                            mm::ToolMotionCommand::Mode(m.mode),
                            issuedFromDds(m.issued_at)};
  return Status::Ok();
}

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
  m.command_id = s.command_id;
  m.waypoint = uint32_t(s.waypoint), m.waypoints = uint32_t(s.waypoints);
  m.progress = s.progress;
  m.tcp = toDds(s.tcp);
  m.distance_to_goal_m = s.distance_to_goal_m;
  m.max_path_deviation_m = s.max_path_deviation_m;
  m.planned_max_path_deviation_m = s.planned_max_path_deviation_m;
  m.duration_s = s.duration_s, m.planned_duration_s = s.planned_duration_s;
  viewDoubles(m.joints, s.joints);
  m.reason = text(s.reason);
}

Status fromDds(const ArmStatusDds& m, mm::ArmStatus& s) {
  using State = mm::ArmStatus::State;
  s = mm::ArmStatus{};
  // A state outside the enumerators is an error, never taken for another.
  s.state = m.state <= uint8_t(State::Error) ? State(m.state) : State::Error;
  s.command_id = m.command_id;
  s.waypoint = m.waypoint, s.waypoints = m.waypoints;
  s.progress = m.progress;
  s.tcp = fromDds(m.tcp);
  s.distance_to_goal_m = m.distance_to_goal_m;
  s.max_path_deviation_m = m.max_path_deviation_m;
  s.planned_max_path_deviation_m = m.planned_max_path_deviation_m;
  s.duration_s = m.duration_s, s.planned_duration_s = m.planned_duration_s;
  s.joints = doubles(m.joints);
  s.reason = text(m.reason);
  if (m.state > uint8_t(State::Error))
    s.reason = "unknown state " + std::to_string(m.state) + ": " + s.reason;
  return Status::Ok();
}

void toDds(const mm::PlannedTrajectory& p, Outgoing& out, PlannedTrajectoryDds& m) {
  m = PlannedTrajectoryDds{};
  m.id = p.id;
  m.awaiting_execute = p.awaiting_execute;
  viewDoubles(m.start_joints, p.start_joints);
  toDds(p.trajectory, out, m.trajectory);
  out.tcp.resize(p.tcp_path.size());
  for (size_t i = 0; i < p.tcp_path.size(); ++i) out.tcp[i] = toDds(p.tcp_path[i]);
  view(m.tcp_path, out.tcp.data(), out.tcp.size());
}

Status fromDds(const PlannedTrajectoryDds& m, mm::PlannedTrajectory& p) {
  p = mm::PlannedTrajectory{};
  if (Status s = fromDds(m.trajectory, p.trajectory); !s) return s.prefixed("planned trajectory");
  p.id = m.id;
  p.awaiting_execute = m.awaiting_execute;
  p.start_joints = doubles(m.start_joints);
  for (uint32_t i = 0; i < m.tcp_path._length; ++i)
    p.tcp_path.push_back(fromDds(m.tcp_path._buffer[i]));
  return Status::Ok();
}

void toDds(const mm::StopCommand& c, Outgoing& /*out*/, StopCommandDds& m) {
  m = {text(c.source), issuedToDds(c.issued_at)};
}
Status fromDds(const StopCommandDds& m, mm::StopCommand& c) {
  c = mm::StopCommand{text(m.source), issuedFromDds(m.issued_at)};
  return Status::Ok();
}
void toDds(const mm::RecoverCommand& c, Outgoing& /*out*/, RecoverCommandDds& m) {
  m = {text(c.source)};
}
Status fromDds(const RecoverCommandDds& m, mm::RecoverCommand& c) {
  c = mm::RecoverCommand{text(m.source)};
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

}  // namespace star::dds_transport
