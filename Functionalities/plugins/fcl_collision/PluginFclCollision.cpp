// PluginFclCollision: the CollisionInterface over FCL's primitive shapes.
// Robot shapes: the <collision> elements (box, cylinder, sphere) of the chain's links in the URDF,
// each grown by Padding. Link frames: the KDL chain the kinematics plugins use. Exact distances:
// FCL's own GJK solver (GJKSolver_indep: no allocation, unlike the libccd path for cylinders);
// half-spaces by their closed form. A bounding-sphere pass skips the pairs that cannot touch
// (or cannot be the closest), then a separating-axis pass.
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/detail/gjk_solver_indep.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <variant>

#include "Scene.hpp"
#include "star/CollisionInterface.hpp"
#include "star/Config.hpp"
#include "star/JointLimits.hpp"
#include "star/Plugin.hpp"
#include "star/XmlFile.hpp"
#include "star/eigen/EigenFrames.hpp"
#include "star/kdl_chain/UrdfChain.hpp"

namespace star {

namespace {

using Tf = fcl::Transform3d;
using Vec = fcl::Vector3d;
using Geometry = std::variant<fcl::Boxd, fcl::Cylinderd, fcl::Sphered>;

enum class Kind { Box, Cylinder, Sphere, HalfSpace };

struct Shape {
  Kind kind = Kind::Box;
  Geometry geom{fcl::Boxd(1, 1, 1)};
  double halfX = 0, halfY = 0, halfZ = 0;  // box half extents; cylinder r, r, h/2; sphere r
  Tf local = Tf::Identity();               // in its link's frame (robot) or the base (scene)
  double bound = 0;                        // bounding-sphere radius about the shape's centre
  Vec normal = Vec::UnitZ();               // half-space: solid where normal . x < offset
  double offset = 0;
  int body = -1;
  int link = -1;  // robot: index in the chain's links (0: BaseLink); scene: -1
};

struct ShapePair {
  int a, b;  // shape indices; b may be a scene shape
};

void setBox(Shape& s, double x, double y, double z) {
  s.kind = Kind::Box;
  s.geom = fcl::Boxd(x, y, z);
  s.halfX = x / 2, s.halfY = y / 2, s.halfZ = z / 2;
  s.bound = std::sqrt(s.halfX * s.halfX + s.halfY * s.halfY + s.halfZ * s.halfZ);
}
void setCylinder(Shape& s, double r, double length) {
  s.kind = Kind::Cylinder;
  s.geom = fcl::Cylinderd(r, length);
  s.halfX = s.halfY = r, s.halfZ = length / 2;
  s.bound = std::sqrt(r * r + s.halfZ * s.halfZ);
}
void setSphere(Shape& s, double r) {
  s.kind = Kind::Sphere;
  s.geom = fcl::Sphered(r);
  s.halfX = s.halfY = s.halfZ = r;
  s.bound = r;
}

// Signed distance of a convex shape (at `t`) from a half-space's boundary: > 0 outside the
// solid. Exact: the shape's support point in -normal.
double halfSpaceDistance(const Shape& s, const Tf& t, const Shape& h) {
  const double centre = h.normal.dot(t.translation()) - h.offset;
  const auto& R = t.linear();
  double extent = 0;
  switch (s.kind) {
    case Kind::Box:
      extent = s.halfX * std::fabs(h.normal.dot(R.col(0))) +
               s.halfY * std::fabs(h.normal.dot(R.col(1))) +
               s.halfZ * std::fabs(h.normal.dot(R.col(2)));
      break;
    case Kind::Cylinder: {
      const double c = std::fabs(h.normal.dot(R.col(2)));
      extent = s.halfZ * c + s.halfX * std::sqrt(std::max(0.0, 1 - c * c));
      break;
    }
    case Kind::Sphere:
      extent = s.halfX;
      break;
    case Kind::HalfSpace:
      extent = INFINITY;  // two half-spaces are never paired
      break;
  }
  return centre - extent;
}

// Half the width of a shape's projection on the unit axis n.
double extent(const Shape& s, const Tf& t, const Vec& n) {
  const auto& R = t.linear();
  switch (s.kind) {
    case Kind::Box:
      return s.halfX * std::fabs(n.dot(R.col(0))) + s.halfY * std::fabs(n.dot(R.col(1))) +
             s.halfZ * std::fabs(n.dot(R.col(2)));
    case Kind::Cylinder: {
      const double c = std::fabs(n.dot(R.col(2)));
      return s.halfZ * c + s.halfX * std::sqrt(std::max(0.0, 1 - c * c));
    }
    case Kind::Sphere:
      return s.halfX;
    case Kind::HalfSpace:
      break;
  }
  return INFINITY;
}

// A lower bound on the distance of two convex shapes: the widest gap between their projections
// on a few axes (the line between their centres, their own axes and face normals). Projection
// does not lengthen distances, so a gap > 0 proves them apart; it is exact for two spheres.
double separation(const Shape& a, const Tf& ta, const Shape& b, const Tf& tb) {
  const Vec d = tb.translation() - ta.translation();
  double best = -INFINITY;
  auto axis = [&](const Vec& n) {
    const double len = n.norm();
    if (!(len > 1e-12)) return;
    const Vec u = n / len;
    best = std::max(best, std::fabs(u.dot(d)) - extent(a, ta, u) - extent(b, tb, u));
  };
  axis(d);
  for (const auto* s : {&a, &b}) {
    const Tf& t = s == &a ? ta : tb;
    if (s->kind == Kind::Sphere) continue;
    axis(t.linear().col(2));
    if (s->kind == Kind::Box) {
      axis(t.linear().col(0));
      axis(t.linear().col(1));
    }
  }
  return best;
}

}  // namespace

class PluginFclCollision final : public CollisionInterface {
 public:
  PluginFclCollision() {
    registerProperty(urdf_, baseLink_, tipLink_, scene_, padding_, resolution_, excluded_);
  }

