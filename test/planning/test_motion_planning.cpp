// JOINT motions around obstacles (planning::JointPath with the ompl_planning plugin): planned,
// every 10 ms sample judged collision-free by the independent reference (PlanningFixture.hpp),
// reached, repeatable by seed; every failure named, with nothing planned.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "PlanningFixture.hpp"
#include "star/planning/JointPath.hpp"

namespace {

using namespace planningtest;
using star::MotionPlanningStatus;
using star::planning::JointGoal;
using star::planning::JointPath;
using ::testing::HasSubstr;

const std::vector<double> kLeft = {0.8, 0.3, 1.3, 0, 1.5415927, 0};
const std::vector<double> kRight = {-0.8, 0.3, 1.3, 0, 1.5415927, 0};
// The ready pose: the gripper points down at (0.395, 0, 0.214).
const std::vector<double> kReady = {0, 0.3, 1.3, 0, 1.5415927, 0};
// A post on the table where the tool passes between kLeft and kRight.
const Box kPost{"post", {0.08, 0.08, 0.45}, {0.40, 0, 0.225}};
// A beam over the post: lifting the arm straight over it is no longer the way.
const Box kBeam{"beam", {0.30, 0.50, 0.06}, {0.40, 0, 0.85}};

struct Planned {
  star::MotionPlanningResult r;
  star::manipulation_msgs::JointTrajectory t;
  JointPath path;
};

Planned plan(Functionalities& f, const std::vector<double>& from, const JointGoal& goal) {
  Planned p;
  p.r =
      star::planning::planJointMotionAround(*f.k, *f.c, *f.planner, from, goal, 0.01, p.t, p.path);
  return p;
}

// Planned around, every sample clear by the reference, within the limits, at rest at both ends,
// ending on the goal.
void expectAround(const std::vector<Box>& boxes, const std::string& sceneName) {
  Functionalities f = loadAll(writeScene(sceneName, boxes));
  ASSERT_TRUE(f.ok());
  ASSERT_FALSE(f.c->checkMotion(kLeft, kRight).clear()) << "the direct path must collide";
  EXPECT_EQ(referenceCollision(kLeft, boxes), "");
  EXPECT_EQ(referenceCollision(kRight, boxes), "");
  const Planned p = plan(f, kLeft, JointGoal::ofJoints(kRight));
  ASSERT_TRUE(p.r.ok()) << p.r.message;
  EXPECT_EQ(p.r.report.planner, "RRTConnect");
  EXPECT_GE(p.path.waypoints.size(), 3u);
  EXPECT_GT(p.r.report.statesExplored, 0u);
  EXPECT_GT(p.r.report.collisionChecks, 0u);
  EXPECT_EQ(firstReferenceCollision(p.t, boxes), "");
  ASSERT_FALSE(p.t.points.empty());
  EXPECT_EQ(p.t.points.front().positions, kLeft);
  EXPECT_EQ(p.t.points.back().positions, kRight);
  for (double v : p.t.points.back().velocities) EXPECT_EQ(v, 0);
  for (const auto& pt : p.t.points) {
    EXPECT_TRUE(star::checkJointLimits(f.k->limits(), pt.positions).ok());
    for (size_t j = 0; j < 6; ++j)
      EXPECT_LE(std::fabs(pt.velocities[j]),
                f.k->limits().maxVelocity[j] * f.k->limitMargin() * (1 + 1e-12));
  }
}

TEST(MotionPlanning, AroundAPostOnTheTable) { expectAround({kPost}, "post.xml"); }

TEST(MotionPlanning, AroundAPostUnderABeam) { expectAround({kPost, kBeam}, "post_beam.xml"); }

TEST(MotionPlanning, AClearStraightSegmentNeedsNoSearch) {
  Functionalities f = loadAll(writeScene("empty.xml", {}));
  ASSERT_TRUE(f.ok());
  const Planned p = plan(f, kLeft, JointGoal::ofJoints(kRight));
  ASSERT_TRUE(p.r.ok()) << p.r.message;
  EXPECT_EQ(p.r.report.planner, "straight");
  EXPECT_EQ(p.path.waypoints, (std::vector<std::vector<double>>{kLeft, kRight}));
  EXPECT_EQ(p.r.report.statesExplored, 0u);
}

// A tool pose behind the post: the IK branch nearest the start, reached around it.
TEST(MotionPlanning, ToAToolPoseBehindThePost) {
  const std::vector<Box> boxes{kPost};
  Functionalities f = loadAll(writeScene("post_pose.xml", boxes));
  ASSERT_TRUE(f.ok());
  star::Transform3D goal;
  ASSERT_TRUE(f.k->computeDirectKinematics(kRight, goal).ok());
  const Planned p = plan(f, kLeft, JointGoal::ofPose(goal));
  ASSERT_TRUE(p.r.ok()) << p.r.message;
  EXPECT_EQ(p.r.report.planner, "RRTConnect");
  EXPECT_EQ(firstReferenceCollision(p.t, boxes), "");
  star::Transform3D reached;
  ASSERT_TRUE(f.k->computeDirectKinematics(p.t.points.back().positions, reached).ok());
  EXPECT_LT(star::positionDistance(reached, goal), 1e-6);
  EXPECT_LT(star::rotationDistance(reached, goal), 1e-6);
}

TEST(MotionPlanning, TheSameRandomSeedGivesTheSamePath) {
  const std::string scene = writeScene("post_seed.xml", {kPost, kBeam});
  auto waypoints = [&](const std::string& seed) {
    Functionalities f = loadAll(scene, {{"RandomSeed", seed}});
    EXPECT_TRUE(f.ok());
    if (!f.ok()) return std::vector<std::vector<double>>{};
    const Planned p = plan(f, kLeft, JointGoal::ofJoints(kRight));
    EXPECT_TRUE(p.r.ok()) << p.r.message;
    return p.path.waypoints;
  };
  const auto first = waypoints("7");
  EXPECT_GE(first.size(), 3u);
  EXPECT_EQ(waypoints("7"), first);  // bit for bit
  // The seed is what decides: with 0 each plan draws its own, and they differ.
  Functionalities f = loadAll(scene, {{"RandomSeed", "0"}});
  ASSERT_TRUE(f.ok());
  const Planned a = plan(f, kLeft, JointGoal::ofJoints(kRight));
  const Planned b = plan(f, kLeft, JointGoal::ofJoints(kRight));
  ASSERT_TRUE(a.r.ok() && b.r.ok());
  EXPECT_NE(a.path.waypoints, b.path.waypoints);
}

// A crate around the gripper at q (the tool point just below it, where IK would refuse it).
Box crateAroundTheGripper(const std::vector<double>& q) {
  auto k = load<star::ArmKinematicsInterface>("arm_prob3_kinematics");
  star::Transform3D at;
  EXPECT_TRUE(k && k->computeDirectKinematics(q, at).ok());
  return {"crate", {0.1, 0.1, 0.1}, {at.position()[0], at.position()[1], 0.27}};
}

TEST(MotionPlanningFailures, TheStartInCollisionIsNamed) {
  // The post on the way: the straight segment out of the crate collides.
  Functionalities f = loadAll(writeScene("start_crate.xml", {crateAroundTheGripper(kLeft), kPost}));
  ASSERT_TRUE(f.ok());
  const Planned p = plan(f, kLeft, JointGoal::ofJoints(kRight));
  EXPECT_EQ(p.r.code, MotionPlanningStatus::StartInCollision) << p.r.message;
  EXPECT_THAT(p.r.message, HasSubstr("the start collides"));
  EXPECT_THAT(p.r.message, HasSubstr("scene:crate"));
  EXPECT_TRUE(p.t.points.empty());
  EXPECT_TRUE(p.path.waypoints.empty());
}

TEST(MotionPlanningFailures, TheGoalInCollisionIsNamed) {
  Functionalities f = loadAll(writeScene("goal_crate.xml", {crateAroundTheGripper(kRight)}));
  ASSERT_TRUE(f.ok());
  const Planned p = plan(f, kLeft, JointGoal::ofJoints(kRight));
  EXPECT_EQ(p.r.code, MotionPlanningStatus::GoalInCollision) << p.r.message;
  EXPECT_THAT(p.r.message, HasSubstr("the goal collides"));
  EXPECT_THAT(p.r.message, HasSubstr("scene:crate"));
  EXPECT_TRUE(p.t.points.empty());
  // The same from the plugin itself, asked directly.
  std::vector<std::vector<double>> path;
  const auto direct = f.planner->planPath(*f.c, f.k->limits(), kLeft, kRight, path);
  EXPECT_EQ(direct.code, MotionPlanningStatus::GoalInCollision);
  EXPECT_THAT(direct.message, HasSubstr("scene:crate"));
  EXPECT_TRUE(path.empty());
}

// The tool point 5 mm above the table: every IK branch puts the padded gripper into it.
TEST(MotionPlanningFailures, NoFreeIkBranchIsNamed) {
  Functionalities f = loadAll(writeScene("table.xml", {}));
  ASSERT_TRUE(f.ok());
  const Planned p = plan(
      f, kReady, JointGoal::ofPose(star::Transform3D::fromXYZRPY(0.5, 0, 0.005, M_PI, 0, M_PI)));
  EXPECT_EQ(p.r.code, MotionPlanningStatus::NoClearGoal) << p.r.message;
  EXPECT_THAT(p.r.message, HasSubstr("no IK branch is free of collision"));
  EXPECT_THAT(p.r.message, HasSubstr("scene:table"));
  EXPECT_TRUE(p.t.points.empty());
}

// The gripper in a cup at the ready pose: four walls and a floor 3 mm beyond its padded box, the
// only way out straight up. The goal is clear; the search finds almost no way out of it.
std::vector<Box> cupAroundTheGripper() {
  // The padded gripper at kReady: x 0.365..0.425, y -0.08..0.08, z 0.204..0.355; the flange's
  // padded sphere comes down to z 0.287 at the walls, so they end below.
  const double gap = 0.003, t = 0.02, x0 = 0.365 - gap, x1 = 0.425 + gap, y = 0.08 + gap;
  const double z0 = 0.17, z1 = 0.28, zc = (z0 + z1) / 2, h = z1 - z0;
  return {{"cup_front", {t, 2 * y + 2 * t, h}, {x1 + t / 2, 0, zc}},
          {"cup_back", {t, 2 * y + 2 * t, h}, {x0 - t / 2, 0, zc}},
          {"cup_left", {x1 - x0, t, h}, {(x0 + x1) / 2, y + t / 2, zc}},
          {"cup_right", {x1 - x0, t, h}, {(x0 + x1) / 2, -y - t / 2, zc}},
          {"cup_floor", {x1 - x0, 2 * y, 0.204 - gap - z0}, {(x0 + x1) / 2, 0, (z0 + 0.201) / 2}}};
}

TEST(MotionPlanningFailures, AnEnclosedGoalFailsWithinPlanningTime) {
  const std::vector<Box> cup = cupAroundTheGripper();
  Functionalities f = loadAll(writeScene("cup.xml", cup), {{"PlanningTime", "0.5"}});
  ASSERT_TRUE(f.ok());
  ASSERT_TRUE(f.c->checkConfiguration(kReady).clear()) << "the goal itself must be clear";
  EXPECT_EQ(referenceCollision(kReady, cup), "");
  const Planned p = plan(f, kLeft, JointGoal::ofJoints(kReady));
  EXPECT_EQ(p.r.code, MotionPlanningStatus::GoalEnclosed) << p.r.message;
  EXPECT_THAT(p.r.message, HasSubstr("the goal is clear but enclosed"));
  EXPECT_THAT(p.r.message, HasSubstr("PlanningTime 0.5 s"));
  EXPECT_TRUE(p.t.points.empty());
  // It searched for the whole PlanningTime and gave up then, not much later.
  EXPECT_GE(p.r.report.planningTime_s, 0.5);
  EXPECT_LT(p.r.report.planningTime_s, 0.5 + 1.0);
  EXPECT_GT(p.r.report.statesExplored, 10 * p.r.report.goalSideStates);
}

TEST(MotionPlanningFailures, NoPathWithinPlanningTimeSaysWhatWasExplored) {
  // 1 ms, the shortest PlanningTime: too short for the post and the beam.
  Functionalities f =
      loadAll(writeScene("post_beam_short.xml", {kPost, kBeam}), {{"PlanningTime", "0.001"}});
  ASSERT_TRUE(f.ok());
  const Planned p = plan(f, kLeft, JointGoal::ofJoints(kRight));
  ASSERT_FALSE(p.r.ok());
  EXPECT_THAT(p.r.message, HasSubstr("PlanningTime 0.001 s"));
  EXPECT_THAT(p.r.message, HasSubstr("states"));
  EXPECT_TRUE(p.t.points.empty());
}

// Each property at its edges: just inside accepted, just outside refused by name.
TEST(MotionPlanningPlugin, PropertiesAreCheckedAtTheirEdges) {
  auto planner = load<star::MotionPlanningInterface>("ompl_planning");
  ASSERT_TRUE(planner);
  auto set = [&](const char* name, const char* value) {
    return planner->properties().find(name)->setFromText(value);
  };
  EXPECT_TRUE(set("PlanningTime", "0.001").ok());
  EXPECT_FALSE(set("PlanningTime", "0.0009").ok());
  EXPECT_TRUE(set("PlanningTime", "60").ok());
  EXPECT_FALSE(set("PlanningTime", "60.001").ok());
  EXPECT_TRUE(set("RandomSeed", "0").ok());
  EXPECT_FALSE(set("RandomSeed", "-1").ok());
  EXPECT_TRUE(set("Planner", "KPIECE1").ok());
  EXPECT_FALSE(set("Planner", "RRTStar").ok());
}

// Another OMPL planner by cfg, on the same problem: the property reaches the search.
TEST(MotionPlanningPlugin, AnotherPlannerIsChosenByCfg) {
  const std::vector<Box> boxes{kPost};
  Functionalities f =
      loadAll(writeScene("post_rrt.xml", boxes), {{"Planner", "RRT"}, {"PlanningTime", "5"}});
  ASSERT_TRUE(f.ok());
  const Planned p = plan(f, kLeft, JointGoal::ofJoints(kRight));
  ASSERT_TRUE(p.r.ok()) << p.r.message;
  EXPECT_EQ(p.r.report.planner, "RRT");
  EXPECT_EQ(firstReferenceCollision(p.t, boxes), "");
}

TEST(MotionPlanningPlugin, BadInputIsRefusedWithoutASearch) {
  Functionalities f = loadAll(writeScene("bad.xml", {kPost}));
  ASSERT_TRUE(f.ok());
  std::vector<std::vector<double>> path{{1, 2}};
  auto nan = kRight;
  nan[2] = NAN;
  auto r = f.planner->planPath(*f.c, f.k->limits(), kLeft, nan, path);
  EXPECT_EQ(r.code, MotionPlanningStatus::InvalidInput);
  EXPECT_THAT(r.message, HasSubstr("goal"));
  EXPECT_TRUE(path.empty());
  auto outside = kRight;
  outside[0] = 3.0;  // joint 1's limit is 2.959
  r = f.planner->planPath(*f.c, f.k->limits(), kLeft, outside, path);
  EXPECT_EQ(r.code, MotionPlanningStatus::InvalidInput);
  EXPECT_THAT(r.message, HasSubstr("outside"));
  r = f.planner->planPath(*f.c, f.k->limits(), {0.1, 0.2}, kRight, path);
  EXPECT_EQ(r.code, MotionPlanningStatus::InvalidInput);
  // A joint held at one value (its interval empty of width): searched in the others, or refused
  // by name; never a crash.
  star::JointLimits held = f.k->limits();
  held.lower[5] = held.upper[5] = 0;
  r = f.planner->planPath(*f.c, held, kLeft, kRight, path);
  if (r.ok()) {
    for (const auto& q : path) EXPECT_EQ(q[5], 0);
  } else {
    EXPECT_FALSE(r.message.empty());
  }
}

}  // namespace
