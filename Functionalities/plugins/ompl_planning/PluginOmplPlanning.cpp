// PluginOmplPlanning: the MotionPlanningInterface over OMPL (Debian's libompl-dev 1.5). The joint
// space is OMPL's real vector space within the position limits; the collision functionality's
// checkConfiguration is the state validity checker and its checkMotion (the driver's own
// continuous check) the motion validator, so no second sampling resolution exists. The path is
// shortened by OMPL's PathSimplifier (vertex reduction, shortcuts, close vertices collapsed),
// whose every new segment goes through the same motion validator.
#include <ompl/base/PlannerData.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/kpiece/LBKPIECE1.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include <chrono>
#include <exception>
#include <memory>
#include <sstream>
#include <tuple>

#include "star/MotionPlanningInterface.hpp"
#include "star/Plugin.hpp"

namespace star {

namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using SteadyClock = std::chrono::steady_clock;

double secondsSince(SteadyClock::time_point start) {
  return std::chrono::duration<double>(SteadyClock::now() - start).count();
}

// What the search asked of the collision functionality, and how long it took.
struct CheckCounts {
  size_t calls = 0;
  double seconds = 0;
};

// Reads an OMPL state into a joint vector the collision functionality takes.
void toJoints(const ob::State* s, std::vector<double>& q) {
  const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
  for (size_t j = 0; j < q.size(); ++j) q[j] = v->values[j];
}

class ClearState final : public ob::StateValidityChecker {
 public:
  ClearState(const ob::SpaceInformationPtr& si, CollisionInterface& c, CheckCounts& counts)
      : ob::StateValidityChecker(si), c_(c), counts_(counts), q_(c.jointCount()) {}
  bool isValid(const ob::State* s) const override {
    toJoints(s, q_);
    const auto t0 = SteadyClock::now();
    const bool clear = c_.checkConfiguration(q_).clear();
    counts_.seconds += secondsSince(t0);
    ++counts_.calls;
    return clear;
  }

 private:
  CollisionInterface& c_;
  CheckCounts& counts_;
  mutable std::vector<double> q_;  // OMPL's checkers are const; scratch, one thread
};

class ClearMotion final : public ob::MotionValidator {
 public:
  ClearMotion(const ob::SpaceInformationPtr& si, CollisionInterface& c, CheckCounts& counts)
      : ob::MotionValidator(si), c_(c), counts_(counts), a_(c.jointCount()), b_(c.jointCount()) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    toJoints(s1, a_);
    toJoints(s2, b_);
    const auto t0 = SteadyClock::now();
    const bool clear = c_.checkMotion(a_, b_).clear();
    counts_.seconds += secondsSince(t0);
    ++counts_.calls;
    ++(clear ? valid_ : invalid_);
    return clear;
  }
  // The checker says where along the motion it found the collision, not the last clear place
  // at its resolution; the motion's start is clear (OMPL asks only from valid states), so it is
  // the last valid state this answer can promise.
  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& lastValid) const override {
    if (checkMotion(s1, s2)) return true;
    if (lastValid.first) si_->copyState(lastValid.first, s1);
    lastValid.second = 0;
    return false;
  }

 private:
  CollisionInterface& c_;
  CheckCounts& counts_;
  mutable std::vector<double> a_, b_;
};

// OMPL's samplers, planners and simplifier each own a random generator seeded from a process-wide
// one; these set each from RandomSeed instead, so that one seed gives one path.
class SeededSampler final : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint_fast32_t seed)
      : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

template <class Planner>
class Seeded final : public Planner {
 public:
  Seeded(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed) : Planner(si) {
    this->rng_.setLocalSeed(seed);
  }
};

class SeededSimplifier final : public og::PathSimplifier {
 public:
  SeededSimplifier(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed)
      : og::PathSimplifier(si) {
    rng_.setLocalSeed(seed);
  }
};

ob::PlannerPtr makePlanner(const std::string& name, const ob::SpaceInformationPtr& si,
                           std::uint_fast32_t seed) {
  if (name == "RRT") return std::make_shared<Seeded<og::RRT>>(si, seed);
  if (name == "KPIECE1") return std::make_shared<Seeded<og::KPIECE1>>(si, seed);
  if (name == "LBKPIECE1") return std::make_shared<Seeded<og::LBKPIECE1>>(si, seed);
  return std::make_shared<Seeded<og::RRTConnect>>(si, seed);
}