  const std::vector<std::string>& jointNames() const override { return jointNames_; }
  const std::vector<std::string>& bodies() const override { return bodyNames_; }
  const std::vector<SceneObstacle>& obstacles() const override { return obstacles_; }
  double padding() const override { return padding_(); }
  double resolution() const override { return step_; }
  std::vector<std::string> inputFiles() const override {
    return scenePath_.empty() ? std::vector<std::string>{} : std::vector<std::string>{scenePath_};
  }

  CollisionResult checkConfiguration(const std::vector<double>& q, CollisionQuery query, int skipA,
                                     int skipB) override {
    CollisionResult r = validate(q, "configuration");
    if (!r.clear()) return r;
    computeFrames(q);
    return checkPairs(query, skipA, skipB);
  }

  CollisionResult checkMotion(const std::vector<double>& qa, const std::vector<double>& qb,
                              int allowFirst, int allowSecond) override {
    CollisionResult r = validate(qa, "the motion's start");
    if (r.clear()) r = validate(qb, "the motion's end");
    if (!r.clear()) return r;
    double depth = allowFirst == CollisionResult::kNone
                       ? 0
                       : (computeFrames(qa), pairDepth(allowFirst, allowSecond));
    return motion(qa, qb, true, allowFirst, allowSecond, CollisionQuery::Collision, depth);
  }

  TrajectoryCollisionResult checkTrajectory(const manipulation_msgs::JointTrajectory& t,
                                            bool clearance) override {
    TrajectoryCollisionResult out;
    out.waypoints = t.points.size();
    if (t.points.empty()) {
      out.result.code = CollisionStatus::InvalidInput;
      out.result.invalid = "the trajectory has no point";
      return out;
    }
    const CollisionQuery query = clearance ? CollisionQuery::Clearance : CollisionQuery::Collision;
    CollisionResult first = checkConfiguration(t.points.front().positions, query,
                                               CollisionResult::kNone, CollisionResult::kNone);
    int allowA = CollisionResult::kNone, allowB = CollisionResult::kNone;
    double depth = 0, smallest = first.clearance;
    if (first.colliding()) {
      out.startInCollision = true;
      out.start = first;
      allowA = first.first, allowB = first.second;
      depth = pairDepth(allowA, allowB);
      // Only one pair may be in collision at the start: the way out of two is not searched.
      first =
          checkConfiguration(t.points.front().positions, CollisionQuery::Collision, allowA, allowB);
    }
    if (!first.clear()) {
      out.result = first;
      out.waypoint = 1;
      return out;
    }
    int closeA = first.first, closeB = first.second;
    for (size_t i = 1; i < t.points.size(); ++i) {
      CollisionResult r = motion(t.points[i - 1].positions, t.points[i].positions, false, allowA,
                                 allowB, query, depth);
      if (!r.clear()) {
        out.result = r;
        out.waypoint = r.fraction >= 1 ? i + 1 : i;
        if (r.fraction >= 1) out.result.fraction = 0;
        const double n = static_cast<double>(t.points.size() - 1);
        out.pathFraction = (static_cast<double>(i - 1) + r.fraction) / n;
        return out;
      }
      if (r.clearance < smallest) smallest = r.clearance, closeA = r.first, closeB = r.second;
    }
    out.result.clearance = smallest;
    out.result.first = closeA;
    out.result.second = closeB;
    return out;
  }

