// ArmDriver with the KDL plugin and the simulated arm, on the simulated clock.
#include <fstream>

#include "CollisionReference.hpp"
#include "DriverRig.hpp"
#include "KinematicsFixture.hpp"
#include "star/ArmKinematicsInterface.hpp"
#include "star/Config.hpp"
#include "star/Plugin.hpp"

namespace {

using namespace startest;
using prob3ref::Q;
using star::Transform3D;
using ::testing::HasSubstr;

const Q kReady = {0.0, 0.3, 1.3, 0.0, 1.5415927, 0.0};

Eigen::Isometry3d randomGoalFrom(const Q& q0, std::mt19937& rng, double minLen, double maxLen) {
  std::uniform_real_distribution<double> u(-1, 1);
  for (;;) {
    Eigen::Vector3d d(u(rng), u(rng), u(rng)), axis(u(rng), u(rng), u(rng));
    if (d.norm() < 1e-3 || axis.norm() < 1e-3) continue;
    const Eigen::Isometry3d a = prob3ref::fk(q0);
    Eigen::Isometry3d g = a;
    g.translation() += d.normalized() * std::uniform_real_distribution<double>(minLen, maxLen)(rng);
    g.linear() = a.linear() * Eigen::AngleAxisd(std::uniform_real_distribution<double>(0, 0.3)(rng),
                                                axis.normalized())
                                  .toRotationMatrix();
    if (prob3ref::lineFeasibleOnBranch(q0, g, 0.1, 0.2, 0.1) &&
        collref::lineClearOfTableAndBase(q0, g))  // the driver refuses collisions
      return g;
  }
}

// A property of the shipped kinematics plugin as the driver's plugin has it: its cfg file
// applied to the plugin itself, so that a value the file leaves at its default is read too.
double shippedKinematicsProperty(const std::string& name) {
  star::PluginLoader loader({STAR_BUILD_LIB_DIR});
  auto k = loader.create<star::ArmKinematicsInterface>("arm_prob3_kinematics");
  auto f = star::parseFunctionalityConfig(STAR_SOURCE_DIR "/cfg/plugins/arm_prob3_kinematics.xml");
  const star::PropertyBase* p = k ? k.value()->properties().find(name) : nullptr;
  double value = 1.0;
  if (!f || !p || !star::applyProperties(k.value()->properties(), f->properties, "plugin") ||
      !star::PropertyCodec<double>::parse(p->valueText(), value))
    ADD_FAILURE() << "no property " << name << " of arm_prob3_kinematics";
  return value;
}

// Every setpoint the driver sent since `from`: within the limits, continuous and, for a line,
// within 1 mm of it. The bounds are what the plan promises, not the driver's own guards (which
// allow 1.001x the limits): the planner times every segment within LimitMargin of the limits
// (the kinematics plugin's, for lines and joint motions alike), its point velocities are
// averages of neighbouring segments', and the driver interpolates linearly between points, so
// a setpoint's velocity and its step over one period stay within LimitMargin x the limit, up to
// rounding. A driver or planner that overshoots the plan fails here before a guard trips.
void expectSetpointsOnLine(const DriverRig& rig, size_t from, const Eigen::Isometry3d& a,
                           const Eigen::Isometry3d& b, bool line, const std::string& label) {
  // One margin for both: the kinematics plugin's, which the driver's joint motions use too.
  const double margin = shippedKinematicsProperty("LimitMargin");
  ASSERT_LT(margin, 1.0) << "the test needs a plan below the limits to tell plan from guard";
  const Eigen::Vector3d pa = a.translation(), pb = b.translation();
  const double len2 = (pb - pa).squaredNorm();
  ASSERT_GT(rig.setpoints.size(), from) << label;
  for (size_t i = from; i < rig.setpoints.size(); ++i) {
    const JointState& s = rig.setpoints[i];
    const Q q = arr(s.positions);
    ASSERT_TRUE(prob3ref::withinLimits(q, -1e-12)) << label << " setpoint " << i;
    for (size_t j = 0; j < 6; ++j)
      ASSERT_LE(std::fabs(s.velocities[j]), margin * prob3ref::kMaxVelocity[j] * (1 + 1e-6))
          << label << " setpoint " << i << " joint " << j + 1;
    if (i > from) {
      const JointState& p = rig.setpoints[i - 1];
      const double dt = s.stamp - p.stamp;
      for (size_t j = 0; j < 6; ++j)
        ASSERT_LE(std::fabs(s.positions[j] - p.positions[j]),
                  margin * prob3ref::kMaxVelocity[j] * dt * (1 + 1e-6) + 1e-12)
            << label << " setpoint " << i << " joint " << j + 1;
    }
    if (!line) continue;
    const Eigen::Vector3d x = prob3ref::fk(q).translation();
    const double f = len2 > 0 ? std::clamp((x - pa).dot(pb - pa) / len2, 0.0, 1.0) : 0.0;
    ASSERT_LE((x - (pa + f * (pb - pa))).norm(), 0.001) << label << " setpoint " << i;
  }
}

// One random line from q (0.03 m to maxLen): it must end Done at the goal with every setpoint
// on the line. q becomes where the arm ended. Failures are reported, not fatal: callers stop
// on HasFailure().
ArmStatus runRandomLine(DriverRig& rig, Q& q, std::mt19937& rng, double maxLen,
                        const std::string& label) {
  const Eigen::Isometry3d start = prob3ref::fk(q);
  const Eigen::Isometry3d goal = randomGoalFrom(q, rng, 0.03, maxLen);
  const size_t from = rig.setpoints.size();
  auto done = rig.waitFor(rig.send(star::fromEigen(goal)));
  if (!done) {
    ADD_FAILURE() << label << ": no answer";
    return {};
  }
  EXPECT_EQ(done->state, ArmStatus::State::Done) << label << ": " << done->reason;
  if (done->state != ArmStatus::State::Done) return *done;
  const Eigen::Isometry3d reached = prob3ref::fk(arr(done->joints));
  EXPECT_LT((reached.translation() - goal.translation()).norm(), 0.001) << label;
  EXPECT_LT(rotationAngle(reached.linear(), goal.linear()), 0.01) << label;
  expectSetpointsOnLine(rig, from, start, goal, true, label);
  q = arr(done->joints);
  return *done;
}

TEST(ArmDriver, FiftyRandomLinesInARowReachTheirGoalsAlongTheLine) {
  DriverRig rig;
  ASSERT_TRUE(rig.configure().ok());
  ASSERT_TRUE(rig.start().ok());
  std::mt19937 rng(7);
  Q q = kReady;
  double worstMeasured = 0, worstPlanned = 0;
  for (int i = 0; i < 50; ++i) {
    const ArmStatus done = runRandomLine(rig, q, rng, 0.2, "line " + std::to_string(i));
    if (HasFailure()) return;
    worstMeasured = std::max(worstMeasured, done.max_path_deviation_m);
    worstPlanned = std::max(worstPlanned, done.planned_max_path_deviation_m);
  }
  // The setpoints are on the line (checked above, and as the driver reports them); the
  // simulated drive interpolates them (position and velocity) and tracks the plan, so the
  // measured tool stays within the plan's PathTolerance (1 mm) too. See docs/application.md.
  RecordProperty("worst_measured_deviation_m", std::to_string(worstMeasured));
  RecordProperty("worst_planned_deviation_m", std::to_string(worstPlanned));
  std::cout << "[ measured ] worst tool deviation from the line: executed " << worstMeasured * 1000
            << " mm, planned " << worstPlanned * 1000 << " mm\n";
  EXPECT_GT(worstPlanned, 0.0);  // reported at all
  EXPECT_LE(worstPlanned, 0.001);
  EXPECT_LE(worstMeasured, 0.001);
  EXPECT_EQ(rig.driver->state(), star::State::Running);
}

// The same goals through the KDL and the closed-form plugin: a cfg swap (the deployment
// prob3_sim_analytic.xml lays the other plugin over ArmDriver.xml), same behaviour.
TEST(ArmDriver, BothKinematicsPluginsReachTheSameGoalsAlongTheLine) {
  std::vector<std::vector<double>> finals[2];
  const char* cfgs[2] = {"prob3_sim.xml", "prob3_sim_analytic.xml"};
  for (int p = 0; p < 2; ++p) {
    DriverRig rig;
    const star::Status configured = rig.configureFromDeployment(cfgs[p]);
    ASSERT_TRUE(configured.ok()) << cfgs[p] << ": " << configured.message();
    const std::string expected = p == 0 ? "arm_prob3_kinematics" : "arm_prob3_analytic_kinematics";
    int kinematicsSlots = 0;
    for (star::VariantActivity* a : rig.driver->activities()) {
      for (star::FunctionalitySlot* f : a->functionalities()) {
        if (f->name() != "Kinematics") continue;
        ++kinematicsSlots;
        EXPECT_EQ(f->plugin(), expected) << cfgs[p];
      }
    }
    EXPECT_EQ(kinematicsSlots, 2);
    ASSERT_TRUE(rig.start().ok());
    std::mt19937 rng(9);  // the same goals for both
    Q q = kReady;
    for (int i = 0; i < 10; ++i) {
      const ArmStatus done =
          runRandomLine(rig, q, rng, 0.2, std::string(cfgs[p]) + " line " + std::to_string(i));
      if (HasFailure()) return;
      finals[p].push_back(done.joints);
    }
  }
  // The goals were generated from where each arm ended, so the two runs agree to the servo's
  // settling tolerance; a different branch would differ by far more.
  for (size_t i = 0; i < finals[0].size(); ++i)
    for (size_t j = 0; j < 6; ++j) EXPECT_NEAR(finals[0][i][j], finals[1][i][j], 0.01) << i;
}

// Run-time swap of the kinematics while the driver runs: the next line is planned by the
// closed form; the arm itself is not swappable at run time.
TEST(ArmDriver, KinematicsSwapsAtRunTimeTheArmDoesNot) {
  DriverRig rig;
  ASSERT_TRUE(rig.configure().ok());
  ASSERT_TRUE(rig.start().ok());
  std::mt19937 rng(11);
  Q q = kReady;
  auto oneLine = [&](const std::string& label) { runRandomLine(rig, q, rng, 0.15, label); };
  oneLine("before the swap");
  if (HasFailure()) return;
  const star::Source here{"test", 0};
  star::FunctionalityEntry kinematics{"Kinematics", "arm_prob3_analytic_kinematics", here, {}};
  kinematics.properties.push_back({"Urdf", STAR_SOURCE_DIR "/urdf/prob3.urdf", here});
  const star::Status swapped = rig.driver->swapFunctionality(kinematics);
  ASSERT_TRUE(swapped.ok()) << swapped.message();
  oneLine("after the swap");
  for (star::VariantActivity* a : rig.driver->activities()) {
    for (star::FunctionalitySlot* f : a->functionalities()) {
      if (f->name() == "Kinematics") {
        EXPECT_EQ(f->plugin(), "arm_prob3_analytic_kinematics");
      }
    }
  }
  const star::Status arm = rig.driver->swapFunctionality(
      star::FunctionalityEntry{"ArmInterface", "arm_simulated", here, {}});
  ASSERT_FALSE(arm.ok());
  EXPECT_THAT(arm.message(), ::testing::HasSubstr("not swapped at run time"));
  oneLine("after the refused arm swap");
  EXPECT_EQ(rig.driver->state(), star::State::Running);
}

TEST(ArmDriver, JointMotionReachesTheTargetWithinLimits) {
  DriverRig rig;
  ASSERT_TRUE(rig.configure().ok());
  ASSERT_TRUE(rig.start().ok());
  std::mt19937 rng(8);
  Q q = kReady;
  for (int i = 0; i < 5; ++i) {
    const Eigen::Isometry3d goal = randomGoalFrom(q, rng, 0.05, 0.3);
    const size_t from = rig.setpoints.size();
    auto done = rig.waitFor(rig.send(star::fromEigen(goal), ToolMotionCommand::Motion::Joint));
    ASSERT_TRUE(done.has_value());
    ASSERT_EQ(done->state, ArmStatus::State::Done) << done->reason;
    const Eigen::Isometry3d reached = prob3ref::fk(arr(done->joints));
    EXPECT_LT((reached.translation() - goal.translation()).norm(), 0.001);
    EXPECT_LT(rotationAngle(reached.linear(), goal.linear()), 0.01);
    expectSetpointsOnLine(rig, from, prob3ref::fk(q), goal, false, "joint " + std::to_string(i));
    q = arr(done->joints);
  }
}

TEST(ArmDriver, UnreachableGoalIsAnErrorAndTheArmDoesNotMove) {
  DriverRig rig;
  ASSERT_TRUE(rig.configure().ok());
  ASSERT_TRUE(rig.start().ok());
  const JointState before = rig.jointState();
  auto r = rig.waitFor(rig.send(Transform3D::fromXYZRPY(1.2, 0.0, 0.3, M_PI, 0, M_PI)));
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->state, ArmStatus::State::Error);
  EXPECT_THAT(r->reason, HasSubstr("no straight line to the target"));
  EXPECT_THAT(r->reason, HasSubstr("waypoint"));
  rig.step(1.0);
  EXPECT_TRUE(rig.setpoints.empty());  // nothing was sent to the motors
  EXPECT_EQ(rig.jointState().positions, before.positions);
  EXPECT_EQ(rig.driver->state(), star::State::Running);  // a refused goal is not a fault
}

