#pragma once
// The framework's messages as the DDS types ROS 2 puts on the wire (the C structs idlc generates
// from idl/), and back. Outgoing structs point into the sample and into an Outgoing kept by the
// sender, so that nothing is copied twice and a steady stream of samples of one size allocates
// nothing here. Incoming samples are checked: what a framework message cannot hold (sizes that
// disagree, a pose that is no rotation, a goal in another frame) is a failure naming the field,
// never a sample delivered.
#include <builtin_interfaces/msg/Duration.h>
#include <builtin_interfaces/msg/Time.h>
#include <dds/dds.h>
#include <geometry_msgs/msg/PoseStamped.h>
#include <nav_msgs/msg/Path.h>
#include <rmw_dds_common/msg/ParticipantEntitiesInfo.h>
#include <sensor_msgs/msg/JointState.h>
#include <star_msgs/msg/ArmStatus.h>
#include <star_msgs/msg/JogCommand.h>
#include <star_msgs/msg/PlannedTrajectory.h>
#include <star_msgs/msg/RecoverCommand.h>
#include <star_msgs/msg/StopCommand.h>
#include <star_msgs/msg/ToolMotionCommand.h>
#include <std_msgs/msg/String.h>
#include <trajectory_msgs/msg/JointTrajectory.h>

#include <cstdint>
#include <string>
#include <vector>

#include "star/Status.hpp"
#include "star/manipulation_msgs/ArmStatus.hpp"
#include "star/manipulation_msgs/DriverCommands.hpp"
#include "star/manipulation_msgs/JogCommand.hpp"
#include "star/manipulation_msgs/JointState.hpp"
#include "star/manipulation_msgs/JointTrajectory.hpp"
#include "star/manipulation_msgs/PlannedTrajectory.hpp"
#include "star/manipulation_msgs/ToolMotionCommand.hpp"
#include "star/view_msgs/Path.hpp"
#include "star/view_msgs/PoseStamped.hpp"
#include "star/view_msgs/RobotDescription.hpp"

namespace star::dds_transport {

namespace mm = manipulation_msgs;

using TimeDds = builtin_interfaces_msg_dds__Time_;
using DurationDds = builtin_interfaces_msg_dds__Duration_;
using HeaderDds = std_msgs_msg_dds__Header_;
using StringDds = std_msgs_msg_dds__String_;
using PoseDds = geometry_msgs_msg_dds__Pose_;
using PoseStampedDds = geometry_msgs_msg_dds__PoseStamped_;
using PathDds = nav_msgs_msg_dds__Path_;
using JointStateDds = sensor_msgs_msg_dds__JointState_;
using TrajectoryPointDds = trajectory_msgs_msg_dds__JointTrajectoryPoint_;
using JointTrajectoryDds = trajectory_msgs_msg_dds__JointTrajectory_;
using ToolMotionCommandDds = star_msgs_msg_dds__ToolMotionCommand_;
using ArmStatusDds = star_msgs_msg_dds__ArmStatus_;
using PlannedTrajectoryDds = star_msgs_msg_dds__PlannedTrajectory_;
using StopCommandDds = star_msgs_msg_dds__StopCommand_;
using RecoverCommandDds = star_msgs_msg_dds__RecoverCommand_;
using JogCommandDds = star_msgs_msg_dds__JogCommand_;
using GidDds = rmw_dds_common_msg_dds__Gid_;
using NodeEntitiesInfoDds = rmw_dds_common_msg_dds__NodeEntitiesInfo_;
using ParticipantEntitiesInfoDds = rmw_dds_common_msg_dds__ParticipantEntitiesInfo_;

// The frame goals are planned in: the P-Rob 3's URDF root. A goal pose may name it or no frame.
inline constexpr const char* kBaseFrame = "base_link";

// What outgoing structs point into besides the sample itself; kept by the sender between writes.
struct Outgoing {
  std::vector<char*> names;
  std::vector<TrajectoryPointDds> points;
  std::vector<PoseStampedDds> poses;
  std::vector<PoseDds> tcp;
  std::string frame;
  std::vector<GidDds> readers, writers;  // ros_discovery_info's
  NodeEntitiesInfoDds node{};
};

// What ros_discovery_info says of a participant (NodeGraph.hpp): one node, with the GUIDs of
// its readers and writers.
struct ParticipantNodes {
  dds_guid_t participant{};
  std::string node_namespace = "/", node_name;
  std::vector<dds_guid_t> readers, writers;
};

// Wall-clock seconds (ROS 2 stamps are system time), and the two clocks apart: samples that
// arrive are stamped with the local steady clock (the realtime clock's time base), and the time
// a command was issued crosses as wall-clock time, so that a stop and a command keep their order
// between machines whose clocks are synchronised (0 stays 0: "unknown").
double wallNow();
double steadyNow();
TimeDds toTime(double wall_s);
double fromTime(const TimeDds& t);
TimeDds issuedToDds(double steady_s);
double issuedFromDds(const TimeDds& t);
DurationDds toDuration(double s);
double fromDuration(const DurationDds& d);

PoseDds toDds(const Transform3D& t);
// A quaternion that is not finite or of zero length is no rotation: NaN, which receivers refuse.
Transform3D fromDds(const PoseDds& p);

// A framework message to the DDS sample it is sent as, and a received sample back (checked).
#define STAR_DDS_BOTH_WAYS(T, D)                   \
  void toDds(const T& value, Outgoing& out, D& m); \
  Status fromDds(const D& m, T& value)

STAR_DDS_BOTH_WAYS(mm::JointState, JointStateDds);
// command_id and straight_line travel in header.frame_id ("star:<id>:line" or ":joint"), as
// over ROS 1, so that a view in another process knows which command a trajectory executes.
STAR_DDS_BOTH_WAYS(mm::JointTrajectory, JointTrajectoryDds);
STAR_DDS_BOTH_WAYS(mm::ToolMotionCommand, ToolMotionCommandDds);
STAR_DDS_BOTH_WAYS(mm::ArmStatus, ArmStatusDds);
STAR_DDS_BOTH_WAYS(mm::PlannedTrajectory, PlannedTrajectoryDds);
STAR_DDS_BOTH_WAYS(mm::StopCommand, StopCommandDds);
STAR_DDS_BOTH_WAYS(mm::RecoverCommand, RecoverCommandDds);
// A frame outside the enumerators is carried as it came: the driver refuses it with its number.
STAR_DDS_BOTH_WAYS(mm::JogCommand, JogCommandDds);
#undef STAR_DDS_BOTH_WAYS

// A goal pose as RViz 2's Goal Pose tool sends it: a LINEAR plan-and-execute command with `id`,
// in kBaseFrame (or no frame) only.
Status goalFromDds(const PoseStampedDds& m, uint64_t id, mm::ToolMotionCommand& c);

// A viewer's messages, publish only: stamped with the wall clock when sent.
void toDds(const view_msgs::Path& p, Outgoing& out, PathDds& m);
void toDds(const view_msgs::PoseStamped& p, Outgoing& out, PoseStampedDds& m);
void toDds(const view_msgs::RobotDescription& d, Outgoing& out, StringDds& m);

// ros_discovery_info's sample; the GUIDs' bytes as they are (a ROS 2 gid is the DDS GUID).
void toDds(const ParticipantNodes& p, Outgoing& out, ParticipantEntitiesInfoDds& m);

}  // namespace star::dds_transport