  std::string describe(const CollisionResult& r) const override {
    std::ostringstream os;
    switch (r.code) {
      case CollisionStatus::InvalidInput:
        return std::string("invalid input: ") + r.invalid +
               (r.joints.ok() ? "" : ": " + star::describe(r.joints));
      case CollisionStatus::Collision:
        os << bodyName(r.first) << " and " << bodyName(r.second) << " collide (padding "
           << padding_() << " m)";
        return os.str();
      case CollisionStatus::Clear:
        os << "clear";
        if (std::isfinite(r.clearance))
          os << ", clearance " << r.clearance << " m (" << bodyName(r.first) << " to "
             << bodyName(r.second) << ", beyond the padding)";
        return os.str();
    }
    return "?";
  }

 protected:
  Status configureHook() override;

 private:
  // Any finite configuration of the right size (the collision model holds no joint limits);
  // `what` names it in the answer.
  CollisionResult validate(const std::vector<double>& q, const char* what) const {
    CollisionResult r;
    r.joints = checkJointValues(q, jointNames_.size());
    if (!r.joints.ok()) {
      r.code = CollisionStatus::InvalidInput;
      r.invalid = what;
    }
    return r;
  }

  void computeFrames(const std::vector<double>& q) {
    KDL::Frame f = KDL::Frame::Identity();
    unsigned j = 0;
    for (size_t s = 0; s < chain_.segments.size(); ++s) {
      const KDL::Segment& seg = chain_.segments[s];
      const bool moving = seg.getJoint().getType() != KDL::Joint::Fixed;
      f = f * seg.pose(moving ? q[j++] : 0.0);
      Tf& t = linkFrames_[s + 1];
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) t.linear()(r, c) = f.M(r, c);
        t.translation()(r) = f.p(r);
      }
    }
    for (size_t i = 0; i < robotShapes_; ++i) {
      const Shape& s = shapes_[i];
      world_[i] = linkFrames_[static_cast<size_t>(s.link)] * s.local;
    }
  }

  // Distance between two shapes (<= 0: touching), after computeFrames.
  double distance(int ia, int ib) const {
    const Shape& a = shapes_[static_cast<size_t>(ia)];
    const Shape& b = shapes_[static_cast<size_t>(ib)];
    const Tf& ta = world_[static_cast<size_t>(ia)];
    const Tf& tb = world_[static_cast<size_t>(ib)];
    if (b.kind == Kind::HalfSpace) return halfSpaceDistance(a, ta, b);
    double d = 0;
    const bool apart = std::visit(
        [&](const auto& ga, const auto& gb) {
          return solver_.shapeDistance(ga, ta, gb, tb, &d, nullptr, nullptr);
        },
        a.geom, b.geom);
    return apart ? d : 0.0;
  }

  // How deep two bodies are in each other (0: apart), after computeFrames. Allocates (EPA):
  // only for the way out of a collision.
  double pairDepth(int bodyA, int bodyB) {
    double deepest = 0;
    for (const ShapePair& p : pairs_) {
      const Shape& a = shapes_[static_cast<size_t>(p.a)];
      const Shape& b = shapes_[static_cast<size_t>(p.b)];
      if (!((a.body == bodyA && b.body == bodyB) || (a.body == bodyB && b.body == bodyA))) continue;
      const Tf& ta = world_[static_cast<size_t>(p.a)];
      const Tf& tb = world_[static_cast<size_t>(p.b)];
      if (b.kind == Kind::HalfSpace) {
        deepest = std::max(deepest, -halfSpaceDistance(a, ta, b));
        continue;
      }
      std::vector<fcl::ContactPoint<double>> contacts;
      const bool touch = std::visit(
          [&](const auto& ga, const auto& gb) {
            return solver_.shapeIntersect(ga, ta, gb, tb, &contacts);
          },
          a.geom, b.geom);
      if (!touch) continue;
      double d = 1e-9;  // touching, depth unknown
      for (const auto& c : contacts) d = std::max(d, c.penetration_depth);
      deepest = std::max(deepest, d);
    }
    return deepest;
  }

  // Whether the pair's bodies are the two a query leaves out.
  static bool skipped(const Shape& a, const Shape& b, int skipA, int skipB) {
    return (a.body == skipA && b.body == skipB) || (a.body == skipB && b.body == skipA);
  }

  // The clearance starts from the pair that was closest last time (the arm moves little
  // between two queries): with a small best distance at once, most pairs are skipped in
  // checkPairs. Returns that pair's index (-1: none), its distance in `best` and its bodies in
  // `r`, which is a collision if they touch.
  int seedFromLastClosest(int skipA, int skipB, double& best, CollisionResult& r) {
    if (lastClosest_ < 0) return -1;
    const ShapePair& p = pairs_[static_cast<size_t>(lastClosest_)];
    const Shape& a = shapes_[static_cast<size_t>(p.a)];
    const Shape& b = shapes_[static_cast<size_t>(p.b)];
    if (skipped(a, b, skipA, skipB)) return -1;
    best = distance(p.a, p.b);
    r.first = a.body;
    r.second = b.body;
    if (best <= 0) {
      r.code = CollisionStatus::Collision;
      r.clearance = best;
    }
    return lastClosest_;
  }

  // Whether a pair is farther apart than what counts (any gap without `wantClearance`, else
  // `best`) without FCL's exact distance: first by the bounding spheres, then by the
  // separating axes.
  bool provablyFarther(const ShapePair& p, bool wantClearance, double best) {
    const Shape& a = shapes_[static_cast<size_t>(p.a)];
    const Shape& b = shapes_[static_cast<size_t>(p.b)];
    const Tf& ta = world_[static_cast<size_t>(p.a)];
    const double lower =
        b.kind == Kind::HalfSpace
            ? b.normal.dot(ta.translation()) - b.offset - a.bound
            : (ta.translation() - world_[static_cast<size_t>(p.b)].translation()).norm() - a.bound -
                  b.bound;
    if (lower > 0 && (!wantClearance || lower >= best)) return true;
    if (b.kind == Kind::HalfSpace) return false;
    const double gap = separation(a, ta, b, world_[static_cast<size_t>(p.b)]);
    return gap > 0 && (!wantClearance || gap >= best);
  }

  CollisionResult checkPairs(CollisionQuery query, int skipA, int skipB) {
    CollisionResult r;
    const bool wantClearance = query == CollisionQuery::Clearance;
    double best = INFINITY;
    const int seeded = wantClearance ? seedFromLastClosest(skipA, skipB, best, r) : -1;
    if (!r.clear()) return r;
    for (size_t i = 0; i < pairs_.size(); ++i) {
      if (static_cast<int>(i) == seeded) continue;
      const ShapePair& p = pairs_[i];
      const Shape& a = shapes_[static_cast<size_t>(p.a)];
      const Shape& b = shapes_[static_cast<size_t>(p.b)];
      if (skipped(a, b, skipA, skipB) || provablyFarther(p, wantClearance, best)) continue;
      const double d = distance(p.a, p.b);
      if (d <= 0) {
        r.code = CollisionStatus::Collision;
        r.first = a.body;
        r.second = b.body;
        r.clearance = wantClearance ? d : INFINITY;
        if (wantClearance) lastClosest_ = static_cast<int>(i);
        return r;
      }
      if (d < best) {
        best = d;
        r.first = a.body;
        r.second = b.body;
        if (wantClearance) lastClosest_ = static_cast<int>(i);
      }
    }
    if (wantClearance) {
      r.clearance = best;
    } else {
      r.first = r.second = CollisionResult::kNone;
    }
    return r;
  }

  // The motion qa -> qb; `withStart`: qa is checked too. `depth`: of the allowed pair at qa,
  // updated to its depth at qb.
  CollisionResult motion(const std::vector<double>& qa, const std::vector<double>& qb,
                         bool withStart, int allowA, int allowB, CollisionQuery query,
                         double& depth) {
    CollisionResult r = validate(qa, "configuration");
    if (!r.clear()) return r;
    r = validate(qb, "configuration");
    if (!r.clear()) {
      r.fraction = 1;  // at qb: a trajectory's answer names qb's waypoint
      return r;
    }
    double travel = 0;
    for (size_t j = 0; j < qa.size(); ++j) travel += reach_[j] * std::fabs(qb[j] - qa[j]);
    const double steps = std::max(1.0, std::ceil(travel / step_ - 1e-12));
    if (!(steps < 1e7)) {
      r.code = CollisionStatus::InvalidInput;
      r.invalid = "the motion is too long to check";
      return r;
    }
    const int n = static_cast<int>(steps);
    double smallest = INFINITY;
    int closeA = CollisionResult::kNone, closeB = CollisionResult::kNone;
    for (int i = withStart ? 0 : 1; i <= n; ++i) {
      const double f = static_cast<double>(i) / n;
      for (size_t j = 0; j < qa.size(); ++j) scratch_[j] = qa[j] + f * (qb[j] - qa[j]);
      if (i == n) scratch_ = qb;  // exactly the end point (no rounding)
      computeFrames(scratch_);
      CollisionResult c = checkPairs(query, allowA, allowB);
      if (c.clear() && allowA != CollisionResult::kNone) {
        const double d = pairDepth(allowA, allowB);
        if (d > depth + 1e-6) {  // deeper again, or touching again after it was apart
          c.code = CollisionStatus::Collision;
          c.first = allowA;
          c.second = allowB;
          c.clearance = query == CollisionQuery::Clearance ? 0.0 : INFINITY;
        }
        depth = std::min(depth, d);
      }
      if (!c.clear()) {
        c.fraction = f;
        return c;
      }
      if (c.clearance < smallest) smallest = c.clearance, closeA = c.first, closeB = c.second;
    }
    r.clearance = smallest;
    r.first = closeA;
    r.second = closeB;
    return r;
  }

  Status loadShapes(const std::string& urdfPath, const std::vector<std::string>& links);
  Status loadScene();
  Status buildPairs(const std::vector<std::string>& links, size_t firstMoving);

  VProperty<std::string> urdf_{"Urdf", "prob3.urdf", "",
                               "URDF file with <collision> shapes, absolute or on STAR_CFG_PATH"};
  VProperty<std::string> baseLink_{"BaseLink", "base_link", "", "first link of the chain"};
  VProperty<std::string> tipLink_{"TipLink", "tcp_link", "", "last link of the chain"};
  VProperty<std::string> scene_{"Scene", "scenes/default.xml", "",
                                "scene file of obstacles in the base frame (on STAR_CFG_PATH); "
                                "empty: no obstacles"};
  VProperty<double> padding_{"Padding", 0.01, "m",
                             "added to every robot shape: two robot shapes keep 2 x Padding "
                             "apart, a robot shape and an obstacle 1 x",
                             valid::inRange(0.0, 0.5)};
  VProperty<double> resolution_{"Resolution", 0.01, "m",
                                "largest motion of any robot point between two checks of a "
                                "motion (the smaller of this and Padding when Padding > 0)",
                                valid::inRange(1e-4, 0.5)};
  VProperty<std::string> excluded_{"ExcludedPairs", "", "",
                                   "pairs of bodies never checked against each other, 'a b; c "
                                   "d' (link names, or scene:NAME)"};

  std::vector<std::string> jointNames_;
  KDL::Chain chain_;
  std::vector<std::string> bodyNames_;
  std::vector<Shape> shapes_;  // robot shapes first (robotShapes_ of them), then the scene's
  size_t robotShapes_ = 0;
  std::vector<ShapePair> pairs_;
  std::vector<Tf, Eigen::aligned_allocator<Tf>> linkFrames_, world_;
  std::vector<double> reach_;    // per joint: bound on a robot point's speed per rad (m/rad)
  std::vector<double> scratch_;  // an interpolated configuration
  double step_ = 0.01;
  int lastClosest_ = -1;  // index in pairs_ of the last clearance's closest pair
  std::string scenePath_;
  std::vector<SceneObstacle> obstacles_;
  fcl::detail::GJKSolver_indep<double> solver_;
};

