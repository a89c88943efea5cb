#pragma once
// An independent reference for the P-Rob 3's collision model (no FCL, no URDF): the shapes of
// docs/prob3.md's "Collision shapes" table, placed by the reference FK, sampled on their surfaces,
// and exact point-to-shape distances. The sampled distance of two shapes is within the sample
// spacing of the truth; a sample of one inside the other is a certain collision.
#include <Eigen/Geometry>

#include <array>
#include <string>
#include <vector>

#include "Prob3Reference.hpp"

namespace collref {

struct RefShape {
  int link;    // 0 base_link, 1..6 prob3_link1..6, 7 prob3_flange
  char kind;   // 'b' box, 'c' cylinder, 's' sphere
  bool axisY;  // a cylinder along the link's y
  Eigen::Vector3d centre;
  Eigen::Vector3d size;  // box x y z; cylinder r h; sphere r
};

inline const std::vector<RefShape>& table() {
  static const std::vector<RefShape> shapes = {
      {0, 'b', false, {0, 0, 0.051}, {0.21, 0.32, 0.10}},
      {0, 'b', false, {0, 0, 0.151}, {0.21, 0.22, 0.10}},
      {0, 'c', false, {0, 0, 0.173}, {0.090, 0.10, 0}},
      {1, 'c', false, {0, 0, 0.0555}, {0.090, 0.07, 0}},
      {1, 'c', true, {0, 0.05, 0.1485}, {0.085, 0.09, 0}},
      {2, 'c', true, {0, -0.05, 0.005}, {0.090, 0.09, 0}},
      {2, 'c', false, {0, 0, 0.115}, {0.080, 0.06, 0}},
      {2, 'c', false, {0, 0, 0.180}, {0.085, 0.07, 0}},
      {2, 'c', true, {0, -0.055, 0.285}, {0.070, 0.10, 0}},
      {3, 'c', true, {0, 0.055, -0.0005}, {0.070, 0.10, 0}},
      {3, 'c', false, {0, 0, 0.1225}, {0.080, 0.09, 0}},
      {4, 'c', false, {0, 0, 0.049}, {0.080, 0.07, 0}},
      {4, 'c', true, {0, 0.05, 0.142}, {0.069, 0.09, 0}},
      {5, 'c', true, {0, -0.05, -0.0055}, {0.071, 0.095, 0}},
      {5, 'c', false, {0, 0, 0.1045}, {0.073, 0.07, 0}},
      {6, 'c', false, {0, 0, 0.02775}, {0.0683, 0.04, 0}},
      {7, 'c', false, {0, 0, -0.014}, {0.080, 0.07, 0}},
      {7, 's', false, {0, 0, 0.026}, {0.080, 0, 0}},
      {7, 'b', false, {0, 0, 0.1235}, {0.04, 0.14, 0.131}},
  };
  return shapes;
}

inline const char* linkName(int link) {
  static const char* names[] = {"base_link",   "prob3_link1", "prob3_link2", "prob3_link3",
                                "prob3_link4", "prob3_link5", "prob3_link6", "prob3_flange"};
  return names[link];
}

// Link frames 0..7 (base, the six joints' child links, the flange).
inline std::array<Eigen::Isometry3d, 8> linkFrames(const prob3ref::Q& q) {
  std::array<Eigen::Isometry3d, 8> f;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  f[0] = t;
  for (size_t i = 0; i < 6; ++i) {
    t.translate(Eigen::Vector3d(0, 0, prob3ref::kOffsetZ[i]));
    t.rotate(Eigen::AngleAxisd(
        q[i], prob3ref::kAxis[i] == 'z' ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitY()));
    f[i + 1] = t;
  }
  t.translate(Eigen::Vector3d(0, 0, prob3ref::kFlange));
  f[7] = t;
  return f;
}

struct Placed {
  RefShape shape;        // padded
  Eigen::Isometry3d at;  // shape frame in the base (a cylinder's axis is its z)
};

inline std::vector<Placed> place(const prob3ref::Q& q, double padding) {
  const auto frames = linkFrames(q);
  std::vector<Placed> out;
  for (RefShape s : table()) {
    Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
    local.translate(s.centre);
    if (s.axisY) local.rotate(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()));
    if (s.kind == 'b') s.size += Eigen::Vector3d::Constant(2 * padding);
    if (s.kind == 'c') s.size += Eigen::Vector3d(padding, 2 * padding, 0);
    if (s.kind == 's') s.size[0] += padding;
    out.push_back({s, frames[static_cast<size_t>(s.link)] * local});
  }
  return out;
}

