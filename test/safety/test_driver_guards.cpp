// Every guard of ArmDriver triggered on purpose, on the simulated arm and clock, and its effect
// checked on the arm itself: the reason on arm_status names the guard, the arm received stop,
// and nothing reached the arm after it. scripts/mutation-test.sh disables each guard (marked
// `// guard: <name>` in the driver) in turn and requires these tests to fail.
#include <fstream>
#include <limits>

#include "SafetyRig.hpp"

namespace {

using namespace startest;
using ::testing::HasSubstr;
using State = ArmStatus::State;

const std::vector<double> kReady = {0.0, 0.3, 1.3, 0.0, 1.5415927, 0.0};

// After a fault: the driver is in Error and says why; the arm was stopped at the fault and
// again when the activity quit (two stop calls, no setpoint after the first); every setpoint
// the arm accepted was published on joint_command and nothing else; and a second later still
// nothing more has reached the arm.
void expectStoppedAtTheFault(SafetyRig& rig, const std::optional<ArmStatus>& status,
                             const std::string& guard) {
  ASSERT_TRUE(status.has_value()) << "no Done or Error for the command";
  EXPECT_EQ(status->state, State::Error) << status->reason;
  EXPECT_THAT(status->reason, HasSubstr(guard));
  // The component takes its Error state from the failed activity on another thread: a test that
  // stops stepping as soon as the status comes can look before it has.
  for (int i = 0; i < 20 && rig.driver->state() != star::State::Error; ++i) rig.step(0.005);
  EXPECT_EQ(rig.driver->state(), star::State::Error);
  EXPECT_THAT(rig.driver->error().message(), HasSubstr(guard));
  const ArmCallCounts at = rig.counts();
  EXPECT_EQ(at.stops, 2u) << "stop at the fault, and again at quit";
  EXPECT_EQ(at.setpointsSinceStop, 0u);
  EXPECT_EQ(rig.setpoints.size(), at.setpoints);
  const size_t commands = rig.setpoints.size();
  rig.step(1.0);
  const ArmCallCounts later = rig.counts();
  EXPECT_EQ(later.setpoints, at.setpoints);
  EXPECT_EQ(later.refusedSetpoints, at.refusedSetpoints);
  EXPECT_EQ(later.stops, at.stops);
  EXPECT_EQ(rig.setpoints.size(), commands);
}

struct Started {
  SafetyRig rig;
  explicit Started(const std::vector<std::string>& sets = {}) {
    const star::Status c = rig.configure(sets);
    EXPECT_TRUE(c.ok()) << c.message();
    if (c) {
      EXPECT_TRUE(rig.start().ok());
    }
  }
};

// --- the per-setpoint checks ------------------------------------------------------------------

// A trajectory's points are checked against the limits when it arrives, and the setpoints lie
// between them, so no trajectory alone reaches this guard: the limits narrow under a running
// trajectory, through a run-time swap of the kinematics (which the driver allows) to a URDF
// whose joint 1 ends at 0.15 rad.
TEST(SafetyGuards, SetpointOutsideTheLimitsAfterTheLimitsNarrowed) {
  Started s;
  SafetyRig& rig = s.rig;
  const uint64_t id = rig.publish(smoothMove(kReady, 0, 0.3, 1.5));
  rig.step(0.3);
  ASSERT_FALSE(rig.setpoints.empty());
  ASSERT_LT(rig.setpoints.back().positions[0], 0.1);
  const star::Status swapped =
      rig.driver->swapFunctionality(kinematicsWithUrdf(urdfWithJoint1Upper(0.15)));
  ASSERT_TRUE(swapped.ok()) << swapped.message();
  expectStoppedAtTheFault(rig, rig.waitForStatus(id), "outside its limits");
  for (const JointState& c : rig.setpoints) EXPECT_LE(c.positions[0], 0.15);
}

// check() does not bound the velocities, accelerations or jerks of a trajectory, only its
// positions' limits and finiteness: a move of joint 1 along a profile that allows 1.9 rad/s
// (limit 1.745) within its acceleration and jerk limits goes out until the velocity trips.
TEST(SafetyGuards, SetpointVelocityAboveTheLimit) {
  Started s;
  SafetyRig& rig = s.rig;
  const uint64_t id = rig.publish(profileMove(kReady, 0, 2.5, {1.9, 2.0, 20.0}));
  const auto status = rig.waitForStatus(id);
  EXPECT_GT(rig.setpoints.size(), 30u);  // the part below the limit went out
  expectStoppedAtTheFault(rig, status, "velocity above the joint's limit");
  for (const JointState& c : rig.setpoints) EXPECT_LE(std::fabs(c.velocities[0]), kMaxVelocity1);
}

// Points within the limits, at rest, but 0.05 rad apart in 10 ms on joint 1: the cubic between
// them asks for 3000 rad/s^2, and the acceleration guard trips at the setpoint before the jump,
// so that the arm never moves towards it.
TEST(SafetyGuards, AJumpBetweenTwoPointsTripsTheAccelerationBeforeTheJump) {
  Started s;
  SafetyRig& rig = s.rig;
  std::vector<double> ahead = kReady;
  ahead[0] += 0.05;
  const std::vector<double> rest(6, 0.0);
  JointTrajectory t;
  t.points = {{kReady, rest, 0.0}, {kReady, rest, 0.3}, {ahead, rest, 0.31}, {ahead, rest, 1.0}};
  const uint64_t id = rig.publish(t);
  const auto status = rig.waitForStatus(id);
  expectStoppedAtTheFault(rig, status, "rad/s^2 above the joint's limit");
  EXPECT_GT(rig.setpoints.size(), 20u);  // the still part went out
  for (const JointState& c : rig.setpoints) EXPECT_EQ(c.positions[0], kReady[0]);
}

// The arm's drives stop following after 20 setpoints (FreezeAfter): the setpoints run away
// from the measured joints until TrackingTolerance (0.1 rad) trips.
TEST(SafetyGuards, TrackingToleranceWhenTheArmFreezes) {
  Started s({"ArmDriver.ArmInterface.FreezeAfter=20"});
  SafetyRig& rig = s.rig;
  const uint64_t id = rig.publish(smoothMove(kReady, 0, 0.4, 1.5));
  const auto status = rig.waitForStatus(id);
  expectStoppedAtTheFault(rig, status, "(TrackingTolerance)");
  EXPECT_GT(rig.counts().setpoints, 20u);
  // It tripped on the way, not at the end: the last setpoint is short of the goal.
  ASSERT_FALSE(rig.setpoints.empty());
  EXPECT_LT(rig.setpoints.back().positions[0], 0.3);
}

// The arm never moves (frozen from the start), the trajectory is shorter than
// TrackingTolerance: it ends with the arm 0.05 rad off, and SettleTimeout (2 s) trips.
TEST(SafetyGuards, SettleTimeoutWhenTheArmDoesNotArrive) {
  Started s({"ArmDriver.ArmInterface.FreezeAfter=0"});
  SafetyRig& rig = s.rig;
  const uint64_t id = rig.publish(smoothMove(kReady, 0, 0.05, 0.6));
  const auto status = rig.waitForStatus(id);
  expectStoppedAtTheFault(rig, status, "did not settle within 2 s");
  for (const ArmStatus& st : rig.statuses) EXPECT_NE(st.state, State::Done);
}

// --- each bound at its edge: just past it trips, just inside it does not ------------------------
// (scripts/mutation-test.sh widens each bound twofold: only tests this close catch that.)

// Joint 6 (it spins the tool: clear of everything) along a jerk-limited profile whose peak
// velocity, acceleration or jerk is `factor` times the joint's limit, the other two within
// theirs. The profile's points are exact: the setpoints have just these peaks.
JointTrajectory aMoveAtSpeed(double factor) {
  return profileMove(kReady, 5, 2.0, {factor * kMaxVelocity6, 6.0, 60.0});
}
JointTrajectory aMoveAtAcceleration(double factor) {
  return profileMove(kReady, 5, 2.0, {2.5, factor * kMaxAcceleration6, 60.0});
}
JointTrajectory aMoveAtJerk(double factor) {
  return profileMove(kReady, 5, 2.0, {2.5, 6.0, factor * kMaxJerk6});
}

// `outside` (just past a bound) is a fault of `guard`; `inside` (just within it) runs to Done.
void expectTheEdge(const JointTrajectory& outside, const JointTrajectory& inside,
                   const std::string& guard) {
  {
    Started s;
    expectStoppedAtTheFault(s.rig, s.rig.waitForStatus(s.rig.publish(outside)), guard);
  }
  Started s;
  const auto done = s.rig.waitForStatus(s.rig.publish(inside));
  ASSERT_TRUE(done.has_value());
  EXPECT_EQ(done->state, State::Done) << done->reason;
}

// The guards allow 0.1 % over each limit (the rounding of a plan that uses all of it).
TEST(SafetyGuards, SetpointVelocityAtTheEdgeOfTheLimit) {
  expectTheEdge(aMoveAtSpeed(1.002), aMoveAtSpeed(1.0), "velocity above the joint's limit");
}

TEST(SafetyGuards, SetpointAccelerationAtTheEdgeOfTheLimit) {
  expectTheEdge(aMoveAtAcceleration(1.002), aMoveAtAcceleration(1.0), "above the joint's limit");
}

TEST(SafetyGuards, SetpointJerkAtTheEdgeOfTheLimit) {
  expectTheEdge(aMoveAtJerk(1.002), aMoveAtJerk(1.0), "jerk of");
}

// A move far past each: the fault names it, and no setpoint beyond the limit went out.
TEST(SafetyGuards, SetpointAccelerationAboveTheLimit) {
  Started s;
  const uint64_t id = s.rig.publish(aMoveAtAcceleration(1.5));
  expectStoppedAtTheFault(s.rig, s.rig.waitForStatus(id), "rad/s^2 above the joint's limit");
}

TEST(SafetyGuards, SetpointJerkAboveTheLimit) {
  Started s;
  const uint64_t id = s.rig.publish(aMoveAtJerk(1.5));
  expectStoppedAtTheFault(s.rig, s.rig.waitForStatus(id), "rad/s^3 above the joint's limit");
  EXPECT_EQ(s.rig.setpoints.size(), 0u) << "the first setpoint already jerks too hard";
}

// The frozen arm of TrackingToleranceWhenTheArmFreezes: the fault comes at the first setpoint
// past 0.1 rad, not later (a setpoint moves at most 0.0042 rad a period here).
TEST(SafetyGuards, TrackingToleranceTripsAtTheFirstSetpointPastIt) {
  Started s({"ArmDriver.ArmInterface.FreezeAfter=20"});
  const auto status = s.rig.waitForStatus(s.rig.publish(smoothMove(kReady, 0, 0.4, 1.5)));
  expectStoppedAtTheFault(s.rig, status, "(TrackingTolerance)");
  const std::string& why = status->reason;
  const size_t at = why.find(" rad from the measured joint");
  ASSERT_NE(at, std::string::npos) << why;
  const double off = std::stod(why.substr(why.rfind(' ', at - 1) + 1));
  EXPECT_GT(off, 0.1);
  EXPECT_LT(off, 0.105) << why;
}

// SettleTimeout (2 s) trips 2 s after the trajectory's end, within a period or two; not later.
TEST(SafetyGuards, SettleTimeoutTripsWhenItRunsOutNotLater) {
  Started s({"ArmDriver.ArmInterface.FreezeAfter=0"});
  const double sent = star::toSeconds(s.rig.clock.now());
  const uint64_t id = s.rig.publish(smoothMove(kReady, 0, 0.05, 0.6));
  std::optional<ArmStatus> status;
  double faultAt = 0;
  for (int i = 0; i < 800 && !status; ++i) {  // 5 ms steps: the time of the fault to 5 ms
    s.rig.step(0.005);
    for (const ArmStatus& st : s.rig.statuses)
      if (st.command_id == id && st.state == State::Error) status = st;
    faultAt = star::toSeconds(s.rig.clock.now()) - sent;
  }
  expectStoppedAtTheFault(s.rig, status, "did not settle within 2 s");
  EXPECT_GT(faultAt, 0.6 + 2.0);
  EXPECT_LT(faultAt, 0.6 + 2.0 + 0.03);
}

// A trajectory's last point exactly at joint 6's upper limit (2.95833 rad) is run; 1e-4 rad past
// it, the trajectory is refused when it arrives, before any setpoint (a looser check would let it
// start, and the per-setpoint check would stop it only at the limit).
TEST(SafetyGuards, ATrajectoryEndingAtTheEdgeOfTheLimits) {
  const double upper6 = 2.95833;
  {
    Started s;
    const auto status =
        s.rig.waitForStatus(s.rig.publish(smoothMove(kReady, 5, upper6 + 1e-4, 2.5)));
    ASSERT_TRUE(status.has_value());
    EXPECT_EQ(status->state, State::Error);
    EXPECT_THAT(status->reason, HasSubstr("outside its limits"));
    EXPECT_EQ(s.rig.counts().setpoints, 0u);
  }
  Started s;
  const auto done = s.rig.waitForStatus(s.rig.publish(smoothMove(kReady, 5, upper6, 2.5)));
  ASSERT_TRUE(done.has_value());
  EXPECT_EQ(done->state, State::Done) << done->reason;
  ASSERT_FALSE(s.rig.setpoints.empty());
  EXPECT_EQ(s.rig.setpoints.back().positions[5], upper6);
}

// --- the arm's own refusals and failures ------------------------------------------------------

TEST(SafetyGuards, RefusedSetpoint) {
  Started s({"ArmDriver.ArmInterface.RefuseSetpointsAfter=30"});
  SafetyRig& rig = s.rig;
  const uint64_t id = rig.publish(smoothMove(kReady, 0, 0.3, 1.5));
  const auto status = rig.waitForStatus(id);
  expectStoppedAtTheFault(rig, status, "refused the setpoint");
  EXPECT_EQ(rig.counts().setpoints, 30u);
  EXPECT_EQ(rig.counts().refusedSetpoints, 1u);  // the driver did not try again
}

TEST(SafetyGuards, ReadThatFails) {
  Started s({"ArmDriver.ArmInterface.StopAnsweringAfter=40"});
  SafetyRig& rig = s.rig;
  const uint64_t id = rig.publish(smoothMove(kReady, 0, 0.3, 1.5));
  const auto status = rig.waitForStatus(id);
  expectStoppedAtTheFault(rig, status, "reading the arm failed");
  EXPECT_THAT(status->reason, HasSubstr("stopped answering"));
  EXPECT_EQ(rig.counts().reads, 40u);
}

TEST(SafetyGuards, ArmReportingTheWrongNumberOfJoints) {
  Started s({"ArmDriver.ArmInterface.ReportFewerJointsAfter=40"});
  SafetyRig& rig = s.rig;
  const uint64_t id = rig.publish(smoothMove(kReady, 0, 0.3, 1.5));
  const auto status = rig.waitForStatus(id);
  expectStoppedAtTheFault(rig, status, "the arm reported 5 joints, the kinematics has 6");
}

// --- quitting -----------------------------------------------------------------------------------

// Stopping the component mid-motion (what star-deploy does on SIGINT) stops the arm: one stop,
// nothing after it.
TEST(SafetyGuards, QuitMidMotionStopsTheArm) {
  Started s;
  SafetyRig& rig = s.rig;
  rig.publish(smoothMove(kReady, 0, 0.3, 1.5));
  rig.step(0.5);
  const ArmCallCounts moving = rig.counts();
  ASSERT_GT(moving.setpoints, 20u);
  EXPECT_EQ(moving.stops, 0u);
  ASSERT_TRUE(rig.driver->stop().ok());
  const ArmCallCounts stopped = rig.counts();
  EXPECT_EQ(stopped.stops, 1u);
  EXPECT_EQ(stopped.setpointsSinceStop, 0u);
  rig.step(0.5);
  EXPECT_EQ(rig.counts().setpoints, stopped.setpoints);
}

// --- trajectories refused by check(): nothing moves, the driver stays ready ---------------------

// Each bad trajectory is otherwise valid and would move joint 6 from where the arm rests.
struct BadTrajectory {
  const char* name;
  const char* reason;
  std::function<void(JointTrajectory&)> spoil;
};

void PrintTo(const BadTrajectory& b, std::ostream* os) { *os << b.name; }

class Rejected : public ::testing::TestWithParam<BadTrajectory> {};

TEST_P(Rejected, NothingMovesAndTheNextMotionRuns) {
  Started s;
  SafetyRig& rig = s.rig;
  rig.step(0.1);
  const JointState here = rig.jointState();
  JointTrajectory bad = smoothMove(here.positions, 5, 0.2, 1.0);
  bad.joint_names = here.names;
  GetParam().spoil(bad);
  const uint64_t refused = rig.publish(bad);
  const auto rejection = rig.waitForStatus(refused, 1.0);
  ASSERT_TRUE(rejection.has_value()) << "no answer to the bad trajectory";
  EXPECT_EQ(rejection->state, State::Error);
  EXPECT_THAT(rejection->reason, HasSubstr("trajectory rejected: "));
  EXPECT_THAT(rejection->reason, HasSubstr(GetParam().reason));
  rig.step(0.3);
  EXPECT_EQ(rig.counts().setpoints, 0u);
  EXPECT_EQ(rig.counts().stops, 0u);
  const auto done = rig.waitForStatus(rig.publish(smoothMove(here.positions, 0, 0.3, 1.5)));
  ASSERT_TRUE(done.has_value());
  EXPECT_EQ(done->state, State::Done) << done->reason;
  EXPECT_NEAR(done->joints[0], here.positions[0] + 0.3, 1e-3);
  EXPECT_EQ(rig.driver->state(), star::State::Running);
  for (const JointState& c : rig.setpoints) EXPECT_EQ(c.positions[5], here.positions[5]);
}

// One motion at a time: a valid trajectory that comes while another moves is refused, and the
// running one goes on to its goal, even 0.05 s before its end.
TEST(SafetyGuards, ATrajectoryWhileAnotherMovesIsRefusedAndTheRunningOneGoesOn) {
  Started s;
  SafetyRig& rig = s.rig;
  const uint64_t running = rig.publish(smoothMove(kReady, 0, 0.3, 1.5));
  rig.step(1.45);  // moving, 0.05 s before its end
  const JointState here = rig.jointState();
  JointTrajectory other = smoothMove(here.positions, 5, 0.2, 1.0);
  other.joint_names = here.names;
  const auto rejection = rig.waitForStatus(rig.publish(other), 0.2);
  ASSERT_TRUE(rejection.has_value());
  EXPECT_EQ(rejection->state, State::Error);
  EXPECT_THAT(rejection->reason, HasSubstr("is moving"));
  const auto done = rig.waitForStatus(running);
  ASSERT_TRUE(done.has_value());
  EXPECT_EQ(done->state, State::Done) << done->reason;
  EXPECT_NEAR(done->joints[0], 0.3, 1e-3);
  for (const JointState& c : rig.setpoints) EXPECT_EQ(c.positions[5], kReady[5]);
  EXPECT_EQ(rig.counts().stops, 0u);
}

const double kNan = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

INSTANTIATE_TEST_SUITE_P(
    SafetyGuards, Rejected,
    ::testing::Values(
        BadTrajectory{"NoPoint", "trajectory has no point",
                      [](JointTrajectory& t) { t.points.clear(); }},
        BadTrajectory{"OtherJointNames", "joint names are not the arm's",
                      [](JointTrajectory& t) { t.joint_names[5] = "wrist"; }},
        BadTrajectory{"TooFewPositions", "5 joint values for a 6-joint arm",
                      [](JointTrajectory& t) { t.points[3].positions.pop_back(); }},
        BadTrajectory{"TooManyVelocities", "7 velocities for a 6-joint arm",
                      [](JointTrajectory& t) { t.points[3].velocities.push_back(0.0); }},
        BadTrajectory{"NanPosition", "not finite",
                      [](JointTrajectory& t) { t.points[3].positions[5] = kNan; }},
        BadTrajectory{"InfiniteVelocity", "not finite",
                      [](JointTrajectory& t) { t.points[3].velocities[5] = kInf; }},
        BadTrajectory{"TimeGoingBack", "time_from_start does not increase",
                      [](JointTrajectory& t) { t.points[3].time_from_start = 0.01; }},
        // At the edge: two points at the same time (time must strictly increase).
        BadTrajectory{
            "EqualTimes", "time_from_start does not increase",
            [](JointTrajectory& t) { t.points[3].time_from_start = t.points[2].time_from_start; }},
        BadTrajectory{"NanTime", "time_from_start does not increase",
                      [](JointTrajectory& t) { t.points[3].time_from_start = kNan; }},
        BadTrajectory{"OutsideTheLimits", "outside its limits",
                      [](JointTrajectory& t) { t.points[50].positions[5] = 3.0; }},  // 2.958
        BadTrajectory{"StartsAwayFromTheArm", "(StartTolerance",
                      [](JointTrajectory& t) {
                        for (auto& p : t.points) p.positions[5] += 0.05;
                      }},
        // At the edge: 1.01 x StartTolerance (0.02 rad) off.
        BadTrajectory{"StartsJustBeyondStartTolerance", "(StartTolerance",
                      [](JointTrajectory& t) {
                        for (auto& p : t.points) p.positions[5] += 0.0202;
                      }},
        // Joint 2 tips the arm forward and down through the table, within limits and speeds.
        BadTrajectory{"ThroughTheTable", "collision",
                      [](JointTrajectory& t) {
                        for (size_t i = 0; i < t.points.size(); ++i)
                          t.points[i].positions[1] += 0.8 * double(i) / double(t.points.size() - 1);
                      }}),
    [](const ::testing::TestParamInfo<BadTrajectory>& i) { return std::string(i.param.name); });

// --- ToolControlActivity: refused commands send nothing --------------------------------------

// A refused command: an Error with the reason, no trajectory planned, nothing sent to the arm.
void expectRefused(SafetyRig& rig, uint64_t id, const std::string& guard) {
  const auto status = rig.waitForStatus(id, 2.0);
  ASSERT_TRUE(status.has_value());
  EXPECT_EQ(status->state, State::Error);
  EXPECT_THAT(status->reason, HasSubstr(guard));
  rig.step(0.5);
  EXPECT_TRUE(rig.planned.empty()) << rig.planned.size() << " trajectories published";
  EXPECT_EQ(rig.counts().setpoints, 0u);
  EXPECT_TRUE(rig.setpoints.empty());
  EXPECT_EQ(rig.driver->state(), star::State::Running);  // a refused command is not a fault
}

const star::Transform3D kNear = star::Transform3D::fromXYZRPY(0.38, 0.02, 0.22, M_PI, 0, M_PI);

TEST(SafetyGuards, CommandWithANonFiniteTargetIsRefused) {
  Started s;
  const auto target = star::Transform3D::fromXYZRPY(0.38, 0.02, NAN, M_PI, 0, M_PI);
  expectRefused(s.rig, s.rig.send(target), "the target pose is not finite");
}

TEST(SafetyGuards, CommandWithASpeedScaleOutOfRangeIsRefused) {
  // Just outside the bounds [kMinSpeedScale, 1] as well as far outside them.
  const double justBelow = std::nextafter(star::manipulation_msgs::kMinSpeedScale, 0.0);
  for (double scale : {justBelow, std::nextafter(1.0, 2.0), 0.0, 5e-324, 1e-9, -0.5, 1.5, kNan,
                       std::numeric_limits<double>::infinity()}) {
    SCOPED_TRACE("speed_scale " + std::to_string(scale));
    Started s;
    ToolMotionCommand c;
    c.id = ++s.rig.nextId;
    c.target = kNear;
    c.speed_scale = scale;
    s.rig.commandOut.write(c);
    expectRefused(s.rig, c.id, "is outside [0.01, 1]");
  }
}

TEST(SafetyGuards, CommandWithASpeedScaleAtEitherBoundIsPlannedAndMoves) {
  for (double scale : {star::manipulation_msgs::kMinSpeedScale, 1.0}) {
    SCOPED_TRACE("speed_scale " + std::to_string(scale));
    Started s;
    ToolMotionCommand c;
    c.id = ++s.rig.nextId;
    c.target = kNear;
    c.speed_scale = scale;
    s.rig.commandOut.write(c);
    s.rig.step(0.5);
    ASSERT_EQ(s.rig.planned.size(), 1u);
    EXPECT_TRUE(std::isfinite(s.rig.planned[0].duration()));
    EXPECT_GT(s.rig.counts().setpoints, 0u);
  }
}

// A motion or mode that is none of the enumerators (as a transport may carry) is refused with
// its number, never taken for another one.
TEST(SafetyGuards, CommandWithAnUnknownMotionOrModeIsRefused) {
  {
    Started s;
    ToolMotionCommand c;
    c.id = ++s.rig.nextId;
    c.target = kNear;
    c.motion = ToolMotionCommand::Motion(7);
    s.rig.commandOut.write(c);
    expectRefused(s.rig, c.id, "motion 7 is neither LINEAR (0) nor JOINT (1)");
  }
  {
    Started s;
    ToolMotionCommand c;
    c.id = ++s.rig.nextId;
    c.target = kNear;
    c.mode = ToolMotionCommand::Mode(9);
    s.rig.commandOut.write(c);
    expectRefused(s.rig, c.id, "mode 9 is none of PLAN_AND_EXECUTE (0)");
  }
}

// Between two driver periods, a joint state of another size or an old one takes the place of
// the driver's own: the command is planned from it, and refused.
TEST(SafetyGuards, CommandOnAWrongSizedJointStateIsRefused) {
  Started s;
  JointState bad = s.rig.jointState();
  bad.positions.resize(3);
  s.rig.jointStateOut.write(bad);
  expectRefused(s.rig, s.rig.send(kNear), "joint state has 3 positions, the arm has 6");
}

TEST(SafetyGuards, CommandOnAStaleJointStateIsRefused) {
  Started s;
  JointState stale = s.rig.jointState();
  stale.stamp -= 5.0;
  s.rig.jointStateOut.write(stale);
  expectRefused(s.rig, s.rig.send(kNear), "(JointStateTimeout");
}

// At the edge of JointStateTimeout (0.5 s): 1.01 x is refused, 0.99 x is planned and moves.
TEST(SafetyGuards, AJointStateAtTheEdgeOfJointStateTimeout) {
  {
    Started s;
    JointState stale = s.rig.jointState();
    stale.stamp = star::toSeconds(s.rig.clock.now()) - 0.505;
    s.rig.jointStateOut.write(stale);
    expectRefused(s.rig, s.rig.send(kNear), "(JointStateTimeout");
  }
  Started s;
  JointState old = s.rig.jointState();
  old.stamp = star::toSeconds(s.rig.clock.now()) - 0.495;
  s.rig.jointStateOut.write(old);
  s.rig.send(kNear);
  s.rig.step(0.5);
  EXPECT_EQ(s.rig.planned.size(), 1u) << "a joint state 0.495 s old is not stale";
}

// Plan, then execute with the arm found `moved` rad off on joint 1 (StartTolerance 0.02 rad):
// a joint state that far off takes the place of the driver's own. Returns the plan's id.
uint64_t executeAfterTheArmMoved(Started& s, double moved) {
  ToolMotionCommand plan;
  plan.id = ++s.rig.nextId;
  plan.target = kNear;
  plan.mode = ToolMotionCommand::Mode::PlanOnly;
  s.rig.commandOut.write(plan);
  s.rig.step(1.0);
  JointState here = s.rig.jointState();
  here.positions[0] += moved;
  s.rig.jointStateOut.write(here);
  ToolMotionCommand execute;
  execute.id = plan.id;
  execute.mode = ToolMotionCommand::Mode::Execute;
  s.rig.commandOut.write(execute);
  return plan.id;
}

TEST(SafetyGuards, ExecuteAtTheEdgeOfStartTolerance) {
  {
    Started s;
    const auto r = s.rig.waitForStatus(executeAfterTheArmMoved(s, 0.0202), 2.0);
    ASSERT_TRUE(r.has_value());
    EXPECT_EQ(r->state, State::Error);
    EXPECT_THAT(r->reason, HasSubstr("the arm has moved since the plan: joint 1"));
  }
  Started s;
  s.rig.waitForStatus(executeAfterTheArmMoved(s, 0.0198), 2.0);
  // Taken by ToolControlActivity (the driver's own StartTolerance then judges it against the
  // arm itself, which has not moved): no "has moved" refusal.
  for (const ArmStatus& st : s.rig.statuses)
    EXPECT_THAT(st.reason, ::testing::Not(HasSubstr("the arm has moved since the plan")));
}

// Plan, then execute: between the plan and the execute command the arm is found elsewhere (a
// joint state 0.05 rad off on joint 1 takes the place of the driver's own): the kept plan no
// longer starts where the arm is, and is not sent.
TEST(SafetyGuards, ExecuteOfAPlanTheArmHasLeftIsRefused) {
  Started s;
  expectRefused(s.rig, executeAfterTheArmMoved(s, 0.05),
                "the arm has moved since the plan: joint 1");
}

}  // namespace

