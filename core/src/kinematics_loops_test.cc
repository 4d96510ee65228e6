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
  const testing::KinematicsCase c = testing::make_kinematics_case(kinematics, fingers, B, 3);
  const std::vector<double>&q = c.q, &d_spheres = c.d_spheres, &d_contacts = c.d_contacts, &delta = c.delta;

  const TablesIn<float> tables = tables_in<float>(kinematics, fingers);
  const kin::Tables<float> k = tables.view();
  const auto& spheres = tables.spheres;
  const auto& contacts = tables.contacts;
  std::vector<float> sphere_points(3 * S * B), contact_points(3 * m * B), fgrad(T * B), fout(D * B);
  std::vector<float> poses(12 * L), acc(6 * L);
  for (int b = 0; b < B; ++b) {
    const std::vector<float> qf(q.begin() + b * D, q.begin() + (b + 1) * D);
    kin::forward_links(k, qf.data(), poses.data());
    std::fill(acc.begin(), acc.end(), 0.0f);
    // Each point of pose b placed, and its adjoint added into the links'.
    const auto place = [&](const std::vector<kin::PointRow<float>>& rows, const std::vector<double>& adjoint,
                           std::vector<float>& points) {
      const int n = static_cast<int>(rows.size());
      for (int i = 0; i < n; ++i) {
        const std::size_t at = 3 * static_cast<std::size_t>(n * b + i);
        kin::place_point(poses.data(), rows[i], &points[at]);
        const float g[3] = {float(adjoint[at]), float(adjoint[at + 1]), float(adjoint[at + 2])};
        kin::add_point_adjoint(acc.data(), poses.data() + 9, rows[i].link, &points[at], g);
      }
    };
    place(spheres, d_spheres, sphere_points);
    place(contacts, d_contacts, contact_points);
    kin::backward_links(k, poses.data(), acc.data(), &fgrad[T * b]);
    const std::vector<float> df(delta.begin() + b * T, delta.begin() + (b + 1) * T);
    kin::retract_pose(k, qf.data(), df.data(), &fout[D * b]);
  }
  EXPECT_LT(relative(c.state.spheres, sphere_points), 1e-5);
  EXPECT_LT(relative(c.state.contacts, contact_points), 1e-5);
  EXPECT_LT(relative(c.grad, fgrad), 1e-4);
  EXPECT_LT(relative(c.retracted, fout), 1e-5);
  EXPECT_GT(relative(c.grad, std::vector<float>(fgrad.size(), 0.0f)), 0.5);  // not vacuous
}

}  // namespace
}  // namespace dexwrench