// Signed distance of a point from a placed shape (< 0 inside). Exact.
inline double pointDistance(const Placed& p, const Eigen::Vector3d& world) {
  const Eigen::Vector3d x = p.at.inverse() * world;
  const Eigen::Vector3d& s = p.shape.size;
  if (p.shape.kind == 's') return x.norm() - s[0];
  if (p.shape.kind == 'b') {
    const Eigen::Vector3d d = x.cwiseAbs() - s / 2;
    return d.cwiseMax(0.0).norm() + std::min(d.maxCoeff(), 0.0);
  }
  const double radial = std::hypot(x[0], x[1]) - s[0];
  const double axial = std::fabs(x[2]) - s[1] / 2;
  if (radial <= 0 && axial <= 0) return std::max(radial, axial);
  return std::hypot(std::max(radial, 0.0), std::max(axial, 0.0));
}

// Points on the surface, about `spacing` apart.
inline std::vector<Eigen::Vector3d> samples(const Placed& p, double spacing) {
  std::vector<Eigen::Vector3d> local;
  const Eigen::Vector3d& s = p.shape.size;
  auto steps = [&](double length) { return std::max(2, static_cast<int>(length / spacing) + 1); };
  if (p.shape.kind == 'b') {
    for (int axis = 0; axis < 3; ++axis)
      for (int sign : {-1, 1}) {
        const int u = (axis + 1) % 3, v = (axis + 2) % 3;
        const int nu = steps(s[u]), nv = steps(s[v]);
        for (int i = 0; i < nu; ++i)
          for (int k = 0; k < nv; ++k) {
            Eigen::Vector3d x;
            x[axis] = sign * s[axis] / 2;
            x[u] = -s[u] / 2 + s[u] * i / (nu - 1);
            x[v] = -s[v] / 2 + s[v] * k / (nv - 1);
            local.push_back(x);
          }
      }
  } else if (p.shape.kind == 'c') {
    const double r = s[0], h = s[1];
    const int na = steps(2 * M_PI * r), nz = steps(h), nr = steps(r);
    for (int a = 0; a < na; ++a) {
      const double ang = 2 * M_PI * a / na;
      for (int k = 0; k < nz; ++k)
        local.emplace_back(r * std::cos(ang), r * std::sin(ang), -h / 2 + h * k / (nz - 1));
      for (int i = 0; i < nr; ++i)
        for (int sign : {-1, 1})
          local.emplace_back(r * i / (nr - 1) * std::cos(ang), r * i / (nr - 1) * std::sin(ang),
                             sign * h / 2);
    }
  } else {
    const double r = s[0];
    const int nt = steps(M_PI * r), np = steps(2 * M_PI * r);
    for (int i = 0; i < nt; ++i)
      for (int k = 0; k < np; ++k) {
        const double th = M_PI * i / (nt - 1), ph = 2 * M_PI * k / np;
        local.emplace_back(r * std::sin(th) * std::cos(ph), r * std::sin(th) * std::sin(ph),
                           r * std::cos(th));
      }
  }
  std::vector<Eigen::Vector3d> out;
  out.reserve(local.size());
  for (const auto& x : local) out.push_back(p.at * x);
  return out;
}

