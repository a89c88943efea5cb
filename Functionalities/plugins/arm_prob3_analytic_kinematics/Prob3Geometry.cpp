#include "Prob3Geometry.hpp"

#include <kdl/frames.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "star/eigen/EigenFrames.hpp"

namespace star::analytic {

namespace {

constexpr double kGeometryTolerance = 1e-9;

using Matrix3 = Eigen::Matrix3d;

// Into [-pi, pi] for the angles built here, which are within 3 pi (sums and differences of two
// atan2 results, or one plus pi): cheaper than std::remainder, to within a rounding of 2 pi.
double wrapAngle(double a) {
  if (a > M_PI) return a - 2 * M_PI;
  if (a < -M_PI) return a + 2 * M_PI;
  return a;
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
  const double q23 = q[1] + q[2];
  const double s1 = std::sin(q[0]), c1 = std::cos(q[0]);
  const double s2 = std::sin(q[1]), c2 = std::cos(q[1]);
  const double s23 = std::sin(q23), c23 = std::cos(q23);
  const double s4 = std::sin(q[3]), c4 = std::cos(q[3]);
  const double s5 = std::sin(q[4]), c5 = std::cos(q[4]);
  const double s6 = std::sin(q[5]), c6 = std::cos(q[5]);
  // R = Rz(q1) Ry(q2 + q3) Rz(q4) Ry(q5) Rz(q6): the arm's and the wrist's factors written out
  // (each a product of a z and a y turn), one product between them.
  Matrix3 arm, wrist;
  arm << c1 * c23, -s1, c1 * s23, s1 * c23, c1, s1 * s23, -s23, 0, c23;
  wrist << c4 * c5 * c6 - s4 * s6, -c4 * c5 * s6 - s4 * c6, c4 * s5,  //
      s4 * c5 * c6 + c4 * s6, -s4 * c5 * s6 + c4 * c6, s4 * s5,       //
      -s5 * c6, s5 * s6, c5;
  const Matrix3 r = arm * wrist;
  const double reach = p.c2 * s2 + p.c3 * s23;  // in the arm's plane
  const Eigen::Vector3d tool =
      Eigen::Vector3d(c1 * reach, s1 * reach, p.c1 + p.c2 * c2 + p.c3 * c23) + p.c4 * r.col(2);
  return fromEigen(tool, r);
}

Jacobian jacobian(const Prob3Parameters& p, const Joints& q) {
  const double s1 = std::sin(q[0]), c1 = std::cos(q[0]);
  const double s2 = std::sin(q[1]), c2 = std::cos(q[1]);
  const double s23 = std::sin(q[1] + q[2]), c23 = std::cos(q[1] + q[2]);
  const double s4 = std::sin(q[3]), c4 = std::cos(q[3]);
  const double s5 = std::sin(q[4]), c5 = std::cos(q[4]);
  // Joints 2 and 3 turn about the arm plane's normal; 4 about the forearm; 5 about the forearm's
  // y after q4; 6 about the tool's z. Joints 4 to 6 pass through the wrist centre.
  const Eigen::Vector3d z1(0, 0, 1), zArm(-s1, c1, 0), zForearm(c1 * s23, s1 * s23, c23);
  const Eigen::Vector3d x23(c1 * c23, s1 * c23, -s23);  // the forearm frame's x
  const Eigen::Vector3d z5 = -s4 * x23 + c4 * zArm;
  const Eigen::Vector3d z6 = c5 * zForearm + s5 * (c4 * x23 + s4 * zArm);
  const double reach = p.c2 * s2 + p.c3 * s23;
  const Eigen::Vector3d shoulder(0, 0, p.c1);
  const Eigen::Vector3d elbow(c1 * p.c2 * s2, s1 * p.c2 * s2, p.c1 + p.c2 * c2);
  const Eigen::Vector3d wrist(c1 * reach, s1 * reach, p.c1 + p.c2 * c2 + p.c3 * c23);
  const Eigen::Vector3d tool = wrist + p.c4 * z6;
  const std::array<std::pair<Eigen::Vector3d, Eigen::Vector3d>, 6> axes{{{z1, shoulder},
                                                                         {zArm, shoulder},
                                                                         {zArm, elbow},
                                                                         {zForearm, wrist},
                                                                         {z5, wrist},
                                                                         {z6, wrist}}};
  Jacobian out{};
  for (size_t j = 0; j < 6; ++j) {
    const Eigen::Vector3d v = axes[j].first.cross(tool - axes[j].second);
    for (int i = 0; i < 3; ++i) {
      out[j * 6 + static_cast<size_t>(i)] = v[i];
      out[j * 6 + 3 + static_cast<size_t>(i)] = axes[j].first[i];
    }
  }
  return out;
}

Branch branchOf(const Prob3Parameters& p, const Joints& q) {
  const double reach = p.c2 * std::sin(q[1]) + p.c3 * std::sin(q[1] + q[2]);
  return Branch{reach < 0, q[2] < 0, q[4] < 0};
}

namespace {

using RotationMap = Eigen::Map<const EigenRowMajor3>;  // eigenRotation()

// What every branch of one pose shares: the wrist centre as joint 2 sees it, the elbow angle,
// the front shoulder's arm plane and the two angles q2 is made of.
struct ArmPlane {
  Eigen::Vector3d wrist;  // the wrist centre
  double rxy = 0, h = 0;  // its distance from the base z axis, its height above joint 2
  double cos3 = 1, sin3 = 0, q3 = 0;
  double q1 = 0;          // the front shoulder
  Matrix3 front;          // the pose's rotation seen from the front shoulder's arm plane
  double ca = 1, sa = 0;  // alpha, the direction of the wrist centre from joint 2
  double bx = 0, by = 0;  // the forearm seen from joint 2, beta its angle
  double cb = 1, sb = 0;  // of beta
  double cd = 1, sd = 0;  // of q3 - beta
};

// The wrist of the front shoulder for one elbow (the back shoulder's follows by symmetry).
struct Wrist {
  Matrix3 m;
  bool straight = false;
  double q4 = 0, q5 = 0, q6 = 0;
};

// False if no elbow angle puts the wrist centre where the pose wants it.
bool solveElbow(const Prob3Parameters& p, const Transform3D& pose, const RotationMap& rotation,
                ArmPlane& a) {
  a.wrist = eigenPosition(pose) - p.c4 * rotation.col(2);
  a.rxy = std::sqrt(a.wrist.x() * a.wrist.x() + a.wrist.y() * a.wrist.y());
  a.h = a.wrist.z() - p.c1;
  // Both shoulders put the wrist centre at the same distance from joint 2 (reach +-rxy, height
  // h), so they share the elbow angle.
  double cos3 = (a.rxy * a.rxy + a.h * a.h - p.c2 * p.c2 - p.c3 * p.c3) / (2 * p.c2 * p.c3);
  if (!(cos3 <= 1 + 1e-12 && cos3 >= -1 - 1e-12)) return false;
  a.cos3 = std::clamp(cos3, -1.0, 1.0);
  a.q3 = std::acos(a.cos3);
  a.sin3 = std::sqrt((1 - a.cos3) * (1 + a.cos3));  // (1 - c)(1 + c): exact near c = 1
  return true;
}

// Joint 1, the front shoulder, and its cosine and sine without trigonometry.
void solveFrontShoulder(const RotationMap& rotation, double hint1, ArmPlane& a) {
  const bool onAxis = a.rxy < 1e-12;
  a.q1 = onAxis ? std::remainder(hint1, 2 * M_PI) : std::atan2(a.wrist.y(), a.wrist.x());
  const double c1 = onAxis ? std::cos(a.q1) : a.wrist.x() / a.rxy;
  const double s1 = onAxis ? std::sin(a.q1) : a.wrist.y() / a.rxy;
  // The pose's rotation seen from the front shoulder's arm plane: Rz(q1)^T R, row by row (Rz
  // mixes only the first two rows). The back shoulder turns that plane by pi.
  a.front.row(0) = c1 * rotation.row(0) + s1 * rotation.row(1);
  a.front.row(1) = c1 * rotation.row(1) - s1 * rotation.row(0);
  a.front.row(2) = rotation.row(2);
}

// q2 = shoulder * alpha - elbow * beta with alpha the direction of the wrist centre from
// joint 2 and beta the forearm's angle seen from there; q2 + q3 = shoulder * alpha +
// elbow * (q3 - beta). Their cosines and sines by the sum formulas.
void solveShoulderAngles(const Prob3Parameters& p, ArmPlane& a) {
  const double rho = std::sqrt(a.rxy * a.rxy + a.h * a.h);
  a.ca = rho > 0 ? a.h / rho : 1.0;
  a.sa = rho > 0 ? a.rxy / rho : 0.0;
  a.bx = p.c2 + p.c3 * a.cos3;
  a.by = p.c3 * a.sin3;
  const double lb = std::sqrt(a.bx * a.bx + a.by * a.by);
  a.cb = lb > 0 ? a.bx / lb : 1.0;
  a.sb = lb > 0 ? a.by / lb : 0.0;
  a.cd = a.cos3 * a.cb + a.sin3 * a.sb;
  a.sd = a.sin3 * a.cb - a.cos3 * a.sb;
}

// Which (shoulder, elbow) pairs to give: all, or those `only` lets through. Where the elbow is
// straight both elbows are the same solution, and a filter passes both. Returns how many.
int wantedPairs(const ArmFilter* only, double q3, bool (&wanted)[2][2]) {
  for (int shoulder = 0; shoulder < 2; ++shoulder)
    for (int elbow = 0; elbow < 2; ++elbow)
      wanted[shoulder][elbow] =
          !only || ((shoulder == 1) == only->shoulderBack &&
                    ((elbow == 1) == only->elbowNegative || only->anyElbow || q3 < 1e-9));
  return wanted[0][0] + wanted[0][1] + wanted[1][0] + wanted[1][1];
}

// The wrist of the front shoulder, per elbow: R03^T R = Ry(q2 + q3)^T (Rz(q1)^T R), which is
// Rz(q4) Ry(q5) Rz(q6). The back shoulder needs no wrist of its own: its q2 + q3 is minus the
// front's with the other elbow, and Ry(-t) Rz(pi) = Rz(pi) Ry(t), so its wrist matrix with
// elbow e is Rz(pi) times the front's with elbow -e: the same q5 and q6, q4 + pi.
void solveWrists(const ArmPlane& a, const bool (&wanted)[2][2], Wrist (&wrists)[2]) {
  for (int elbow = 0; elbow < 2; ++elbow) {
    if (!wanted[0][elbow] && !wanted[1][1 - elbow]) continue;
    const double eps = elbow ? -1.0 : 1.0;
    Wrist& w = wrists[elbow];
    // Ry(-(q2 + q3)) times front, row by row (Ry mixes only the first and the last row).
    const double c23 = a.ca * a.cd - eps * a.sa * a.sd, s23 = a.sa * a.cd + eps * a.ca * a.sd;
    w.m.row(0) = c23 * a.front.row(0) - s23 * a.front.row(2);
    w.m.row(1) = a.front.row(1);
    w.m.row(2) = s23 * a.front.row(0) + c23 * a.front.row(2);
    const double s5 = std::sqrt(w.m(0, 2) * w.m(0, 2) + w.m(1, 2) * w.m(1, 2));
    w.straight = s5 < 1e-10;
    if (!w.straight) {
      // q4 from the third column; q6 from q4 + q6, which the upper-left block holds as
      // (1 + cos q5) (cos, sin)(q4 + q6) for either wrist sign: well conditioned even when q5
      // is tiny, where q6 from the third row alone would not be.
      w.q5 = std::atan2(s5, w.m(2, 2));
      w.q4 = std::atan2(w.m(1, 2), w.m(0, 2));
      w.q6 = wrapAngle(std::atan2(w.m(1, 0) - w.m(0, 1), w.m(0, 0) + w.m(1, 1)) - w.q4);
    }
  }
}

// The arm's joints q1, q2, q3 of one (shoulder, elbow) pair with the wrist's two solutions.
// `turn` is the back shoulder's Rz(pi): q4 + pi, or, with the wrist straight, q4 + q6 + pi.
void appendWristFlips(double q1, double q2, double q3, const Wrist& w, double turn, Branch branch,
                      const Joints& hint, Solutions& out) {
  for (int flip = 0; flip < 2; ++flip) {
    Solution& s = out.items[out.count++];
    s.branch = branch;
    s.branch.wristNegative = flip == 1;
    if (w.straight) {  // only q4 + q6 (or q4 - q6) is fixed: q4 from the hint
      const double q4hint = std::remainder(hint[3], 2 * M_PI);
      const double sum = std::atan2(w.m(1, 0), w.m(0, 0)) + turn;  // q5 = 0: Rz(q4 + q6)
      const bool up = w.m(2, 2) > 0;
      s.q = {q1,
             q2,
             q3,
             q4hint,
             up ? 0.0 : (flip ? -M_PI : M_PI),
             std::remainder(up ? sum - q4hint : q4hint - sum, 2 * M_PI)};
    } else {
      // The wrist's two solutions: (q4, q5, q6) and (q4 + pi, -q5, q6 + pi).
      s.q = {q1,
             q2,
             q3,
             wrapAngle(w.q4 + (flip ? M_PI - turn : turn)),
             flip ? -w.q5 : w.q5,
             flip ? wrapAngle(w.q6 + M_PI) : w.q6};
    }
  }
}

}  // namespace

SolveStatus inverse(const Prob3Parameters& p, const Transform3D& pose, const Joints& hint,
                    Solutions& out, const ArmFilter* only) {
  out.count = 0;
  const RotationMap rotation = eigenRotation(pose);
  ArmPlane a;
  if (!solveElbow(p, pose, rotation, a)) return SolveStatus::OutOfReach;
  solveFrontShoulder(rotation, hint[0], a);
  solveShoulderAngles(p, a);
  bool wanted[2][2];
  const int pairs = wantedPairs(only, a.q3, wanted);
  // Several pairs share alpha and beta; a single one (a line's next point) needs only its q2.
  const double alpha = pairs > 1 ? std::atan2(a.rxy, a.h) : 0.0;
  const double beta = pairs > 1 ? std::atan2(a.by, a.bx) : 0.0;
  Wrist wrists[2];
  solveWrists(a, wanted, wrists);
  for (int shoulder = 0; shoulder < 2; ++shoulder) {
    const double sigma = shoulder ? -1.0 : 1.0;
    const double q1s = shoulder ? wrapAngle(a.q1 + M_PI) : a.q1;
    for (int elbow = 0; elbow < 2; ++elbow) {
      if (!wanted[shoulder][elbow]) continue;
      const double eps = elbow ? -1.0 : 1.0;
      const double q2 = pairs > 1 ? wrapAngle(sigma * alpha - eps * beta)
                                  : std::atan2(sigma * a.sa * a.cb - eps * a.ca * a.sb,
                                               a.ca * a.cb + sigma * eps * a.sa * a.sb);
      appendWristFlips(q1s, q2, eps * a.q3, wrists[shoulder ? 1 - elbow : elbow],
                       shoulder ? M_PI : 0.0, Branch{shoulder == 1, elbow == 1, false}, hint, out);
    }
  }
  return SolveStatus::Solved;
}

}  // namespace star::analytic
