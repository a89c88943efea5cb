#pragma once
// The closed-form kinematics of an arm of the P-Rob 3's form: joint axes z y y z y z at the
// zero pose, every joint on the base z axis (an ortho-parallel base with a1 = a2 = b = 0) and
// joints 4, 5, 6 meeting in the wrist centre (a spherical wrist). Parameters as a plain struct,
// derived from a KDL chain, never typed in.
#include <kdl/chain.hpp>

#include <array>
#include <cstddef>

#include "star/Status.hpp"
#include "star/Transform3D.hpp"

namespace star::analytic {

using Joints = std::array<double, 6>;

struct Prob3Parameters {
  double c1 = 0;  // height of joint 2 (the shoulder) above the base
  double c2 = 0;  // joint 2 to joint 3
  double c3 = 0;  // joint 3 to the wrist centre (joint 5)
  double c4 = 0;  // wrist centre to the tool
};

// Refuses, naming the joint and what does not fit, a chain that is not of this form.
Expected<Prob3Parameters> parametersFromChain(const KDL::Chain& chain);

Transform3D forward(const Prob3Parameters& p, const Joints& q);

// The tool's geometric Jacobian, column-major (6 values per joint: the tool centre point's
// velocity, then the angular velocity, both in the base frame), from the joint axes of forward():
// column i is (z_i x (tool - p_i), z_i) for joint i's axis z_i through a point p_i of it.
using Jacobian = std::array<double, 36>;
Jacobian jacobian(const Prob3Parameters& p, const Joints& q);

// Which of the (up to) eight solutions: shoulder towards the wrist centre or away from it,
// sign of the elbow (q3) and of the wrist (q5).
struct Branch {
  bool shoulderBack = false;
  bool elbowNegative = false;
  bool wristNegative = false;
};
Branch branchOf(const Prob3Parameters& p, const Joints& q);

struct Solution {
  Joints q{};
  Branch branch;
};

// The eight branches' solutions: a fixed size, nothing allocated.
struct Solutions {
  std::array<Solution, 8> items;
  size_t count = 0;
  const Solution* begin() const { return items.data(); }
  const Solution* end() const { return items.data() + count; }
};

enum class SolveStatus { Solved, OutOfReach };

// Solutions a seed may continue to without changing its arm's branch: the seed's shoulder, and
// its elbow unless anyElbow (the seed's elbow is straight, where the two meet). The wrist is
// not filtered: both wrist signs cost no more than one.
struct ArmFilter {
  bool shoulderBack = false;
  bool elbowNegative = false;
  bool anyElbow = false;
};

// Every solution of the eight branches (limits not applied). In singular cases the free
// joints take the values of `hint`: q1 when the wrist centre is on the joint-1 axis, q4 when
// the wrist is straight (q5 = 0); results are never NaN. The branches share their
// trigonometry: one acos and three atan2 for the arm (q1, and the two angles q2 is made of),
// three atan2 for each elbow's wrist; the back shoulder's wrists and the wrist flips follow by
// symmetry. With `only`, just the solutions it lets through (fewer wrists to solve), in the
// same order.
SolveStatus inverse(const Prob3Parameters& p, const Transform3D& pose, const Joints& hint,
                    Solutions& out, const ArmFilter* only = nullptr);

}  // namespace star::analytic
