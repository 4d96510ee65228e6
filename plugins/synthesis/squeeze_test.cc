#include "squeeze.h"

#include <gtest/gtest.h>

namespace dexwrench {
namespace {

// Net force and torque (about the centroid) of forces d_i g_i at p_i.
double net_wrench(const std::vector<double>& g, const std::vector<double>& p, const std::vector<double>& d) {
  const int k = static_cast<int>(d.size());
  double c[3] = {0, 0, 0}, f[3] = {0, 0, 0}, t[3] = {0, 0, 0};
  for (int i = 0; i < k; ++i)
    for (int u = 0; u < 3; ++u) c[u] += p[3 * i + u] / k;
  for (int i = 0; i < k; ++i) {
    const double r[3] = {p[3 * i] - c[0], p[3 * i + 1] - c[1], p[3 * i + 2] - c[2]};
    const double* gi = &g[3 * i];
    for (int u = 0; u < 3; ++u) f[u] += d[i] * gi[u];
    t[0] += d[i] * (r[1] * gi[2] - r[2] * gi[1]);
    t[1] += d[i] * (r[2] * gi[0] - r[0] * gi[2]);
    t[2] += d[i] * (r[0] * gi[1] - r[1] * gi[0]);
  }
  double sum = 0;
  for (int u = 0; u < 3; ++u) sum += f[u] * f[u] + t[u] * t[u] / 1e-4;
  return sum;
}

TEST(BalancedSqueeze, AThumbOpposingThreeFingersPressesThreeTimesAsDeep) {
  // Thumb at y = -2.5 cm pushing +y; three fingers at y = +2.5 cm pushing -y.
  const std::vector<double> g = {0, 1, 0, 0, -1, 0, 0, -1, 0, 0, -1, 0};
  const std::vector<double> p = {0, -0.025, 0, -0.02, 0.025, 0, 0, 0.025, 0, 0.02, 0.025, 0};
  const std::vector<double> d = balanced_depths(g, p, 0.005);
  ASSERT_EQ(d.size(), 4u);
  EXPECT_NEAR(d[0], 0.010, 1e-5);
  for (int i = 1; i < 4; ++i) EXPECT_NEAR(d[i], 0.010 / 3, 1e-5);
  EXPECT_LT(net_wrench(g, p, d), 1e-10);
  // Equal depths leave twice a finger's force on the object.
  EXPECT_GT(net_wrench(g, p, std::vector<double>(4, 0.005)), 1e-4 - 1e-9);
}

TEST(BalancedSqueeze, DepthsStayWithinTheirBoundsAndKeepTheirMean) {
  // Nothing balances a single push sideways: the depths go to their bounds.
  const std::vector<double> g = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  const std::vector<double> p = {0, 0, 0, 0.01, 0, 0, 0, 0.01, 0};
  const std::vector<double> d = balanced_depths(g, p, 0.004, 0.5, 2.0);
  double sum = 0;
  for (double x : d) {
    EXPECT_GE(x, 0.002 - 1e-12);
    EXPECT_LE(x, 0.008 + 1e-12);
    sum += x;
  }
  EXPECT_NEAR(sum, 0.012, 1e-9);
  EXPECT_EQ(balanced_depths({0, 1, 0}, {0, 0, 0}, 0.005), std::vector<double>{0.005});
}

}  // namespace
}  // namespace dexwrench
