// Plan, then execute (docs/architecture.md, the driver contract): ArmDriver as deployed, on the
// simulated clock. A plan-only command is published on planned_trajectory and nothing moves; an
// execute command naming it sends exactly that plan, if the arm has not moved since; a command
// without "plan only" plans and runs at once.
#include "DriverRig.hpp"
#include "KinematicsFixture.hpp"
#include "star/manipulation_msgs/JointTrajectory.hpp"
#include "star/manipulation_msgs/PlannedTrajectory.hpp"

namespace {

using namespace startest;
using star::Transform3D;
using star::manipulation_msgs::JointTrajectory;
using star::manipulation_msgs::PlannedTrajectory;
using ::testing::HasSubstr;
using Mode = ToolMotionCommand::Mode;

const Transform3D kGoalA = Transform3D::fromXYZRPY(0.30, 0.20, 0.25, M_PI, 0, M_PI);
const Transform3D kGoalB = Transform3D::fromXYZRPY(0.40, 0.10, 0.30, M_PI, 0, M_PI);

// DriverRig plus what a view listens to: the plans and the trajectories sent to the arm.
struct PlanRig : DriverRig {
  star::VSubscriber<PlannedTrajectory> plannedIn{"test_planned", star::Semantics::queue(16)};
  star::VSubscriber<JointTrajectory> sentIn{"test_sent", star::Semantics::queue(16)};
  std::vector<PlannedTrajectory> plans;
  std::vector<JointTrajectory> sent;

  star::Status configure(const std::vector<std::string>& sets = {}) {
    if (star::Status s = DriverRig::configure(sets); !s) return s;
    plannedIn.bind("planned_trajectory", "inprocess");
    sentIn.bind("joint_trajectory", "inprocess");
    for (star::SubscriberBase* p : {static_cast<star::SubscriberBase*>(&plannedIn),
                                    static_cast<star::SubscriberBase*>(&sentIn)}) {
      p->setPath("test." + p->name());
      if (star::Status s = runtime.inProcess().connect(*p); !s) return s;
      p->setActive(true);
    }
    return star::Status::Ok();
  }
  // Before DriverRig's destructor stops the driver: its publishers must not reach these.
  ~PlanRig() {
    runtime.inProcess().disconnect(plannedIn);
    runtime.inProcess().disconnect(sentIn);
  }

  void collect() {
    PlannedTrajectory p;
    while (plannedIn.read(p) == star::ReadResult::NewData) plans.push_back(p);
    JointTrajectory t;
    while (sentIn.read(t) == star::ReadResult::NewData) sent.push_back(t);
  }
  void stepAndCollect(double seconds) {
    step(seconds);
    collect();
  }

  uint64_t command(Mode mode, const Transform3D& target, uint64_t id = 0) {
    ToolMotionCommand c;
    c.id = id ? id : ++nextId;
    c.target = target;
    c.mode = mode;
    commandOut.write(c);
    return c.id;
  }