Status PluginFclCollision::configureHook() {
  auto path = findConfigFile(urdf_());
  if (!path) return Status::Failure("property Urdf: " + path.message());
  // Geometry only: the joint limits are the kinematics' (given once, where its plugin reads them).
  auto loaded = kinematics::loadChainFromUrdf(path.value(), baseLink_(), tipLink_(),
                                              kinematics::UrdfLimits::Ignored);
  if (!loaded) return loaded.status();
  const kinematics::UrdfChain& c = loaded.value();
  chain_ = c.chain;
  jointNames_ = c.jointNames;
  std::vector<std::string> links{baseLink_()};
  size_t firstMoving = 0;  // links before it are fixed to the base
  for (const KDL::Segment& s : chain_.segments) {
    links.push_back(s.getName());
    if (firstMoving == 0 && s.getJoint().getType() != KDL::Joint::Fixed)
      firstMoving = links.size() - 1;
  }
  shapes_.clear();
  bodyNames_.clear();
  if (Status s = loadShapes(path.value(), links); !s) return s;
  if (Status s = loadScene(); !s) return s;
  if (Status s = buildPairs(links, firstMoving); !s) return s;

  // The motion bound: a rotation dq about joint j moves a point at distance r from its axis by
  // at most r dq; r is at most the chain's length from the joint to the link plus the shape's
  // reach from the link's origin (triangle inequality, whatever the joints between). Translations
  // move every point after them by dq.
  reach_.assign(jointNames_.size(), 0.0);
  size_t j = 0;
  for (size_t s = 0; s < chain_.segments.size(); ++s) {
    const KDL::Joint& joint = chain_.segments[s].getJoint();
    if (joint.getType() == KDL::Joint::Fixed) continue;
    const bool translation = joint.getType() >= KDL::Joint::TransAxis;
    double chainLength = 0, worst = 0;
    for (size_t k = s; k < chain_.segments.size(); ++k) {
      if (k > s) chainLength += chain_.segments[k].getFrameToTip().p.Norm();
      for (size_t i = 0; i < robotShapes_; ++i)
        if (shapes_[i].link == static_cast<int>(k + 1))
          worst = std::max(worst,
                           chainLength + shapes_[i].local.translation().norm() + shapes_[i].bound);
    }
    reach_[j++] = translation ? 1.0 : worst;
  }
  step_ = padding_() > 0 ? std::min(padding_(), resolution_()) : resolution_();
  linkFrames_.assign(links.size(), Tf::Identity());
  world_.assign(shapes_.size(), Tf::Identity());
  for (size_t i = robotShapes_; i < shapes_.size(); ++i) world_[i] = shapes_[i].local;
  scratch_.assign(jointNames_.size(), 0.0);
  if (logger())
    logger()->info(
        "collision model from {}: {} robot shapes on {} bodies, {} obstacles ({}), {} "
        "pairs, padding {} m, motion step {} m",
        urdf_(), robotShapes_, bodyNames_.size() - (shapes_.size() - robotShapes_),
        shapes_.size() - robotShapes_, scenePath_.empty() ? "no scene" : scenePath_, pairs_.size(),
        padding_(), step_);
  return Status::Ok();
}

