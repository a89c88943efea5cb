#pragma once
// Transform3D <-> KDL::Frame, for plugins built on KDL. Inline: the line planner converts once
// per point, and an exported function of a shared library is not inlined (it could be
// interposed).
#include <kdl/frames.hpp>

#include "star/Transform3D.hpp"

namespace star::kinematics {

inline KDL::Frame toKdl(const Transform3D& t) {
  const auto& r = t.rotation();
  const auto& p = t.position();
  return KDL::Frame(KDL::Rotation(r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8]),
                    KDL::Vector(p[0], p[1], p[2]));
}

inline Transform3D fromKdl(const KDL::Frame& f) {
  const KDL::Rotation& m = f.M;
  return Transform3D({f.p.x(), f.p.y(), f.p.z()}, {m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1),
                                                   m(1, 2), m(2, 0), m(2, 1), m(2, 2)});
}

}  // namespace star::kinematics
