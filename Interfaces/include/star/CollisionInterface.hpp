#pragma once
// Collision checking of a serial arm: the robot against itself and against a scene of
// obstacles, for one configuration, the joint-space motion between two, and a whole trajectory.
// Units: m, rad; the scene is in the base frame. No FCL or KDL types here.
// Implementations keep scratch buffers: one object serves one thread. checkConfiguration does
// not allocate (the driver calls it in its periodic task), nor checkMotion without an allowed
// pair; describe() and checkTrajectory may.
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "star/ArmKinematicsInterface.hpp"
#include "star/Functionality.hpp"
#include "star/JointLimits.hpp"
#include "star/SceneObstacle.hpp"
#include "star/manipulation_msgs/JointTrajectory.hpp"

namespace star {

enum class CollisionStatus {
  Clear,         // no two checked bodies touch (with the padding)
  Collision,     // `first` and `second` touch
  InvalidInput,  // wrong number of joints, NaN/inf, a motion too long to check, ...
};
const char* toString(CollisionStatus s);

// One answer. Bodies are indices into CollisionInterface::bodies(), so that a result is a
// plain value that costs no allocation; describe() turns it into words.
struct CollisionResult {
  static constexpr int kNone = -1;
  CollisionStatus code = CollisionStatus::Clear;
  int first = kNone, second = kNone;  // the colliding pair (Collision), or the closest pair
                                      // (Clear, when the clearance was asked for)
  // Smallest distance between two checked padded shapes (m); +inf when not asked for, <= 0
  // when colliding.
  double clearance = std::numeric_limits<double>::infinity();
  // For a motion: where along it (0 = the first configuration, 1 = the second) the collision
  // was found.
  double fraction = 0;
  // InvalidInput: what is wrong (a static string), or which configuration is, and `joints` why
  // (checkJointValues: its size or a joint that is not finite).
  const char* invalid = "";
  JointLimitCheck joints;

  bool clear() const { return code == CollisionStatus::Clear; }
  bool colliding() const { return code == CollisionStatus::Collision; }
  bool samePair(int a, int b) const {
    return (first == a && second == b) || (first == b && second == a);
  }
};

enum class CollisionQuery {
  Collision,  // stops at the first colliding pair; clearance stays +inf when clear
  Clearance,  // also the smallest distance and its pair (visits every pair)
};

// A trajectory's check: which waypoint, and how far along the trajectory, the first collision
// is; and what the start was.
struct TrajectoryCollisionResult {
  CollisionResult result;  // the first collision, or Clear (clearance: the smallest one)
  size_t waypoint = 0;     // 1-based: the collision lies between this point and the next (or at
                           // it, fraction 0 of that step); 0 when clear
  size_t waypoints = 0;
  double pathFraction = 0;  // of the waypoints: (waypoint - 1 + step fraction) / (waypoints - 1)
  // The first point already collides (with `start`'s pair); the trajectory was accepted only
  // if it moves that pair apart along its whole length and touches nothing else (escape).
  bool startInCollision = false;
  CollisionResult start;
  bool clear() const { return result.clear(); }
};

class CollisionInterface : public Functionality {
 public:
  static constexpr const char* kInterfaceName = "star::CollisionInterface";

  // The chain the checker models (base to tip), to compare with the kinematics'. A checker
  // has no joint limits of its own: it models geometry, and the kinematics' limits are the
  // arm's (so an author writes them once); a configuration outside them is the planner's and
  // the driver's to refuse.
  virtual const std::vector<std::string>& jointNames() const = 0;
  size_t jointCount() const { return jointNames().size(); }

  // The bodies: robot links (their URDF names) and scene obstacles ("scene:NAME").
  virtual const std::vector<std::string>& bodies() const = 0;
  // The scene's obstacles as its file gave them, in the order of their "scene:NAME" bodies.
  virtual const std::vector<SceneObstacle>& obstacles() const = 0;
  virtual double padding() const = 0;     // m added to every robot shape
  virtual double resolution() const = 0;  // m: largest motion of any robot point between checks

  // `skipFirst`/`skipSecond`: a pair of bodies not checked (a trajectory leaving a collision
  // between them, which checkTrajectory accepted).
  virtual CollisionResult checkConfiguration(const std::vector<double>& q,
                                             CollisionQuery query = CollisionQuery::Collision,
                                             int skipFirst = CollisionResult::kNone,
                                             int skipSecond = CollisionResult::kNone) = 0;
  // The joint-space straight motion from qa to qb (as the driver interpolates), checked at
  // both ends and at as many points between as keep every robot point within resolution() of
  // a checked place. `allowFirst`/`allowSecond`: a pair that collides at qa and may go on
  // colliding as long as it does not get deeper (the way out of a collision).
  virtual CollisionResult checkMotion(const std::vector<double>& qa, const std::vector<double>& qb,
                                      int allowFirst = CollisionResult::kNone,
                                      int allowSecond = CollisionResult::kNone) = 0;
  // Every point and every motion between consecutive points. A start in collision is reported
  // (startInCollision); the trajectory is Clear only if it leaves that collision (see
  // checkMotion) and touches nothing else. `clearance`: also the smallest clearance.
  virtual TrajectoryCollisionResult checkTrajectory(
      const manipulation_msgs::JointTrajectory& trajectory, bool clearance = false) = 0;

  // "prob3_link2 and prob3_link4 collide" and the like.
  virtual std::string describe(const CollisionResult& r) const = 0;
  std::string describe(const TrajectoryCollisionResult& r) const;
  const std::string& bodyName(int index) const;
};

// Ok when the collision functionality models the same chain as the kinematics (joint names in
// order); else what differs.
Status chainMismatch(const ArmKinematicsInterface& kinematics, const CollisionInterface& collision);

}  // namespace star