// --- collision ---------------------------------------------------------------------------------

namespace {

// The shipped scene plus a box halfway along the line from the ready pose to the shipped goal.
const char* kCrateScene =
    "<?xml version=\"1.0\"?>\n<scene>\n  <halfspace name=\"table\" normal=\"0 0 1\"/>\n"
    "  <box name=\"crate\" size=\"0.06 0.06 0.06\" xyz=\"0.35 0.1 0.22\"/>\n</scene>\n";
const char* kTableScene =
    "<?xml version=\"1.0\"?>\n<scene>\n  <halfspace name=\"table\" normal=\"0 0 1\"/>\n"
    "</scene>\n";
const star::Transform3D kShippedGoal =
    star::Transform3D::fromXYZRPY(0.30, 0.20, 0.25, M_PI, 0, M_PI);

std::string writeScene(const std::string& name, const char* text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

}  // namespace

// The planner's own check: a line through the crate is refused before anything is published.
// (Without it the driver's check of received trajectories would refuse it, for another reason
// and after the trajectory was published.)
TEST(SafetyGuards, ALineThroughAnObstacleIsRefusedWhenPlanned) {
  Started s({"ArmDriver.Collision.Scene=" + writeScene("safety_crate.xml", kCrateScene)});
  expectRefused(s.rig, s.rig.send(kShippedGoal),
                "the straight line to the target is refused: collision");
}

// The last guard: the scene changes under a running trajectory (the crate appears, as a SIGHUP
// reload of the scene file does), so the trajectory that was clear when it came now runs into
// it. The setpoint check stops the arm before the crate.
TEST(SafetyGuards, SetpointIntoAnObstacleThatAppearedMidMotion) {
  const std::string file = writeScene("safety_appearing.xml", kTableScene);
  const std::vector<std::string> sets = {"ArmDriver.Collision.Scene=" + file};
  Started s(sets);
  SafetyRig& rig = s.rig;
  const uint64_t id = rig.send(kShippedGoal);
  rig.step(0.2);
  ASSERT_FALSE(rig.setpoints.empty()) << "the motion did not start";
  std::ofstream(file) << kCrateScene;
  auto cfg = star::parseComponentConfig(STAR_SOURCE_DIR "/cfg/ArmDriver.xml");
  ASSERT_TRUE(cfg.ok()) << cfg.message();
  std::vector<star::Override> overrides{star::parseOverride(sets[0]).value()};
  std::vector<std::string> needRestart;
  const star::Status swapped = rig.driver->reconfigure(cfg.value(), overrides, needRestart);
  ASSERT_TRUE(swapped.ok()) << swapped.message();
  expectStoppedAtTheFault(rig, rig.waitForStatus(id), "scene:crate");
}