// The lines of the <collision> elements of each <link> in the file, read as XML (not through
// urdfdom, which leaves out those it cannot read).
static Expected<std::map<std::string, std::vector<int>>> collisionLines(
    const std::string& urdfPath) {
  tinyxml2::XMLDocument doc;
  if (Status s = loadXmlFile(doc, urdfPath); !s) return s.prefixed("URDF");
  std::map<std::string, std::vector<int>> out;
  const tinyxml2::XMLElement* robot = doc.RootElement();
  for (const tinyxml2::XMLElement* link = robot ? robot->FirstChildElement("link") : nullptr; link;
       link = link->NextSiblingElement("link")) {
    const char* name = link->Attribute("name");
    if (!name) continue;
    std::vector<int>& lines = out[name];
    for (const tinyxml2::XMLElement* c = link->FirstChildElement("collision"); c;
         c = c->NextSiblingElement("collision"))
      lines.push_back(c->GetLineNum());
  }
  return out;
}

// urdfdom drops a <collision> it cannot read (a NaN size, an empty <geometry>) with a line on
// stderr and builds the link without it: a pose touching that part would be called clear.
// Every <collision> of the file is in the model, or the model is refused.
static Status checkEveryCollisionRead(const urdf::Link& link,
                                      const std::map<std::string, std::vector<int>>& written,
                                      const std::string& urdfPath) {
  const auto lines = written.find(link.name);
  const size_t inFile = lines == written.end() ? 0 : lines->second.size();
  if (link.collision_array.size() == inFile) return Status::Ok();
  std::string at;
  if (lines != written.end())
    for (int line : lines->second) at += (at.empty() ? "" : ", ") + std::to_string(line);
  return Status::Failure("URDF " + urdfPath + ": link '" + link.name + "' has " +
                         std::to_string(inFile) + " <collision> elements (lines " + at +
                         ") but urdfdom read " + std::to_string(link.collision_array.size()) +
                         ": at least one of them is not valid (a size, radius or origin that is "
                         "not a finite number, or an empty <geometry>); the collision model "
                         "would miss it");
}

