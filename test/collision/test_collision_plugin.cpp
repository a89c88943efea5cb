// The fcl_collision plugin against an independent reference (CollisionReference.hpp: the
// table of docs/prob3.md, sampled surfaces, exact point distances), exact half-space clearances,
// and its errors (scene files, URDFs, properties).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <regex>
#include <sstream>

#include "CollisionFixture.hpp"
#include "CollisionReference.hpp"
#include "KinematicsFixture.hpp"

namespace {

using namespace startest;
using prob3ref::Q;
using star::CollisionQuery;
using star::CollisionResult;
using ::testing::HasSubstr;

const Q kReady = {0.0, 0.3, 1.3, 0.0, 1.5415927, 0.0};
const Q kFolded = {0.0, 0.0, 1.99, 0.0, 1.99, 0.0};  // the gripper folded into the base

std::string pairOf(const star::CollisionInterface& c, const CollisionResult& r) {
  return c.bodyName(r.first) + "/" + c.bodyName(r.second);
}

bool isRobot(const std::string& body) { return body.rfind("scene:", 0) != 0; }

std::string sceneWith(const std::string& obstacles) {
  return "<?xml version=\"1.0\"?>\n<scene>\n  <halfspace name=\"table\" normal=\"0 0 1\"/>\n" +
         obstacles + "</scene>\n";
}

TEST(CollisionPlugin, AgreesWithTheSampledReferenceOnRandomConfigurations) {
  auto loaded = loadCollision();
  ASSERT_TRUE(loaded.status.ok()) << loaded.status.message();
  star::CollisionInterface& c = *loaded.c;
  std::mt19937 rng(2026);
  const double spacing = 0.004, tolerance = 0.006;  // sampled distances: truth + spacing
  int colliding = 0, clear = 0;
  for (int i = 0; i < 60; ++i) {
    const Q q = prob3ref::randomWithinLimits(rng, 0.01);
    const collref::Verdict v = collref::judge(q, 0.01, spacing);
    const CollisionResult r = c.checkConfiguration(vec(q), CollisionQuery::Clearance);
    ASSERT_NE(r.code, star::CollisionStatus::InvalidInput);
    if (v.certainCollision) {
      ++colliding;
      EXPECT_TRUE(r.colliding()) << "configuration " << i << ": the reference finds " << v.pair;
    } else if (v.smallest > tolerance) {
      ++clear;
      ASSERT_TRUE(r.clear()) << "configuration " << i << ": " << c.describe(r)
                             << "; the reference's smallest distance " << v.smallest;
      EXPECT_LE(r.clearance, v.smallest + 1e-9) << "configuration " << i;
      EXPECT_GE(r.clearance, v.smallest - tolerance) << "configuration " << i;
    }
  }
  // Both kinds were exercised.
  EXPECT_GE(colliding, 5);
  EXPECT_GE(clear, 5);
}

TEST(CollisionPlugin, ShippedPosesAndTheDefaultGoalAreClear) {
  auto loaded = loadCollision();
  ASSERT_TRUE(loaded.status.ok()) << loaded.status.message();
  star::CollisionInterface& c = *loaded.c;
  for (const Q& q : {Q{0, 0, 0, 0, 0, 0}, kReady}) {
    const CollisionResult r = c.checkConfiguration(vec(q), CollisionQuery::Clearance);
    EXPECT_TRUE(r.clear()) << c.describe(r);
    EXPECT_GT(r.clearance, 0.005);
    EXPECT_FALSE(collref::judge(q, 0.01, 0.004).certainCollision);
  }
  // The shipped goal (ToolInput.xml), planned by both kinematics plugins from the ready pose.
  for (const char* plugin : {"arm_prob3_kinematics", "arm_prob3_analytic_kinematics"}) {
    auto k = loadKinematics(plugin);
    ASSERT_TRUE(k.status.ok()) << k.status.message();
    star::Transform3D start;
    ASSERT_TRUE(k.k->computeDirectKinematics(vec(kReady), start).ok());
    star::manipulation_msgs::JointTrajectory t;
    const auto goal = star::Transform3D::fromXYZRPY(0.30, 0.20, 0.25, M_PI, 0, M_PI);
    ASSERT_TRUE(k.k->computeLinearTrajectory(start, goal, t, vec(kReady)).ok());
    const star::TrajectoryCollisionResult r = c.checkTrajectory(t, true);
    EXPECT_TRUE(r.clear()) << plugin << ": " << c.describe(r);
    EXPECT_FALSE(r.startInCollision);
    EXPECT_GT(r.result.clearance, 0.005) << plugin;
  }
}

TEST(CollisionPlugin, AToolBelowTheTableCollidesWithTheTable) {
  auto loaded = loadCollision();
  ASSERT_TRUE(loaded.status.ok()) << loaded.status.message();
  star::CollisionInterface& c = *loaded.c;
  const Eigen::Isometry3d under =
      star::toEigen(star::Transform3D::fromXYZRPY(0.5, 0, -0.15, M_PI, 0, M_PI));
  int solutions = 0;
  for (bool shoulder : {false, true})
    for (bool elbow : {false, true})
      for (bool wrist : {false, true}) {
        const auto q = prob3ref::ik(under, prob3ref::Branch{shoulder, elbow, wrist});
        if (!q || !prob3ref::withinLimits(*q)) continue;
        ++solutions;
        const CollisionResult r = c.checkConfiguration(vec(*q));
        ASSERT_TRUE(r.colliding());
        EXPECT_TRUE(collref::judge(*q, 0.01, 0.004).certainCollision);
        // The fingers are under the surface, whatever else touches first.
        const CollisionResult withoutSelf =
            c.checkConfiguration(vec(*q), CollisionQuery::Collision);
        EXPECT_TRUE(withoutSelf.colliding());
      }
  EXPECT_GE(solutions, 1);
}

TEST(CollisionPlugin, AFoldedArmCollidesWithItself) {
  auto loaded = loadCollision({{"Scene", ""}});  // no table: only the robot itself
  ASSERT_TRUE(loaded.status.ok()) << loaded.status.message();
  star::CollisionInterface& c = *loaded.c;
  const CollisionResult r = c.checkConfiguration(vec(kFolded));
  ASSERT_TRUE(r.colliding());
  EXPECT_TRUE(isRobot(c.bodyName(r.first)) && isRobot(c.bodyName(r.second))) << pairOf(c, r);
  const collref::Verdict v = collref::judge(kFolded, 0.01, 0.004);
  EXPECT_TRUE(v.certainCollision);
  EXPECT_THAT(c.describe(r), HasSubstr("collide"));
}

TEST(CollisionPlugin, ClearanceToAHalfSpaceIsExact) {
  // A ceiling at z = 1.395: in the zero pose the top of the padded finger box is at
  // 1.1895 + 0.1235 + 0.0655 + 0.01 = 1.3885 (docs/prob3.md), 6.5 mm below it.
  const std::string scene =
      writeFile("ceiling.xml",
                sceneWith("  <halfspace name=\"ceiling\" normal=\"0 0 -1\" offset=\"-1.395\"/>\n"));
  auto loaded = loadCollision({{"Scene", scene}});
  ASSERT_TRUE(loaded.status.ok()) << loaded.status.message();
  star::CollisionInterface& c = *loaded.c;
  const CollisionResult r = c.checkConfiguration({0, 0, 0, 0, 0, 0}, CollisionQuery::Clearance);
  ASSERT_TRUE(r.clear());
  EXPECT_NEAR(r.clearance, 0.0065, 1e-9);
  EXPECT_EQ(pairOf(c, r), "prob3_flange/scene:ceiling");
  // Tilting joint 2 lowers the top: clearer; raising the ceiling's offset past it collides.
  EXPECT_GT(c.checkConfiguration({0, 0.1, 0, 0, 0, 0}, CollisionQuery::Clearance).clearance,
            0.0065);
  auto low =
      loadCollision({{"Scene", writeFile("low.xml", sceneWith("  <halfspace name=\"ceiling\" "
                                                              "normal=\"0 0 -1\" "
                                                              "offset=\"-1.385\"/>\n"))}});
  ASSERT_TRUE(low.status.ok());
  const CollisionResult hit = low.c->checkConfiguration({0, 0, 0, 0, 0, 0});
  ASSERT_TRUE(hit.colliding());
  EXPECT_EQ(pairOf(*low.c, hit), "prob3_flange/scene:ceiling");
}

TEST(CollisionPlugin, AMotionThroughAThinWallIsCaughtBetweenClearEnds) {
  // A wall 4 mm thick at 30 degrees about the base; the arm turns joint 1 from 0 to 1 rad.
  const double a = M_PI / 6;
  std::ostringstream wall;
  wall << "  <box name=\"wall\" size=\"0.3 0.004 0.6\" xyz=\"" << 0.45 * std::cos(a) << " "
       << 0.45 * std::sin(a) << " 0.3\" rpy=\"0 0 " << a << "\"/>\n";
  auto loaded = loadCollision({{"Scene", writeFile("wall.xml", sceneWith(wall.str()))}});
  ASSERT_TRUE(loaded.status.ok()) << loaded.status.message();
  star::CollisionInterface& c = *loaded.c;
  Q end = kReady;
  end[0] = 1.0;
  ASSERT_TRUE(c.checkConfiguration(vec(kReady)).clear());
  ASSERT_TRUE(c.checkConfiguration(vec(end)).clear());
  const CollisionResult r = c.checkMotion(vec(kReady), vec(end));
  ASSERT_TRUE(r.colliding());
  EXPECT_EQ(c.bodyName(r.second), "scene:wall");
  EXPECT_GT(r.fraction, 0.2);
  EXPECT_LT(r.fraction, 0.8);
  // A trajectory of the two points says where.
  star::manipulation_msgs::JointTrajectory t;
  t.points.push_back({vec(kReady), std::vector<double>(6, 0.0), 0});
  t.points.push_back({vec(end), std::vector<double>(6, 0.0), 1});
  const star::TrajectoryCollisionResult tr = c.checkTrajectory(t);
  ASSERT_FALSE(tr.clear());
  EXPECT_EQ(tr.waypoint, 1u);
  EXPECT_NEAR(tr.pathFraction, r.fraction, 1e-12);
  EXPECT_THAT(c.describe(tr), HasSubstr("scene:wall"));
  EXPECT_THAT(c.describe(tr), HasSubstr("waypoint 1 of 2"));
  EXPECT_THAT(c.describe(tr), HasSubstr("% of the path"));
  // Every robot point moves at most the step between two checks: the sample count follows.
  EXPECT_DOUBLE_EQ(c.resolution(), 0.01);
}

TEST(CollisionPlugin, AStartInCollisionAllowsOnlyTheWayOut) {
  // A box around the fingers of the ready pose (tcp at z 0.214): their bottom is inside it.
  auto loaded = loadCollision(
      {{"Scene", writeFile("box.xml", sceneWith("  <box name=\"crate\" size=\"0.1 0.1 0.1\" "
                                                "xyz=\"0.395 0 0.2\"/>\n"))}});
  ASSERT_TRUE(loaded.status.ok()) << loaded.status.message();
  star::CollisionInterface& c = *loaded.c;
  const CollisionResult start = c.checkConfiguration(vec(kReady));
  ASSERT_TRUE(start.colliding());
  EXPECT_EQ(pairOf(c, start), "prob3_flange/scene:crate");
  auto k = loadKinematics("arm_prob3_kinematics");
  ASSERT_TRUE(k.status.ok());
  star::Transform3D here;
  ASSERT_TRUE(k.k->computeDirectKinematics(vec(kReady), here).ok());
  auto line = [&](double dz) {
    star::manipulation_msgs::JointTrajectory t;
    star::Transform3D::Vector p = here.position();
    p[2] += dz;
    const star::Transform3D goal(p, here.rotation());
    EXPECT_TRUE(k.k->computeLinearTrajectory(here, goal, t, vec(kReady)).ok());
    return c.checkTrajectory(t);
  };
  const star::TrajectoryCollisionResult up = line(0.08);
  EXPECT_TRUE(up.startInCollision);
  EXPECT_TRUE(up.clear()) << c.describe(up);
  EXPECT_THAT(c.describe(up), HasSubstr("moves them apart"));
  const star::TrajectoryCollisionResult down = line(-0.03);
  EXPECT_TRUE(down.startInCollision);
  ASSERT_FALSE(down.clear());
  EXPECT_THAT(c.describe(down), HasSubstr("does not move them apart"));
  EXPECT_THAT(c.describe(down), HasSubstr("scene:crate"));
}

TEST(CollisionPlugin, ExcludedPairsAreSkippedAndMustNameBodies) {
  auto all = loadCollision({{"Scene", ""}});
  ASSERT_TRUE(all.status.ok());
  const CollisionResult r = all.c->checkConfiguration(vec(kFolded));
  ASSERT_TRUE(r.colliding());
  const std::string pair = all.c->bodyName(r.first) + " " + all.c->bodyName(r.second);
  auto excluded = loadCollision({{"Scene", ""}, {"ExcludedPairs", pair}});
  ASSERT_TRUE(excluded.status.ok()) << excluded.status.message();
  const CollisionResult e = excluded.c->checkConfiguration(vec(kFolded));
  EXPECT_FALSE(e.samePair(r.first, r.second)) << pairOf(*excluded.c, e);
  auto bad = loadCollision({{"ExcludedPairs", "prob3_link2 gripper"}});
  ASSERT_FALSE(bad.status.ok());
  EXPECT_THAT(bad.status.message(), HasSubstr("ExcludedPairs"));
  EXPECT_THAT(bad.status.message(), HasSubstr("'gripper' is not a body"));
  auto odd = loadCollision({{"ExcludedPairs", "prob3_link2"}});
  ASSERT_FALSE(odd.status.ok());
  EXPECT_THAT(odd.status.message(), HasSubstr("not a pair"));
}

TEST(CollisionPlugin, BadSceneFilesNameTheFileTheLineAndTheKey) {
  struct Case {
    std::string body, expected;
    int line;
  };
  const std::vector<Case> cases = {
      {"<scene>\n<box name=\"a\" size=\"0.1 0.1\"/>\n</scene>", "attribute 'size': expected 3", 2},
      {"<scene>\n<box name=\"a\" size=\"0.1 0.1 x\"/>\n</scene>", "'x' is not a finite number", 2},
      {"<scene>\n\n<sphere name=\"a\" radius=\"-1\"/>\n</scene>", "attribute 'radius'", 3},
      {"<scene>\n<cylinder name=\"a\" radius=\"0.1\"/>\n</scene>", "needs attribute 'length'", 2},
      {"<scene>\n<halfspace name=\"a\" normal=\"0 0 0\"/>\n</scene>", "attribute 'normal'", 2},
      {"<scene>\n<cone name=\"a\"/>\n</scene>", "unknown element <cone>", 2},
      {"<scene>\n<box size=\"1 1 1\"/>\n</scene>", "needs attribute 'name'", 2},
      {"<scene>\n<box name=\"a\" size=\"1 1 1\" colour=\"red\"/>\n</scene>",
       "unknown attribute 'colour'", 2},
      {"<scene>\n<box name=\"a\" size=\"1 1 1\"/>\n<sphere name=\"a\" radius=\"1\"/>\n</scene>",
       "used twice (first at line 2)", 3},
      {"<scene>\n<box name=\"a\" size=\"1 1 1\" xyz=\"nan 0 0\"/>\n</scene>", "attribute 'xyz'", 2},
      {"<scene>\n<box name=\"a\"\n</scene>", "malformed XML", 2},
      {"<obstacles/>", "root element must be <scene>", 1},
      // Nested or misplaced elements, and sizes and places beyond the cell (their squares
      // overflow near 1e154): just past the bound of 1000 m as well as far past it.
      {"<scene>\n<box name=\"a\" size=\"1 1 1\">\n<box name=\"b\" size=\"1 1 "
       "1\"/>\n</box>\n</scene>",
       "<box> inside <box name=\"a\">", 3},
      {"<scene>\n<box name=\"a\" size=\"1e154 1e154 1e154\"/>\n</scene>", "is beyond 1000 m", 2},
      {"<scene>\n<box name=\"a\" size=\"1 1000.001 1\"/>\n</scene>", "'size': 1000", 2},
      {"<scene>\n<sphere name=\"a\" radius=\"1e200\"/>\n</scene>", "is beyond 1000 m", 2},
      {"<scene>\n<cylinder name=\"a\" radius=\"0.1\" length=\"1e9\"/>\n</scene>",
       "is beyond 1000 m", 2},
      {"<scene>\n<box name=\"a\" size=\"1 1 1\" xyz=\"0 -1000.001 0\"/>\n</scene>",
       "attribute 'xyz'", 2},
      {"<scene>\n<halfspace name=\"a\" normal=\"0 0 1\" offset=\"-1e6\"/>\n</scene>",
       "attribute 'offset'", 2},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    const std::string file = writeFile("bad_scene_" + std::to_string(i) + ".xml", cases[i].body);
    auto loaded = loadCollision({{"Scene", file}});
    ASSERT_FALSE(loaded.status.ok()) << cases[i].body;
    EXPECT_THAT(loaded.status.message(), HasSubstr(file + ":" + std::to_string(cases[i].line)))
        << cases[i].body;
    EXPECT_THAT(loaded.status.message(), HasSubstr(cases[i].expected)) << cases[i].body;
    EXPECT_THAT(loaded.status.message(), HasSubstr("property Scene"));
  }
  auto missing = loadCollision({{"Scene", "/nonexistent/scene.xml"}});
  ASSERT_FALSE(missing.status.ok());
  EXPECT_THAT(missing.status.message(), HasSubstr("/nonexistent/scene.xml"));
}

TEST(CollisionPlugin, SceneSizesAndPlacesAtTheCellsBoundAreTaken) {
  const std::string file =
      writeFile("edge_scene.xml",
                sceneWith("  <box name=\"far\" size=\"1000 1000 1\" xyz=\"0 0 -1000\"/>\n"
                          "  <sphere name=\"wide\" radius=\"1000\" xyz=\"0 1000 -1000\"/>\n"));
  auto loaded = loadCollision({{"Scene", file}});
  EXPECT_TRUE(loaded.status.ok()) << loaded.status.message();
}

std::string shippedUrdf() {
  std::ifstream in(STAR_SOURCE_DIR "/urdf/prob3.urdf");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(CollisionPlugin, AUrdfWithoutCollisionShapesIsAClearError) {
  const std::string bare =
      std::regex_replace(shippedUrdf(), std::regex("<collision>[\\s\\S]*?</collision>"), "");
  ASSERT_EQ(bare.find("<collision>"), std::string::npos);
  const std::string file = writeFile("bare.urdf", bare);
  auto loaded = loadCollision({{"Urdf", file}});
  ASSERT_FALSE(loaded.status.ok());
  EXPECT_THAT(loaded.status.message(), HasSubstr(file));
  EXPECT_THAT(loaded.status.message(), HasSubstr("has a <collision> element"));
  // A mesh is named, with the link (visual shapes may be meshes; only collision shapes count).
  std::string mesh =
      std::regex_replace(shippedUrdf(), std::regex("<visual>[\\s\\S]*?</visual>"), "");
  const size_t at = mesh.find("<sphere radius=\"0.080\"/>");
  ASSERT_NE(at, std::string::npos);
  mesh.replace(at, std::string("<sphere radius=\"0.080\"/>").size(),
               "<mesh filename=\"grip.stl\"/>");
  auto meshed = loadCollision({{"Urdf", writeFile("mesh.urdf", mesh)}});
  ASSERT_FALSE(meshed.status.ok());
  EXPECT_THAT(meshed.status.message(), HasSubstr("link 'prob3_flange'"));
  EXPECT_THAT(meshed.status.message(), HasSubstr("is a mesh"));
}

// urdfdom leaves out a <collision> it cannot read, with only a line on stderr: the model would
// miss that part of the arm, and a pose touching it would be called clear. Refused instead,
// naming the link and the lines of its <collision> elements.
TEST(CollisionPlugin, ACollisionElementUrdfdomCannotReadIsRefusedNamingItsLink) {
  const std::string good = "<box size=\"0.21 0.22 0.10\"/>";  // base_link's second shape
  for (const std::string& bad :
       {std::string("<box size=\"nan 0.22 0.10\"/>"), std::string("<box size=\"inf 0.22 0.10\"/>"),
        std::string("<sphere radius=\"nan\"/>"), std::string("")}) {
    SCOPED_TRACE(bad.empty() ? "an empty <geometry>" : bad);
    std::string urdf = shippedUrdf();
    const size_t at = urdf.find(good);
    ASSERT_NE(at, std::string::npos);
    urdf.replace(at, good.size(), bad);
    const std::string file = writeFile("dropped.urdf", urdf);
    auto loaded = loadCollision({{"Urdf", file}});
    ASSERT_FALSE(loaded.status.ok()) << "built with " << (loaded.c ? "a shape fewer" : "?");
    EXPECT_THAT(loaded.status.message(), HasSubstr(file));
    EXPECT_THAT(loaded.status.message(), HasSubstr("link 'base_link' has 3 <collision> elements"));
    EXPECT_THAT(loaded.status.message(), HasSubstr("lines 21, 30, 39"));
  }
  // And an origin that is not finite.
  std::string urdf = shippedUrdf();
  const std::string origin = "<origin xyz=\"0 0 0.151\" rpy=\"0 0 0\"/>";
  const size_t at = urdf.find(origin);
  ASSERT_NE(at, std::string::npos);
  urdf.replace(at, origin.size(), "<origin xyz=\"0 nan 0.151\" rpy=\"0 0 0\"/>");
  auto loaded = loadCollision({{"Urdf", writeFile("nan_origin.urdf", urdf)}});
  ASSERT_FALSE(loaded.status.ok());
  EXPECT_THAT(loaded.status.message(), HasSubstr("link 'base_link'"));
}

TEST(CollisionPlugin, ItsChainMustBeTheKinematics) {
  auto k = loadKinematics("arm_prob3_kinematics");
  ASSERT_TRUE(k.status.ok());
  auto same = loadCollision();
  ASSERT_TRUE(same.status.ok());
  EXPECT_TRUE(star::chainMismatch(*k.k, *same.c).ok());
  auto shorter = loadCollision({{"BaseLink", "prob3_link1"}});
  ASSERT_TRUE(shorter.status.ok()) << shorter.status.message();
  EXPECT_THAT(star::chainMismatch(*k.k, *shorter.c).message(), HasSubstr("prob3_joint1"));
}

// The joint limits are written once, where the kinematics reads them (issue 24, point 9): a
// collision model whose URDF has continuous joints and no <limit> models the same arm, and a
// configuration outside the kinematics' limits is still checked (refusing it is the planner's
// and the driver's part, which have the limits).
TEST(CollisionPlugin, ItsJointsNeedNoLimits) {
  std::string urdf = shippedUrdf();
  for (size_t at; (at = urdf.find("<limit ")) != std::string::npos;)
    urdf.erase(at, urdf.find("/>", at) + 2 - at);
  const std::string revolute = "type=\"revolute\"";
  for (size_t at; (at = urdf.find(revolute)) != std::string::npos;)
    urdf.replace(at, revolute.size(), "type=\"continuous\"");
  auto k = loadKinematics("arm_prob3_kinematics");
  ASSERT_TRUE(k.status.ok());
  auto c = loadCollision({{"Urdf", writeFile("no_limits.urdf", urdf)}});
  ASSERT_TRUE(c.status.ok()) << c.status.message();
  EXPECT_TRUE(star::chainMismatch(*k.k, *c.c).ok());
  std::vector<double> q(6, 0.0);
  q[3] = 3.5;  // beyond joint 4's 2.95 rad
  EXPECT_EQ(c.c->checkConfiguration(q).code, star::CollisionStatus::Clear);
}

TEST(CollisionPlugin, InvalidInputIsNamedNotChecked) {
  auto loaded = loadCollision();
  ASSERT_TRUE(loaded.status.ok());
  star::CollisionInterface& c = *loaded.c;
  EXPECT_EQ(c.checkConfiguration({0, 0, 0}).code, star::CollisionStatus::InvalidInput);
  EXPECT_EQ(c.checkConfiguration({NAN, 0, 0, 0, 0, 0}).code, star::CollisionStatus::InvalidInput);
  EXPECT_THAT(c.describe(c.checkConfiguration({0, NAN, 0, 0, 0, 0})), HasSubstr("not finite"));
  EXPECT_EQ(c.checkTrajectory({}).result.code, star::CollisionStatus::InvalidInput);
}

}  // namespace