TEST(ArmDriver, NanTargetWrongSizedAndStaleJointStatesAreRefused) {
  DriverRig rig;
  ASSERT_TRUE(rig.configure().ok());
  ASSERT_TRUE(rig.start().ok());
  auto nan = rig.waitFor(rig.send(Transform3D::fromXYZRPY(0.3, NAN, 0.3, M_PI, 0, 0)));
  ASSERT_TRUE(nan.has_value());
  EXPECT_EQ(nan->state, ArmStatus::State::Error);
  EXPECT_THAT(nan->reason, HasSubstr("not finite"));

  // Between two driver periods (time stands still while this thread works), a wrong-sized
  // and then a stale joint state take the place of the driver's own.
  JointState bad = rig.jointState();
  bad.positions.resize(3);
  rig.jointStateOut.write(bad);
  const uint64_t wrongSize = rig.send(Transform3D::fromXYZRPY(0.3, 0.2, 0.25, M_PI, 0, M_PI));
  rig.holder.sleepFor(std::chrono::microseconds(100));
  rig.drain();
  JointState stale = rig.jointState();
  stale.stamp -= 5.0;
  rig.jointStateOut.write(stale);
  const uint64_t old = rig.send(Transform3D::fromXYZRPY(0.3, 0.2, 0.25, M_PI, 0, M_PI));
  auto r1 = rig.waitFor(wrongSize);
  auto r2 = rig.waitFor(old);
  ASSERT_TRUE(r1.has_value() && r2.has_value());
  EXPECT_EQ(r1->state, ArmStatus::State::Error);
  EXPECT_THAT(r1->reason, HasSubstr("joint state has 3 positions, the arm has 6"));
  EXPECT_EQ(r2->state, ArmStatus::State::Error);
  EXPECT_THAT(r2->reason, HasSubstr("s old"));
  EXPECT_TRUE(rig.setpoints.empty());
}