static bool finitePositive(std::initializer_list<double> v) {
  for (double x : v)
    if (!std::isfinite(x) || !(x > 0)) return false;
  return true;
}

// The shape of a <geometry>, grown by `pad` on every side; `where` names it in a refusal.
static Status shapeOf(const urdf::Geometry& geometry, double pad, const std::string& where,
                      Shape& s) {
  switch (geometry.type) {
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(geometry);
      if (!finitePositive({b.dim.x, b.dim.y, b.dim.z}))
        return Status::Failure(where + "box sizes must be finite and > 0");
      setBox(s, b.dim.x + 2 * pad, b.dim.y + 2 * pad, b.dim.z + 2 * pad);
      return Status::Ok();
    }
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(geometry);
      if (!finitePositive({c.radius, c.length}))
        return Status::Failure(where + "cylinder radius and length must be finite and > 0");
      setCylinder(s, c.radius + pad, c.length + 2 * pad);
      return Status::Ok();
    }
    case urdf::Geometry::SPHERE: {
      const auto& sp = static_cast<const urdf::Sphere&>(geometry);
      if (!finitePositive({sp.radius}))
        return Status::Failure(where + "sphere radius must be finite and > 0");
      setSphere(s, sp.radius + pad);
      return Status::Ok();
    }
    default:
      return Status::Failure(where +
                             "is a mesh; this plugin checks boxes, cylinders and spheres "
                             "(describe the link with those, docs/collision.md)");
  }
}

