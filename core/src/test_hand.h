// A small hand built in code for the hand and kinematics tests: every joint type, a fixed
// tip, two branches, tilted origins and a Shadow-like coupled pair.
//
//   palm -a (revolute z)-> l1 -slide (prismatic)-> l2 -tip (fixed)-> l3 [finger "thumb"]
//   palm -b (revolute x)-> l4 -c (revolute y)-> l5 [finger "index"]
//   dofs: a, slide, b, c; joints b and c both see (q_b + q_c) / 2.
#pragma once

#include <cmath>
#include <random>
#include <vector>

#include "dexwrench/hand.h"
#include "dexwrench/kinematics.h"

namespace dexwrench::testing {

// Row-major rotation of roll-pitch-yaw (URDF convention: R = Rz(yaw) Ry(pitch) Rx(roll)).
inline std::array<double, 9> rpy_rotation(double roll, double pitch, double yaw) {
  const double cr = std::cos(roll), sr = std::sin(roll), cp = std::cos(pitch), sp = std::sin(pitch),
               cy = std::cos(yaw), sy = std::sin(yaw);
  // clang-format off
  return {cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,
          sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,
          -sp,     cp * sr,                cp * cr};
  // clang-format on
}

inline HandModel make_test_hand() {
  HandModel hand;
  hand.name = "testhand";
  hand.source = "test_hand.h";
  hand.links = {{"palm", -1}, {"l1", 0}, {"l2", 1}, {"l3", 2}, {"l4", 3}, {"l5", 4}};
  const double s = 1 / std::sqrt(2.0);
  auto joint = [](std::string name, JointType type, int parent, int child,
                  std::array<double, 3> rpy, std::array<double, 3> xyz,
                  std::array<double, 3> axis) {
    HandJoint j;
    j.name = std::move(name);
    j.type = type;
    j.parent_link = parent;
    j.child_link = child;
    j.origin.rotation = rpy_rotation(rpy[0], rpy[1], rpy[2]);
    j.origin.translation = xyz;
    j.axis = axis;
    return j;
  };
  hand.joints = {
      joint("a", JointType::kRevolute, 0, 1, {0.1, 0.2, 0.3}, {0.01, 0.02, 0.03}, {0, 0, 1}),
      joint("slide", JointType::kPrismatic, 1, 2, {-0.4, 0.0, 0.5}, {0.0, 0.0, 0.05}, {s, s, 0}),
      joint("tip", JointType::kFixed, 2, 3, {0.0, 0.3, 0.0}, {0.0, 0.01, 0.02}, {0, 0, 1}),
      joint("b", JointType::kRevolute, 0, 4, {0.0, 0.7, 0.0}, {-0.03, 0.0, 0.06}, {1, 0, 0}),
      joint("c", JointType::kRevolute, 4, 5, {0.2, 0.0, -0.1}, {0.0, 0.0, 0.04}, {0, 1, 0}),
  };
  hand.joints[0].terms = {{0, 1.0}};
  hand.joints[1].terms = {{1, 1.0}};
  hand.joints[3].terms = {{2, 0.5}, {3, 0.5}};
  hand.joints[4].terms = {{2, 0.5}, {3, 0.5}};
  hand.dofs = {
      {"a", 0, -1.0, 1.0}, {"slide", 1, 0.0, 0.02}, {"b", 3, -0.5, 1.5}, {"c", 4, 0.0, 1.5}};
  hand.seed = {0.0, 0.01, 0.2, 0.3};
  hand.dof_groups = {{"joints", {0, 1, 2, 3}}};
  hand.spheres = {{0, {0.01, 0.0, 0.0}, 0.02},   {1, {0.0, 0.01, 0.02}, 0.01},
                  {2, {0.0, 0.0, 0.01}, 0.01},   {3, {0.0, 0.0, 0.0}, 0.008},
                  {4, {0.0, 0.0, 0.02}, 0.01},   {5, {0.003, 0.0, 0.02}, 0.008},
                  {5, {0.0, 0.002, 0.03}, 0.007}};
  hand.fingers = {{"thumb", 3, {0.0, 0.001, 0.01}, 0.008}, {"index", 5, {0.0, 0.0, 0.03}, 0.007}};
  hand.palm.link = 0;
  hand.palm.pose.rotation = {0, 1, 0, -1, 0, 0, 0, 0, 1};  // normal -y, thumb +x, finger +z
  hand.palm.pose.translation = {0.0, 0.0, 0.05};
  hand.ignore_pairs = {{0, 1}, {1, 2}};
  hand.self_collision_buffer = {0, 0, 0, 0.001, 0, 0.001};
  return hand;
}

// Random poses (joints inside their limits), adjoints and steps for B poses, with the
// double reference of forward, backward and retract: what the float paths are checked against.
struct KinematicsCase {
  std::vector<double> q, d_spheres, d_contacts, delta;  // [B][D], [B][S][3], [B][m][3], [B][T]
  KinematicsState state;                                // forward at q
  std::vector<double> grad, retracted;                  // backward [B][T], retract [B][D]
};

inline KinematicsCase make_kinematics_case(const Kinematics& kinematics, const std::vector<int>& fingers, int B,
                                           unsigned seed) {
  const int D = kinematics.q_size(), T = kinematics.tangent_size(), S = kinematics.sphere_count();
  const int m = static_cast<int>(fingers.size());
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> unit(0, 1);
  KinematicsCase c;
  c.q.resize(static_cast<std::size_t>(B) * D);
  for (int b = 0; b < B; ++b) {
    for (int i = 0; i < 7; ++i) c.q[b * D + i] = (i < 3 ? 0.05 : 1.0) * normal(rng);
    for (int j = 0; j < kinematics.dof_count(); ++j) {
      const HandDof& dof = kinematics.model().dofs[j];
      c.q[b * D + 7 + j] = dof.lower + unit(rng) * (dof.upper - dof.lower);
    }
  }
  for (auto* v : {&c.d_spheres, &c.d_contacts, &c.delta}) {
    v->resize(static_cast<std::size_t>(B) * (v == &c.d_spheres ? 3 * S : v == &c.d_contacts ? 3 * m : T));
    for (double& x : *v) x = (v == &c.delta ? 0.3 : 1.0) * normal(rng);
  }
  kinematics.forward(c.q.data(), B, fingers, c.state);
  c.grad.resize(static_cast<std::size_t>(B) * T);
  c.retracted.resize(static_cast<std::size_t>(B) * D);
  kinematics.backward(c.state, c.d_spheres.data(), c.d_contacts.data(), c.grad.data());
  kinematics.retract(c.q.data(), c.delta.data(), B, c.retracted.data());
  return c;
}

}  // namespace dexwrench::testing