// One motion at a time: a new goal while the arm moves is refused with the reason (replacing it
// would step every joint to rest in one period), the running motion reaches its goal, and the
// same goal sent again once it is done is reached.
TEST(ArmDriver, NewCommandWhileMovingIsRefusedAndTheRunningMotionGoesOn) {
  DriverRig rig;
  ASSERT_TRUE(rig.configure().ok());
  ASSERT_TRUE(rig.start().ok());
  const Transform3D first = Transform3D::fromXYZRPY(0.30, 0.20, 0.25, M_PI, 0, M_PI);
  const Transform3D second = Transform3D::fromXYZRPY(0.40, 0.10, 0.30, M_PI, 0, M_PI);
  const uint64_t a = rig.send(first);
  rig.step(0.6);  // moving
  ASSERT_FALSE(rig.setpoints.empty());
  auto refused = rig.waitFor(rig.send(second));
  ASSERT_TRUE(refused.has_value());
  EXPECT_EQ(refused->state, ArmStatus::State::Error);
  EXPECT_THAT(refused->reason, HasSubstr("command " + std::to_string(a) + " is moving"));
  auto done = rig.waitFor(a);
  ASSERT_TRUE(done.has_value());
  ASSERT_EQ(done->state, ArmStatus::State::Done) << done->reason;
  EXPECT_LT(star::positionDistance(done->tcp, first), 0.001);
  auto again = rig.waitFor(rig.send(second));
  ASSERT_TRUE(again.has_value());
  ASSERT_EQ(again->state, ArmStatus::State::Done) << again->reason;
  EXPECT_LT(star::positionDistance(again->tcp, second), 0.001);
  EXPECT_EQ(rig.driver->state(), star::State::Running);
}