  // The answer to `id` on arm_status in the state wanted, after stepping up to `timeout`.
  std::optional<ArmStatus> statusOf(uint64_t id, ArmStatus::State state, double timeout = 30) {
    for (double t = 0; t < timeout; t += 0.05) {
      stepAndCollect(0.05);
      for (const ArmStatus& s : statuses)
        if (s.command_id == id && s.state == state) return s;
    }
    return std::nullopt;
  }
  const PlannedTrajectory* planOf(uint64_t id) const {
    for (const auto& p : plans)
      if (p.id == id) return &p;
    return nullptr;
  }
};

void expectSameTrajectory(const JointTrajectory& a, const JointTrajectory& b) {
  EXPECT_EQ(a.command_id, b.command_id);
  EXPECT_EQ(a.straight_line, b.straight_line);
  EXPECT_EQ(a.joint_names, b.joint_names);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (size_t i = 0; i < a.points.size(); ++i) {  // bit for bit: the same plan, not a new one
    EXPECT_EQ(a.points[i].positions, b.points[i].positions) << "point " << i;
    EXPECT_EQ(a.points[i].velocities, b.points[i].velocities) << "point " << i;
    EXPECT_EQ(a.points[i].time_from_start, b.points[i].time_from_start) << "point " << i;
  }
}

TEST(PlanExecute, PlanOnlyPublishesThePlanAndNothingMoves) {
  PlanRig rig;
  ASSERT_TRUE(rig.configure().ok());
  ASSERT_TRUE(rig.start().ok());
  const JointState before = rig.jointState();
  const uint64_t id = rig.command(Mode::PlanOnly, kGoalA);
  rig.stepAndCollect(2.0);
  const PlannedTrajectory* p = rig.planOf(id);
  ASSERT_NE(p, nullptr) << "no plan on planned_trajectory";
  EXPECT_TRUE(p->awaiting_execute);
  EXPECT_EQ(p->start_joints, before.positions);
  EXPECT_TRUE(p->trajectory.straight_line);
  ASSERT_GT(p->trajectory.points.size(), 2u);
  ASSERT_EQ(p->tcp_path.size(), p->trajectory.points.size());
  // The tcp path is the forward kinematics of the joint points, from where the tool is to the
  // goal, along the line.
  for (size_t i = 0; i < p->tcp_path.size(); ++i)
    EXPECT_LT((star::toEigen(p->tcp_path[i]).translation() -
               prob3ref::fk(arr(p->trajectory.points[i].positions)).translation())
                  .norm(),
              1e-6)
        << i;
  EXPECT_LT(star::positionDistance(p->tcp_path.back(), kGoalA), 0.001);
  EXPECT_LT(star::positionDistance(p->tcp_path.front(),
                                   star::fromEigen(prob3ref::fk(arr(before.positions)))),
            0.001);
  EXPECT_TRUE(rig.sent.empty()) << "a plan-only command sent a trajectory";
  EXPECT_TRUE(rig.setpoints.empty()) << "the arm was moved";
  EXPECT_EQ(rig.jointState().positions, before.positions);
  for (const ArmStatus& s : rig.statuses) EXPECT_NE(s.state, ArmStatus::State::Moving);
}

TEST(PlanExecute, ExecuteSendsExactlyTheKeptPlanAndReachesTheGoal) {
  PlanRig rig;
  ASSERT_TRUE(rig.configure().ok());
  ASSERT_TRUE(rig.start().ok());
  const uint64_t id = rig.command(Mode::PlanOnly, kGoalA);
  rig.stepAndCollect(2.0);
  ASSERT_NE(rig.planOf(id), nullptr);
  const PlannedTrajectory plan = *rig.planOf(id);
  rig.command(Mode::Execute, Transform3D(), id);  // the target is the plan's, not this one
  auto done = rig.statusOf(id, ArmStatus::State::Done);
  ASSERT_TRUE(done.has_value());
  ASSERT_EQ(rig.sent.size(), 1u);
  expectSameTrajectory(rig.sent[0], plan.trajectory);
  EXPECT_LT(star::positionDistance(done->tcp, kGoalA), 0.001);
  EXPECT_EQ(rig.plans.size(), 1u) << "execute planned again";
}

TEST(PlanExecute, ExecuteIsRefusedOnceTheArmHasMovedAndNothingIsSent) {
  PlanRig rig;
  ASSERT_TRUE(rig.configure().ok());
  ASSERT_TRUE(rig.start().ok());
  const uint64_t a = rig.command(Mode::PlanOnly, kGoalA);
  rig.stepAndCollect(2.0);
  ASSERT_NE(rig.planOf(a), nullptr);
  // Another motion (plan and execute at once) moves the arm away from plan a's start.
  const uint64_t b = rig.command(Mode::PlanAndExecute, kGoalB);
  ASSERT_TRUE(rig.statusOf(b, ArmStatus::State::Done).has_value());
  const size_t sentBefore = rig.sent.size();
  const size_t setpointsBefore = rig.setpoints.size();
  rig.command(Mode::Execute, Transform3D(), a);
  auto refused = rig.statusOf(a, ArmStatus::State::Error);
  ASSERT_TRUE(refused.has_value());
  EXPECT_THAT(refused->reason, HasSubstr("execute refused: the arm has moved since the plan"));
  EXPECT_THAT(refused->reason, HasSubstr("StartTolerance 0.02 rad"));
  rig.stepAndCollect(1.0);
  EXPECT_EQ(rig.sent.size(), sentBefore);
  EXPECT_EQ(rig.setpoints.size(), setpointsBefore);
  EXPECT_EQ(rig.driver->state(), star::State::Running);
}

TEST(PlanExecute, AnExecuteNamingNoKeptPlanIsRefusedWithTheKeptOne) {
  PlanRig rig;
  ASSERT_TRUE(rig.configure().ok());
  ASSERT_TRUE(rig.start().ok());
  rig.command(Mode::Execute, Transform3D(), 77);
  auto none = rig.statusOf(77, ArmStatus::State::Error);
  ASSERT_TRUE(none.has_value());
  EXPECT_THAT(none->reason, HasSubstr("no plan is kept"));

  const uint64_t a = rig.command(Mode::PlanOnly, kGoalA);
  rig.stepAndCollect(2.0);
  rig.command(Mode::Execute, Transform3D(), 78);
  auto other = rig.statusOf(78, ArmStatus::State::Error);
  ASSERT_TRUE(other.has_value());
  EXPECT_THAT(other->reason,
              HasSubstr("no plan 78 is kept (the kept plans are " + std::to_string(a) + ")"));
  // A plan runs once.
  rig.command(Mode::Execute, Transform3D(), a);
  ASSERT_TRUE(rig.statusOf(a, ArmStatus::State::Done).has_value());
  const size_t errorsBefore = rig.statuses.size();
  rig.command(Mode::Execute, Transform3D(), a);
  rig.stepAndCollect(0.5);
  bool refusedAgain = false;
  for (size_t i = errorsBefore; i < rig.statuses.size(); ++i)
    refusedAgain |= rig.statuses[i].command_id == a &&
                    rig.statuses[i].state == ArmStatus::State::Error &&
                    rig.statuses[i].reason.find("no plan is kept") != std::string::npos;
  EXPECT_TRUE(refusedAgain);
  EXPECT_EQ(rig.sent.size(), 1u);
}

// Two views may plan at once: each one's plan stays executable until the arm moves. After the
// arm has moved, the other plan is refused for it; the oldest plans make room for new ones.
TEST(PlanExecute, SeveralPlansAreKeptAndEachRunsOnlyFromItsStart) {
  PlanRig rig;
  ASSERT_TRUE(rig.configure().ok());
  ASSERT_TRUE(rig.start().ok());
  const uint64_t a = rig.command(Mode::PlanOnly, kGoalA);
  const uint64_t b = rig.command(Mode::PlanOnly, kGoalB);
  rig.stepAndCollect(3.0);
  ASSERT_NE(rig.planOf(a), nullptr);
  ASSERT_NE(rig.planOf(b), nullptr);
  rig.command(Mode::Execute, Transform3D(), b);
  auto done = rig.statusOf(b, ArmStatus::State::Done);
  ASSERT_TRUE(done.has_value());
  EXPECT_LT(star::positionDistance(done->tcp, kGoalB), 0.001);
  rig.command(Mode::Execute, Transform3D(), a);
  auto refused = rig.statusOf(a, ArmStatus::State::Error);
  ASSERT_TRUE(refused.has_value());
  EXPECT_THAT(refused->reason, HasSubstr("the arm has moved since the plan"));

  // Nine plans from here: the first of them is no longer kept.
  std::vector<uint64_t> ids;
  for (int i = 0; i < 9; ++i) {
    ids.push_back(rig.command(
        Mode::PlanOnly, i % 2 ? kGoalA : Transform3D::fromXYZRPY(0.35, 0.15, 0.28, M_PI, 0, M_PI)));
    rig.stepAndCollect(1.0);
    ASSERT_NE(rig.planOf(ids.back()), nullptr) << i;
  }
  rig.command(Mode::Execute, Transform3D(), ids.front());
  auto gone = rig.statusOf(ids.front(), ArmStatus::State::Error);
  ASSERT_TRUE(gone.has_value());
  EXPECT_THAT(gone->reason, HasSubstr("no plan " + std::to_string(ids.front()) + " is kept"));
  rig.command(Mode::Execute, Transform3D(), ids.back());
  EXPECT_TRUE(rig.statusOf(ids.back(), ArmStatus::State::Done).has_value());
}

TEST(PlanExecute, PlanAndExecutePublishesThePlanItRuns) {
  PlanRig rig;
  ASSERT_TRUE(rig.configure().ok());
  ASSERT_TRUE(rig.start().ok());
  const uint64_t id = rig.command(Mode::PlanAndExecute, kGoalA);
  ASSERT_TRUE(rig.statusOf(id, ArmStatus::State::Done).has_value());
  ASSERT_NE(rig.planOf(id), nullptr);
  EXPECT_FALSE(rig.planOf(id)->awaiting_execute);
  ASSERT_EQ(rig.sent.size(), 1u);
  expectSameTrajectory(rig.sent[0], rig.planOf(id)->trajectory);
  // Nothing is kept: an execute of it is refused.
  rig.command(Mode::Execute, Transform3D(), id);
  auto refused = rig.statusOf(id, ArmStatus::State::Error, 1.0);
  ASSERT_TRUE(refused.has_value());
  EXPECT_THAT(refused->reason, HasSubstr("no plan is kept"));
}

TEST(PlanExecute, ARefusedPlanSaysWhyAndPublishesNoPlan) {
  PlanRig rig;
  ASSERT_TRUE(rig.configure().ok());
  ASSERT_TRUE(rig.start().ok());
  const uint64_t id = rig.command(Mode::PlanOnly, Transform3D::fromXYZRPY(1.2, 0, 0.3, M_PI, 0, 0));
  auto refused = rig.statusOf(id, ArmStatus::State::Error);
  ASSERT_TRUE(refused.has_value());
  EXPECT_THAT(refused->reason, HasSubstr("no straight line to the target"));
  EXPECT_EQ(rig.planOf(id), nullptr);
  EXPECT_TRUE(rig.sent.empty());
  // The refusal leaves no plan behind to execute.
  rig.command(Mode::Execute, Transform3D(), id);
  auto again = rig.statusOf(id, ArmStatus::State::Error, 1.0);
  ASSERT_TRUE(again.has_value());
}

TEST(PlanExecute, AGoalWhereTheToolAlreadyIsIsRefusedAsNoMotion) {
  PlanRig rig;
  ASSERT_TRUE(rig.configure().ok());
  ASSERT_TRUE(rig.start().ok());
  const Transform3D here = star::fromEigen(prob3ref::fk(arr(rig.jointState().positions)));
  for (auto motion : {ToolMotionCommand::Motion::Linear, ToolMotionCommand::Motion::Joint}) {
    ToolMotionCommand c;
    c.id = ++rig.nextId;
    c.target = here;
    c.motion = motion;
    c.mode = Mode::PlanOnly;
    rig.commandOut.write(c);
    auto refused = rig.statusOf(c.id, ArmStatus::State::Error, 2.0);
    ASSERT_TRUE(refused.has_value()) << toString(motion);
    EXPECT_THAT(refused->reason, HasSubstr("already at the target")) << toString(motion);
    EXPECT_EQ(rig.planOf(c.id), nullptr);
  }
}

}  // namespace
