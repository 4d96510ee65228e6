// The per-pose kinematics of kinematics_loops.h in float (what the CUDA twin runs) against
// the double reference, on the CPU: forward, adjoint and retraction agree to float rounding.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "dexwrench/kinematics.h"
#include "test_hand.h"

namespace dexwrench {
namespace {

double relative(const std::vector<double>& a, const std::vector<float>& b) {
  double diff = 0, scale = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!std::isfinite(b[i])) return INFINITY;
    diff = std::max(diff, std::abs(a[i] - b[i]));
    scale = std::max(scale, std::abs(a[i]));
  }
  return scale > 0 ? diff / scale : diff;
}

TEST(KinematicsLoops, FloatTablesMatchTheDoubleReference) {
  const Kinematics kinematics(testing::make_test_hand());
  const std::vector<int> fingers = {0, 1};
  const int B = 64, D = kinematics.q_size(), T = kinematics.tangent_size(), L = kinematics.link_count();
  const int S = kinematics.sphere_count(), m = 2;
  std::mt19937 rng(3);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<double> q(B * D), d_spheres(3 * S * B), d_contacts(3 * m * B), delta(T * B);
  for (int b = 0; b < B; ++b) {
    for (int i = 0; i < 7; ++i) q[b * D + i] = (i < 3 ? 0.05 : 1.0) * normal(rng);
    for (int j = 0; j < kinematics.dof_count(); ++j) {
      const HandDof& dof = kinematics.model().dofs[j];
      q[b * D + 7 + j] = dof.lower + unit(rng) * (dof.upper - dof.lower);
    }
  }
  for (double& x : d_spheres) x = normal(rng);
  for (double& x : d_contacts) x = normal(rng);
  for (double& x : delta) x = 0.3 * normal(rng);

  KinematicsState state;
  kinematics.forward(q.data(), B, fingers, state);
  std::vector<double> grad(T * B), retracted(D * B);
  kinematics.backward(state, d_spheres.data(), d_contacts.data(), grad.data());
  kinematics.retract(q.data(), delta.data(), B, retracted.data());

  const auto joints = kin::convert_all<float>(kinematics.joint_rows());
  const auto terms = kin::convert_all<float>(kinematics.term_rows());
  const auto spheres = kin::convert_all<float>(kinematics.sphere_rows());
  const auto contacts = kin::convert_all<float>(kinematics.finger_rows(fingers));
  const std::vector<float> lower(kinematics.lower_limits().begin(), kinematics.lower_limits().end());
  const std::vector<float> upper(kinematics.upper_limits().begin(), kinematics.upper_limits().end());
  const kin::Tables<float> k{joints.data(), static_cast<int>(joints.size()), terms.data(), kinematics.dof_count(),
                             lower.data(), upper.data()};
  std::vector<float> sphere_points(3 * S * B), contact_points(3 * m * B), fgrad(T * B), fout(D * B);
  std::vector<float> poses(12 * L), acc(6 * L);
  for (int b = 0; b < B; ++b) {
    const std::vector<float> qf(q.begin() + b * D, q.begin() + (b + 1) * D);
    kin::forward_links(k, qf.data(), poses.data());
    std::fill(acc.begin(), acc.end(), 0.0f);
    for (int s = 0; s < S; ++s) {
      float* x = &sphere_points[3 * (S * b + s)];
      kin::place_point(poses.data(), spheres[s], x);
      const float g[3] = {float(d_spheres[3 * (S * b + s)]), float(d_spheres[3 * (S * b + s) + 1]),
                          float(d_spheres[3 * (S * b + s) + 2])};
      kin::add_point_adjoint(acc.data(), poses.data() + 9, spheres[s].link, x, g);
    }
    for (int c = 0; c < m; ++c) {
      float* x = &contact_points[3 * (m * b + c)];
      kin::place_point(poses.data(), contacts[c], x);
      const float g[3] = {float(d_contacts[3 * (m * b + c)]), float(d_contacts[3 * (m * b + c) + 1]),
                          float(d_contacts[3 * (m * b + c) + 2])};
      kin::add_point_adjoint(acc.data(), poses.data() + 9, contacts[c].link, x, g);
    }
    kin::backward_links(k, poses.data(), acc.data(), &fgrad[T * b]);
    const std::vector<float> df(delta.begin() + b * T, delta.begin() + (b + 1) * T);
    kin::retract_pose(k, qf.data(), df.data(), &fout[D * b]);
  }
  EXPECT_LT(relative(state.spheres, sphere_points), 1e-5);
  EXPECT_LT(relative(state.contacts, contact_points), 1e-5);
  EXPECT_LT(relative(grad, fgrad), 1e-4);
  EXPECT_LT(relative(retracted, fout), 1e-5);
  EXPECT_GT(relative(grad, std::vector<float>(fgrad.size(), 0.0f)), 0.5);  // not vacuous
}

}  // namespace
}  // namespace dexwrench