struct Verdict {
  bool certainCollision = false;
  std::string pair;       // of the certain collision, "a/b" (table: "scene:table")
  double smallest = 1e9;  // smallest sampled distance over the checked pairs (upper bound)
};

// The checked pairs: links two or more apart along the chain, at least one of them moving;
// every moving link against the table (the half-space z < 0).
inline Verdict judge(const prob3ref::Q& q, double padding, double spacing) {
  const std::vector<Placed> placed = place(q, padding);
  std::vector<std::vector<Eigen::Vector3d>> pts;
  for (const auto& p : placed) pts.push_back(samples(p, spacing));
  Verdict v;
  for (size_t i = 0; i < placed.size(); ++i) {
    const int li = placed[i].shape.link;
    if (li >= 1)
      for (const auto& x : pts[i]) {
        if (x.z() < 0 && !v.certainCollision) {
          v.certainCollision = true;
          v.pair = std::string(linkName(li)) + "/scene:table";
        }
        v.smallest = std::min(v.smallest, x.z());
      }
    for (size_t k = i + 1; k < placed.size(); ++k) {
      const int lk = placed[k].shape.link;
      if (std::abs(li - lk) <= 1 || (li == 0 && lk == 0)) continue;
      for (const auto& x : pts[i]) {
        const double d = pointDistance(placed[k], x);
        if (d < 0 && !v.certainCollision) {
          v.certainCollision = true;
          v.pair = std::string(linkName(li)) + "/" + linkName(lk);
        }
        v.smallest = std::min(v.smallest, d);
      }
      for (const auto& x : pts[k]) {
        const double d = pointDistance(placed[i], x);
        if (d < 0 && !v.certainCollision) {
          v.certainCollision = true;
          v.pair = std::string(linkName(li)) + "/" + linkName(lk);
        }
        v.smallest = std::min(v.smallest, d);
      }
    }
  }
  return v;
}

// A quick, conservative test for goal generators: every moving shape's bounding sphere
// (padded) is above the table, and those of the forearm, wrist and gripper (prob3_link3 on)
// are clear of the base's bounding cylinder (radius 0.2, height 0.233 with the padding).
inline bool clearOfTableAndBase(const prob3ref::Q& q, double padding = 0.01) {
  for (const Placed& p : place(q, padding)) {
    if (p.shape.link == 0) continue;
    const Eigen::Vector3d& s = p.shape.size;
    const double bound = p.shape.kind == 'b'   ? (s / 2).norm()
                         : p.shape.kind == 'c' ? std::hypot(s[0], s[1] / 2)
                                               : s[0];
    const Eigen::Vector3d c = p.at.translation();
    if (c.z() - bound <= 0.0) return false;
    if (p.shape.link >= 3 && std::hypot(c.x(), c.y()) - bound <= 0.2 && c.z() - bound <= 0.233)
      return false;
  }
  return true;
}

// The same for every waypoint of the line from q0 to goal on q0's branch (1 mm steps).
inline bool lineClearOfTableAndBase(const prob3ref::Q& q0, const Eigen::Isometry3d& goal) {
  const prob3ref::Branch branch = prob3ref::branchOf(q0);
  const Eigen::Isometry3d a = prob3ref::fk(q0);
  const Eigen::Quaterniond qa(a.linear()), qb(goal.linear());
  const double len = (goal.translation() - a.translation()).norm();
  const int n = std::max(1, int(std::ceil(std::max(len / 0.001, qa.angularDistance(qb) / 0.01))));
  for (int i = 0; i <= n; ++i) {
    const double f = double(i) / n;
    Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
    p.translation() = a.translation() + f * (goal.translation() - a.translation());
    p.linear() = qa.slerp(f, qb).toRotationMatrix();
    const auto q = prob3ref::ik(p, branch);
    if (!q || !clearOfTableAndBase(*q)) return false;
  }
  return true;
}

}  // namespace collref
