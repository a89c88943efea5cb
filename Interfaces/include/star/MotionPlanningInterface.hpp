#pragma once
// Motion planning in joint space: a path of joint configurations from a start to a goal whose
// every straight joint-space segment the collision functionality finds clear with checkMotion
// (the continuous check the driver uses, at its own resolution). A planner library (OMPL, or
// another) stays inside its plugin: no type of it here. Units: rad.
// Implementations keep scratch state: one object serves one thread.
#include <cstddef>
#include <string>
#include <vector>

#include "star/CollisionInterface.hpp"
#include "star/Functionality.hpp"
#include "star/JointLimits.hpp"
#include "star/Status.hpp"

namespace star {

enum class MotionPlanningStatus {
  Success,
  InvalidInput,      // a wrong size, NaN or inf, a start or goal outside the limits
  StartInCollision,  // the start collides (the message names the bodies)
  GoalInCollision,   // the goal collides (the message names the bodies)
  NoClearGoal,       // a tool pose: no in-limit IK branch is clear of collisions
  GoalEnclosed,      // the goal is clear, but the search from it found almost no way out
  NoPathFound,       // none within the planning time (the message says how much was explored)
};

inline const char* toString(MotionPlanningStatus s) {
  switch (s) {
    case MotionPlanningStatus::Success:
      return "success";
    case MotionPlanningStatus::InvalidInput:
      return "invalid input";
    case MotionPlanningStatus::StartInCollision:
      return "start in collision";
    case MotionPlanningStatus::GoalInCollision:
      return "goal in collision";
    case MotionPlanningStatus::NoClearGoal:
      return "no clear goal";
    case MotionPlanningStatus::GoalEnclosed:
      return "goal enclosed";
    case MotionPlanningStatus::NoPathFound:
      return "no path found";
  }
  return "unknown";
}

// What a planning call did, also when it failed.
struct MotionPlanningReport {
  std::string planner;         // "straight" when the direct segment was clear, else the plugin's
  double planningTime_s = 0;   // wall time of the search and the simplification
  size_t statesExplored = 0;   // states the search kept (both trees of a bidirectional one)
  size_t goalSideStates = 0;   // of those, grown from the goal (0 if the planner does not say)
  size_t collisionChecks = 0;  // calls of checkConfiguration and checkMotion
  double collisionTime_s = 0;  // of planningTime_s, spent in those calls
  size_t rawWaypoints = 0;     // of the path found, before it was simplified
};

struct MotionPlanningResult : Result<MotionPlanningStatus> {
  MotionPlanningReport report;
};

class MotionPlanningInterface : public Functionality {
 public:
  static constexpr const char* kInterfaceName = "star::MotionPlanningInterface";

  // A collision-free path from `start` to `goal` into `path` (emptied first; start and goal
  // included, simplified), searched within limits' position bounds, every segment clear by
  // c.checkMotion. `c` is used only during the call, from the calling thread.
  virtual MotionPlanningResult planPath(CollisionInterface& c, const JointLimits& limits,
                                        const std::vector<double>& start,
                                        const std::vector<double>& goal,
                                        std::vector<std::vector<double>>& path) = 0;
};

}  // namespace star