TEST(ArmDriver, ArmRefusingSetpointsStopsTheDriverWithNothingFurtherSent) {
  DriverRig rig;
  ASSERT_TRUE(rig.configure({"ArmDriver.ArmInterface.RefuseSetpointsAfter=40"}).ok());
  ASSERT_TRUE(rig.start().ok());
  auto r = rig.waitFor(rig.send(Transform3D::fromXYZRPY(0.30, 0.20, 0.25, M_PI, 0, M_PI)));
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->state, ArmStatus::State::Error);
  EXPECT_THAT(r->reason, HasSubstr("refused the setpoint"));
  EXPECT_EQ(rig.setpoints.size(), 40u);  // the ones the arm accepted, no more
  rig.step(1.0);
  EXPECT_EQ(rig.setpoints.size(), 40u);
  EXPECT_EQ(rig.driver->state(), star::State::Error);
  EXPECT_THAT(rig.driver->error().message(), HasSubstr("refused"));
}

TEST(ArmDriver, ArmThatStopsAnsweringStopsTheDriverWithNothingFurtherSent) {
  DriverRig rig;
  ASSERT_TRUE(rig.configure({"ArmDriver.ArmInterface.StopAnsweringAfter=60"}).ok());
  ASSERT_TRUE(rig.start().ok());
  auto r = rig.waitFor(rig.send(Transform3D::fromXYZRPY(0.30, 0.20, 0.25, M_PI, 0, M_PI)));
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->state, ArmStatus::State::Error);
  EXPECT_THAT(r->reason, HasSubstr("stopped answering"));
  const size_t sent = rig.setpoints.size();
  EXPECT_GT(sent, 0u);
  EXPECT_LT(sent, 60u);
  rig.step(1.0);
  EXPECT_EQ(rig.setpoints.size(), sent);
  EXPECT_EQ(rig.driver->state(), star::State::Error);
}

TEST(ArmDriver, BadArmInterfaceConfigurationStopsBeforeStart) {
  DriverRig rig;
  star::Status s = rig.configure({"ArmDriver.ArmInterface.InitialJointPositions=0 0 0"});
  ASSERT_TRUE(s.ok()) << s.message();  // the size is only known when the arm connects
  ASSERT_TRUE(rig.driver->start().ok());
  rig.step(0.05);
  EXPECT_EQ(rig.driver->state(), star::State::Error);
  EXPECT_THAT(rig.driver->error().message(),
              HasSubstr("InitialJointPositions: 3 joint values for a 6-joint arm"));
  EXPECT_TRUE(rig.setpoints.empty());
  DriverRig missing;
  star::Status m =
      missing.configure({"ArmDriver.ArmInterface.InitialJointPositions=0 nan 0 0 0 0"});
  ASSERT_FALSE(m.ok());
  EXPECT_THAT(m.message(), HasSubstr("InitialJointPositions"));
}

}  // namespace