// The shape's place on its link, from the <collision>'s <origin>.
static Status placeShape(const urdf::Pose& o, const std::string& where, Shape& s) {
  double qx = o.rotation.x, qy = o.rotation.y, qz = o.rotation.z, qw = o.rotation.w;
  for (double v : {o.position.x, o.position.y, o.position.z, qx, qy, qz, qw})
    if (!std::isfinite(v)) return Status::Failure(where + "its <origin> is not finite");
  const double qn = std::sqrt(qx * qx + qy * qy + qz * qz + qw * qw);
  if (!(qn > 1e-9)) return Status::Failure(where + "its <origin> rotation is degenerate");
  s.local = Tf::Identity();
  s.local.linear() = Eigen::Quaterniond(qw / qn, qx / qn, qy / qn, qz / qn).toRotationMatrix();
  s.local.translation() = Vec(o.position.x, o.position.y, o.position.z);
  return Status::Ok();
}

Status PluginFclCollision::loadShapes(const std::string& urdfPath,
                                      const std::vector<std::string>& links) {
  // The URDF as the chain was read (no FIFO, no DOCTYPE, the joint graph checked).
  auto loaded = kinematics::loadUrdfModel(urdfPath);
  if (!loaded) return loaded.status();
  const urdf::ModelInterfaceSharedPtr& model = loaded.value();
  const Expected<std::map<std::string, std::vector<int>>> written = collisionLines(urdfPath);
  if (!written) return written.status();
  const double pad = padding_();
  for (size_t l = 0; l < links.size(); ++l) {
    urdf::LinkConstSharedPtr link = model->getLink(links[l]);
    if (!link) continue;
    if (Status bad = checkEveryCollisionRead(*link, written.value(), urdfPath); !bad) return bad;
    int body = -1;
    int k = 0;
    for (const urdf::CollisionSharedPtr& col : link->collision_array) {
      ++k;
      const std::string where =
          "URDF " + urdfPath + ": link '" + links[l] + "', <collision> " + std::to_string(k) + ": ";
      if (!col || !col->geometry) return Status::Failure(where + "has no <geometry>");
      Shape s;
      if (Status bad = shapeOf(*col->geometry, pad, where, s); !bad) return bad;
      if (Status bad = placeShape(col->origin, where, s); !bad) return bad;
      if (body < 0) {
        body = static_cast<int>(bodyNames_.size());
        bodyNames_.push_back(links[l]);
      }
      s.body = body;
      s.link = static_cast<int>(l);
      shapes_.push_back(s);
    }
  }
  robotShapes_ = shapes_.size();
  if (robotShapes_ == 0)
    return Status::Failure("URDF " + urdfPath + ": no link from '" + baseLink_() + "' to '" +
                           tipLink_() +
                           "' has a <collision> element: there is nothing to check (add "
                           "collision shapes, see docs/collision.md)");
  return Status::Ok();
}