MotionPlanningResult failure(MotionPlanningStatus code, std::string why) {
  MotionPlanningResult r;
  r.code = code;
  r.message = std::move(why);
  return r;
}

}  // namespace

class PluginOmplPlanning final : public MotionPlanningInterface {
 public:
  PluginOmplPlanning() {
    registerProperty(planner_);
    registerProperty(planningTime_);
    registerProperty(randomSeed_);
  }

  MotionPlanningResult planPath(CollisionInterface& c, const JointLimits& limits,
                                const std::vector<double>& start, const std::vector<double>& goal,
                                std::vector<std::vector<double>>& path) override {
    path.clear();
    if (MotionPlanningResult bad = checkEnds(c, limits, start, goal); !bad.ok()) return bad;
    // OMPL reports what it cannot take (bounds that are no interval, say) by throwing: bad input
    // is an answer here, never a crash.
    try {
      return search(c, limits, start, goal, path);
    } catch (const std::exception& e) {
      path.clear();
      return failure(MotionPlanningStatus::InvalidInput, std::string("OMPL: ") + e.what());
    }
  }

 private:
  MotionPlanningResult search(CollisionInterface& c, const JointLimits& limits,
                              const std::vector<double>& start, const std::vector<double>& goal,
                              std::vector<std::vector<double>>& path) {
    const auto t0 = SteadyClock::now();
    CheckCounts counts;
    const std::uint_fast32_t seed = nextSeed();
    ob::SpaceInformationPtr si = spaceFor(c, limits, counts, seed);
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<> from(si->getStateSpace()), to(si->getStateSpace());
    for (size_t j = 0; j < start.size(); ++j) from[j] = start[j], to[j] = goal[j];
    pdef->setStartAndGoalStates(from, to);
    ob::PlannerPtr planner = makePlanner(planner_(), si, seed);
    planner->setProblemDefinition(pdef);
    planner->setup();
    const ob::PlannerStatus solved = planner->solve(planningTime_());
    MotionPlanningResult r;
    r.report.planner = planner_();
    explored(*planner, si, r.report);
    if (solved == ob::PlannerStatus::EXACT_SOLUTION) {
      auto& found = *pdef->getSolutionPath()->as<og::PathGeometric>();
      r.report.rawWaypoints = found.getStateCount();
      simplify(si, seed, found);
      toPath(found, start, goal, path);
    } else {
      r = searchFailure(solved, r.report);
    }
    r.report.planningTime_s = secondsSince(t0);
    r.report.collisionChecks = counts.calls;
    r.report.collisionTime_s = counts.seconds;
    return r;
  }

  static MotionPlanningResult checkEnds(CollisionInterface& c, const JointLimits& limits,
                                        const std::vector<double>& start,
                                        const std::vector<double>& goal) {
    if (limits.lower.size() != c.jointCount() || limits.upper.size() != c.jointCount())
      return failure(MotionPlanningStatus::InvalidInput,
                     "the limits are for " + std::to_string(limits.lower.size()) +
                         " joints, the collision model has " + std::to_string(c.jointCount()));
    for (const auto& [q, what, code] :
         {std::tuple{&start, "start", MotionPlanningStatus::StartInCollision},
          std::tuple{&goal, "goal", MotionPlanningStatus::GoalInCollision}}) {
      if (Status bad = checkJointLimits(limits, *q, what); !bad)
        return failure(MotionPlanningStatus::InvalidInput, bad.message());
      const CollisionResult r = c.checkConfiguration(*q);
      if (!r.clear())
        return failure(r.colliding() ? code : MotionPlanningStatus::InvalidInput,
                       std::string("the ") + what + " collides: " + c.describe(r));
    }
    return {};
  }

  std::uint_fast32_t nextSeed() {
    // 0: a different search each time (from the clock); else every plan from the same seed.
    if (randomSeed_() != 0) return static_cast<std::uint_fast32_t>(randomSeed_());
    return static_cast<std::uint_fast32_t>(SteadyClock::now().time_since_epoch().count() &
                                           0x7fffffff) |
           1u;
  }

