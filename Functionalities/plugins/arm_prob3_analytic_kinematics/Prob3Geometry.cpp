#include "Prob3Geometry.hpp"

#include <kdl/frames.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace star::analytic {

namespace {

constexpr double kGeometryTolerance = 1e-9;

double wrapAngle(double a) { return std::remainder(a, 2 * M_PI); }

// Rz(a) * Ry(b), row-major.
std::array<double, 9> rzRy(double a, double b) {
  const double ca = std::cos(a), sa = std::sin(a), cb = std::cos(b), sb = std::sin(b);
  return {ca * cb, -sa, ca * sb, sa * cb, ca, sa * sb, -sb, 0, cb};
}

std::array<double, 9> mul(const std::array<double, 9>& a, const std::array<double, 9>& b) {
  std::array<double, 9> m{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        m[size_t(i * 3 + j)] += a[size_t(i * 3 + k)] * b[size_t(k * 3 + j)];
  return m;
}

// Rz(a) Ry(b) Rz(c)
std::array<double, 9> zyz(double a, double b, double c) {
  const double cc = std::cos(c), sc = std::sin(c);
  return mul(rzRy(a, b), {cc, -sc, 0, sc, cc, 0, 0, 0, 1});
}

}  // namespace

Expected<Prob3Parameters> parametersFromChain(const KDL::Chain& chain) {
  const char* expectedAxis = "zyyzyz";
  KDL::Frame f = KDL::Frame::Identity();
  std::vector<double> heights;
  std::vector<std::string> names;
  for (const KDL::Segment& seg : chain.segments) {
    const KDL::Joint& j = seg.getJoint();
    if (j.getType() != KDL::Joint::Fixed) {
      const size_t i = heights.size();
      if (i >= 6)
        return Status::Failure("the chain has more than 6 movable joints ('" + j.getName() + "')");
      if (j.getType() != KDL::Joint::RotAxis && j.getType() != KDL::Joint::RotZ &&
          j.getType() != KDL::Joint::RotY)
        return Status::Failure("joint '" + j.getName() + "' is not revolute");
      const KDL::Vector origin = f * j.JointOrigin();
      const KDL::Vector axis = f.M * j.JointAxis();
      const KDL::Vector want = expectedAxis[i] == 'z' ? KDL::Vector(0, 0, 1) : KDL::Vector(0, 1, 0);
      if (KDL::dot(axis, want) < 1 - kGeometryTolerance) {
        std::ostringstream os;
        os << "joint " << i + 1 << " ('" << j.getName() << "') turns about (" << axis.x() << ", "
           << axis.y() << ", " << axis.z() << ") at the zero pose; this form needs +"
           << expectedAxis[i] << " (axes z y y z y z)";
        return Status::Failure(os.str());
      }
      if (std::hypot(origin.x(), origin.y()) > kGeometryTolerance) {
        std::ostringstream os;
        os << "joint " << i + 1 << " ('" << j.getName() << "') is at (" << origin.x() << ", "
           << origin.y() << ", " << origin.z()
           << ") m at the zero pose, off the base z axis: this form needs every joint on it "
              "(no shoulder, elbow or wrist offsets)";
        return Status::Failure(os.str());
      }
      heights.push_back(origin.z());
      names.push_back(j.getName());
    }
    f = f * seg.pose(0.0);
  }
  if (heights.size() != 6)
    return Status::Failure("the chain has " + std::to_string(heights.size()) +
                           " movable joints; this form needs 6");
  if (std::hypot(f.p.x(), f.p.y()) > kGeometryTolerance)
    return Status::Failure("the tool is off the base z axis at the zero pose");
  double roll = 0, pitch = 0, yaw = 0;
  f.M.GetRPY(roll, pitch, yaw);
  if (std::fabs(roll) + std::fabs(pitch) + std::fabs(yaw) > kGeometryTolerance)
    return Status::Failure(
        "the tool frame is rotated at the zero pose; this form needs it "
        "aligned with the base");
  Prob3Parameters p;
  p.c1 = heights[1];
  p.c2 = heights[2] - heights[1];
  p.c3 = heights[4] - heights[2];
  p.c4 = f.p.z() - heights[4];
  if (!(p.c2 > 0) || !(p.c3 > 0) || p.c4 < 0)
    return Status::Failure("the joints are not in order along the arm (c2 = " +
                           std::to_string(p.c2) + ", c3 = " + std::to_string(p.c3) + ")");
  return p;
}

Transform3D forward(const Prob3Parameters& p, const Joints& q) {
  const double s2 = std::sin(q[1]), c2 = std::cos(q[1]);
  const double s23 = std::sin(q[1] + q[2]), c23 = std::cos(q[1] + q[2]);
  const double reach = p.c2 * s2 + p.c3 * s23;  // in the arm's plane
  const double c1 = std::cos(q[0]), s1 = std::sin(q[0]);
  const std::array<double, 9> r = mul(rzRy(q[0], q[1] + q[2]), zyz(q[3], q[4], q[5]));
  const Transform3D::Vector wrist = {c1 * reach, s1 * reach, p.c1 + p.c2 * c2 + p.c3 * c23};
  return Transform3D({wrist[0] + p.c4 * r[2], wrist[1] + p.c4 * r[5], wrist[2] + p.c4 * r[8]}, r);
}

Branch branchOf(const Prob3Parameters& p, const Joints& q) {
  const double reach = p.c2 * std::sin(q[1]) + p.c3 * std::sin(q[1] + q[2]);
  return Branch{reach < 0, q[2] < 0, q[4] < 0};
}

SolveStatus inverse(const Prob3Parameters& p, const Transform3D& pose, const Joints& hint,
                    std::vector<Solution>& out) {
  out.clear();
  const auto& pos = pose.position();
  const double wx = pos[0] - p.c4 * pose.r(0, 2), wy = pos[1] - p.c4 * pose.r(1, 2),
               wz = pos[2] - p.c4 * pose.r(2, 2);
  const double rxy = std::hypot(wx, wy), h = wz - p.c1;
  const bool onAxis = rxy < 1e-12;
  bool reachable = false;
  for (int shoulder = 0; shoulder < 2; ++shoulder) {
    const double q1 =
        onAxis ? hint[0] + (shoulder ? M_PI : 0.0) : std::atan2(wy, wx) + (shoulder ? M_PI : 0.0);
    const double r = shoulder ? -rxy : rxy;
    double cos3 = (r * r + h * h - p.c2 * p.c2 - p.c3 * p.c3) / (2 * p.c2 * p.c3);
    if (cos3 > 1 + 1e-12 || cos3 < -1 - 1e-12) continue;
    reachable = true;
    cos3 = std::clamp(cos3, -1.0, 1.0);
    for (int elbow = 0; elbow < 2; ++elbow) {
      const double q3 = std::acos(cos3) * (elbow ? -1 : 1);
      const double q2 =
          std::atan2(r, h) - std::atan2(p.c3 * std::sin(q3), p.c2 + p.c3 * std::cos(q3));
      const std::array<double, 9> r03 = rzRy(wrapAngle(q1), q2 + q3);
      std::array<double, 9> m{};  // R03^T R
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          for (int k = 0; k < 3; ++k) m[size_t(i * 3 + j)] += r03[size_t(k * 3 + i)] * pose.r(k, j);
      const double s5 = std::hypot(m[2], m[5]);
      for (int wrist = 0; wrist < 2; ++wrist) {
        Solution s;
        s.branch = Branch{shoulder == 1, elbow == 1, wrist == 1};
        const double sign = wrist ? -1.0 : 1.0;
        double q4 = 0, q5 = 0, q6 = 0;
        if (s5 < 1e-10) {  // wrist straight: only q4 + q6 (or q4 - q6) is fixed
          q5 = m[8] > 0 ? 0.0 : M_PI * sign;
          q4 = hint[3];
          const double sum = std::atan2(m[3], m[0]);  // Rz(q4) Ry(q5) Rz(q6) with q5 = 0
          q6 = m[8] > 0 ? sum - q4 : q4 - sum;
        } else {
          // q4 from the third column; q6 from q4 + q6, which the upper-left block holds as
          // (1 + cos q5) (cos, sin)(q4 + q6) for either wrist sign: well conditioned even
          // when q5 is tiny, where q6 from the third row alone would not be.
          q5 = sign * std::atan2(s5, m[8]);
          q4 = std::atan2(sign * m[5], sign * m[2]);
          q6 = std::atan2(m[3] - m[1], m[0] + m[4]) - q4;
        }
        s.q = {wrapAngle(q1), wrapAngle(q2), q3, wrapAngle(q4), q5, wrapAngle(q6)};
        out.push_back(s);
      }
    }
  }
  return reachable ? SolveStatus::Solved : SolveStatus::OutOfReach;
}

}  // namespace star::analytic