Status PluginFclCollision::loadScene() {
  scenePath_.clear();
  obstacles_.clear();
  if (scene_().empty()) return Status::Ok();
  auto path = findConfigFile(scene_());
  if (!path) return Status::Failure("property Scene: " + path.message());
  scenePath_ = path.value();
  auto scene = collision::loadScene(scenePath_);
  if (!scene) return Status::Failure("property Scene: " + scene.message());
  for (const collision::Obstacle& o : scene.value()) {
    Shape s;
    using K = collision::Obstacle::Kind;
    switch (o.kind) {
      case K::Box:
        setBox(s, o.size[0], o.size[1], o.size[2]);
        break;
      case K::Cylinder:
        setCylinder(s, o.size[0], o.size[1]);
        break;
      case K::Sphere:
        setSphere(s, o.size[0]);
        break;
      case K::HalfSpace:
        s.kind = Kind::HalfSpace;
        s.normal = Vec(o.normal[0], o.normal[1], o.normal[2]);
        s.offset = o.offset;
        s.bound = INFINITY;
        break;
    }
    s.local = toEigen(
        Transform3D::fromXYZRPY(o.xyz[0], o.xyz[1], o.xyz[2], o.rpy[0], o.rpy[1], o.rpy[2]));
    s.body = static_cast<int>(bodyNames_.size());
    bodyNames_.push_back("scene:" + o.name);
    shapes_.push_back(s);
    obstacles_.push_back(o);
  }
  return Status::Ok();
}

Status PluginFclCollision::buildPairs(const std::vector<std::string>& links, size_t firstMoving) {
  // Excluded body pairs from the cfg: "a b; c d".
  std::vector<std::pair<int, int>> excluded;
  std::stringstream all(excluded_());
  std::string item;
  while (std::getline(all, item, ';')) {
    std::istringstream is(item);
    std::vector<std::string> names;
    std::string n;
    while (is >> n) names.push_back(n);
    if (names.empty()) continue;
    if (names.size() != 2)
      return Status::Failure("property ExcludedPairs: '" + item +
                             "' is not a pair of two body names");
    std::pair<int, int> ids{-1, -1};
    for (int k = 0; k < 2; ++k) {
      const auto it =
          std::find(bodyNames_.begin(), bodyNames_.end(), names[static_cast<size_t>(k)]);
      if (it == bodyNames_.end()) {
        std::string known;
        for (const auto& b : bodyNames_) known += (known.empty() ? "" : ", ") + b;
        return Status::Failure("property ExcludedPairs: '" + names[static_cast<size_t>(k)] +
                               "' is not a body (bodies: " + known + ")");
      }
      (k == 0 ? ids.first : ids.second) = static_cast<int>(it - bodyNames_.begin());
    }
    excluded.push_back(ids);
  }
  auto isExcluded = [&](int a, int b) {
    for (const auto& [x, y] : excluded)
      if ((x == a && y == b) || (x == b && y == a)) return true;
    return false;
  };
  pairs_.clear();
  lastClosest_ = -1;
  const auto moving = [&](const Shape& s) { return s.link >= static_cast<int>(firstMoving); };
  for (size_t i = 0; i < robotShapes_; ++i) {
    const Shape& a = shapes_[i];
    // Itself: not the same link, its parent or its child (they touch at their joint by
    // construction), and not two links that cannot move against each other.
    for (size_t k = i + 1; k < robotShapes_; ++k) {
      const Shape& b = shapes_[k];
      if (std::abs(a.link - b.link) <= 1) continue;
      if (!moving(a) && !moving(b)) continue;
      if (isExcluded(a.body, b.body)) continue;
      pairs_.push_back({static_cast<int>(i), static_cast<int>(k)});
    }
    // The scene: only links that move (the base stands on its mounting surface).
    if (!moving(a)) continue;
    for (size_t k = robotShapes_; k < shapes_.size(); ++k)
      if (!isExcluded(a.body, shapes_[k].body))
        pairs_.push_back({static_cast<int>(i), static_cast<int>(k)});
  }
  (void)links;
  return Status::Ok();
}

}  // namespace star

STAR_EXPORT_PLUGIN(star::PluginFclCollision, star::CollisionInterface)