  static ob::SpaceInformationPtr spaceFor(CollisionInterface& c, const JointLimits& limits,
                                          CheckCounts& counts, std::uint_fast32_t seed) {
    const auto n = static_cast<unsigned int>(c.jointCount());
    auto space = std::make_shared<ob::RealVectorStateSpace>(n);
    ob::RealVectorBounds bounds(n);
    for (unsigned int j = 0; j < n; ++j)
      bounds.setLow(j, limits.lower[j]), bounds.setHigh(j, limits.upper[j]);
    space->setBounds(bounds);
    space->setStateSamplerAllocator(
        [seed](const ob::StateSpace* s) { return std::make_shared<SeededSampler>(s, seed); });
    auto si = std::make_shared<ob::SpaceInformation>(space);
    si->setStateValidityChecker(std::make_shared<ClearState>(si, c, counts));
    si->setMotionValidator(std::make_shared<ClearMotion>(si, c, counts));
    si->setup();
    return si;
  }

  // How much the search explored: a bidirectional planner tags its goal tree's states 2.
  static void explored(const ob::Planner& planner, const ob::SpaceInformationPtr& si,
                       MotionPlanningReport& report) {
    ob::PlannerData data(si);
    planner.getPlannerData(data);
    report.statesExplored = data.numVertices();
    for (unsigned int i = 0; i < data.numVertices(); ++i)
      if (data.getVertex(i).getTag() == 2) ++report.goalSideStates;
  }

  // Rounds of OMPL's shortening steps, at most kRounds or until one changes nothing: no time
  // bound, so that one seed gives one path whatever the machine's speed.
  static void simplify(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed,
                       og::PathGeometric& p) {
    constexpr int kRounds = 4;
    SeededSimplifier s(si, seed);
    for (int round = 0; round < kRounds; ++round) {
      bool changed = s.reduceVertices(p);
      changed = s.shortcutPath(p) || changed;
      changed = s.collapseCloseVertices(p) || changed;
      if (!changed) break;
    }
  }

  static void toPath(const og::PathGeometric& p, const std::vector<double>& start,
                     const std::vector<double>& goal, std::vector<std::vector<double>>& path) {
    std::vector<double> q(start.size());
    for (size_t i = 0; i < p.getStateCount(); ++i) {
      toJoints(p.getState(i), q);
      path.push_back(q);
    }
    // Exactly the given ends (OMPL's copies are the same numbers, but the caller compares them).
    path.front() = start;
    path.back() = goal;
  }

  MotionPlanningResult searchFailure(ob::PlannerStatus solved,
                                     const MotionPlanningReport& report) const {
    const size_t fromGoal = report.goalSideStates, fromStart = report.statesExplored - fromGoal;
    std::ostringstream os;
    MotionPlanningStatus code = MotionPlanningStatus::NoPathFound;
    // A goal in a pocket: its tree stays small while the start's fills the free space. A fixed
    // ratio, not a proof: a search that ran out of time in a narrow passage looks alike only if
    // the passage lies right at the goal.
    constexpr size_t kEnclosedRatio = 20;
    if (fromGoal > 0 && fromGoal * kEnclosedRatio <= fromStart) {
      code = MotionPlanningStatus::GoalEnclosed;
      os << "the goal is clear but enclosed: in PlanningTime " << planningTime_() << " s, "
         << planner_() << " grew " << fromStart << " states from the start and only " << fromGoal
         << " from the goal (almost every motion out of the goal collides)";
    } else {
      os << "no path found within PlanningTime " << planningTime_() << " s (" << planner_() << ": "
         << solved.asString() << ", " << report.statesExplored << " states explored";
      if (fromGoal > 0)
        os << ", " << fromStart << " from the start, " << fromGoal << " from the goal";
      os << ")";
    }
    MotionPlanningResult r = failure(code, os.str());
    r.report = report;
    return r;
  }

  Status configureHook() override {
    // OMPL's progress lines would go to stderr beside the deployment's log; its warnings and
    // errors still do.
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    return Status::Ok();
  }

  VProperty<std::string> planner_{"Planner", "RRTConnect", "",
                                  "OMPL planner: RRTConnect, RRT, KPIECE1 or LBKPIECE1",
                                  valid::oneOf({"RRTConnect", "RRT", "KPIECE1", "LBKPIECE1"})};
  VProperty<double> planningTime_{"PlanningTime", 1.0, "s",
                                  "longest search for a path before the plan is refused",
                                  valid::inRange(0.001, 60.0)};
  VProperty<int> randomSeed_{"RandomSeed", 1, "",
                             "seed of the search (the same seed, the same path); 0: another "
                             "seed each plan",
                             valid::inRange(0, 2147483647)};
};

}  // namespace star

STAR_EXPORT_PLUGIN(star::PluginOmplPlanning, star::MotionPlanningInterface)
