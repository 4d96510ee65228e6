#include "squeeze.h"

#include <gtest/gtest.h>

#include <cmath>

#include "../../core/src/test_hand.h"
#include "exact_iteration.h"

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

// iterate_exactly gives the n-th iterate of every map: one that settles on a fixed point, one
// that ends in a cycle of two (for both parities of the steps left), one whose cycle of three it
// cannot shortcut, and a projected gradient like the squeeze's.
TEST(ExactIteration, EqualsEveryStepTaken) {
  const auto brute = [](Eigen::VectorXd x, int n, const auto& step) {
    for (int i = 0; i < n; ++i) x = step(x);
    return x;
  };
  const auto halve = [](const Eigen::VectorXd& x) -> Eigen::VectorXd { return (x * 0.5).array().floor(); };
  const auto cycle2 = [](const Eigen::VectorXd& x) -> Eigen::VectorXd {  // 5 -> 2 -> 1 -> 0 -> 1 -> 0 ...
    Eigen::VectorXd y = x;
    y[0] = x[0] > 1 ? std::floor(x[0] / 2) : 1 - x[0];
    return y;
  };
  const auto cycle3 = [](const Eigen::VectorXd& x) -> Eigen::VectorXd { return Eigen::Vector3d(x[1], x[2], x[0]); };
  const auto gradient = [](const Eigen::VectorXd& x) -> Eigen::VectorXd {
    return (x - 0.3 * (x - Eigen::Vector3d(0.1, -0.7, 2.0))).cwiseMax(0.0).cwiseMin(1.0);
  };
  for (const int n : {0, 1, 2, 3, 7, 50, 499, 500}) {
    const Eigen::VectorXd a = Eigen::Vector3d(37, 5, 1), b = Eigen::Vector3d(5, 0, 0), c = Eigen::Vector3d(1, 2, 3),
                          d = Eigen::Vector3d(0.9, 0.5, -3);
    EXPECT_EQ(iterate_exactly(a, n, halve), brute(a, n, halve)) << n;
    EXPECT_EQ(iterate_exactly(b, n, cycle2), brute(b, n, cycle2)) << n;
    EXPECT_EQ(iterate_exactly(c, n, cycle3), brute(c, n, cycle3)) << n;
    EXPECT_EQ(iterate_exactly(d, n, gradient), brute(d, n, gradient)) << n;
  }
  int steps = 0;
  iterate_exactly(Eigen::Vector3d(37, 5, 1), 500, [&](const Eigen::VectorXd& x) { return ++steps, halve(x); });
  EXPECT_LT(steps, 10) << "a fixed point ends the loop";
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


TEST(BalancedSqueeze, FrictionBalancesWhatNormalsAloneCannot) {
  // Two fingers facing each other, both normals tilted towards +y: along the normals the
  // forces always leave a net +y; friction (tan 0.3 < mu 0.5) can take it out.
  const double c = 1 / std::sqrt(1.09), t = 0.3 / std::sqrt(1.09);
  const std::vector<double> n = {c, t, 0, -c, t, 0};
  const std::vector<double> p = {-0.02, 0, 0, 0.02, 0, 0};
  const auto net = [&](const std::vector<double>& f) {
    double x = 0, y = 0;
    for (int i = 0; i < 2; ++i) x += f[3 * i], y += f[3 * i + 1];
    return std::hypot(x, y);
  };
  const std::vector<double> along = balanced_forces(n, p, 2.0, 0.0);
  EXPECT_GT(net(along), 0.5);  // 2 x 2 N x 0.287
  const std::vector<double> f = balanced_forces(n, p, 2.0, 0.5);
  EXPECT_LT(net(f), 1e-3);
  for (int i = 0; i < 2; ++i) {
    const double normal = f[3 * i] * n[3 * i] + f[3 * i + 1] * n[3 * i + 1] + f[3 * i + 2] * n[3 * i + 2];
    double tangential = 0;
    for (int u = 0; u < 3; ++u) tangential += std::pow(f[3 * i + u] - normal * n[3 * i + u], 2);
    EXPECT_NEAR(normal, 2.0, 1e-6);                     // the mean force, shared equally
    EXPECT_LE(std::sqrt(tangential), 0.5 * normal + 1e-9);  // inside the cone
  }
}

// The test hand's two fingertips pinch along the line between them.
struct Pinch {
  Kinematics kin{testing::make_test_hand()};
  std::vector<int> fingers{0, 1};
  std::vector<double> q;
  std::vector<SurfacePoint> queries{2};
  std::vector<double> contacts;  // [2][3]
  explicit Pinch(double sign) {
    q = {0, 0, 0, 1, 0, 0, 0, 0.1, 0.01, 0.4, 0.5};
    KinematicsState state;
    kin.forward(q.data(), 1, fingers, state);
    contacts = state.contacts;
    double d[3], len = 0;
    for (int u = 0; u < 3; ++u) d[u] = contacts[3 + u] - contacts[u], len += d[u] * d[u];
    len = std::sqrt(len);
    for (int i = 0; i < 2; ++i) {
      SurfacePoint& s = queries[i];
      s = SurfacePoint{};
      for (int u = 0; u < 3; ++u) {
        s.closest[u] = contacts[3 * i + u];
        // finger 0 pushes towards finger 1 and finger 1 back (sign 1), or both the same way
        s.normal[u] = (i == 0 ? 1.0 : -sign) * d[u] / len;
      }
      s.distance = kin.model().fingers[i].radius;  // touching
    }
  }
  std::vector<double> contacts_at(const std::vector<double>& qq) const {
    KinematicsState state;
    kin.forward(qq.data(), 1, fingers, state);
    return state.contacts;
  }
};

TEST(ForceSqueeze, CommandsTheBalancedForcesThroughTheServoGain) {
  const Pinch pinch(1.0);
  SqueezeSettings settings;
  settings.force = 0.02, settings.kp = 5;
  std::vector<double> pregrasp, squeeze, imbalance;
  squeeze_poses(pinch.kin, pinch.fingers, pinch.queries, pinch.q, 1, settings, pregrasp, squeeze, &imbalance);
  EXPECT_LT(imbalance[0], 1e-6);  // an antipodal pinch balances
  // Virtual work: a servo held at q by the contacts, commanded q_s, pushes with
  // kp (q_s - q) . dq = sum_i f_i . dx_i for any small joint motion dq; here f_i = 0.02 n_i.
  // dx_i comes from finite differences of the forward kinematics (not the Jacobian code).
  for (int j = 0; j < 4; ++j) {
    const double h = 1e-6;
    std::vector<double> qh = pinch.q;
    qh[7 + j] += h;
    const std::vector<double> x0 = pinch.contacts_at(pinch.q), x1 = pinch.contacts_at(qh);
    double work = 0;
    for (int i = 0; i < 2; ++i)
      for (int u = 0; u < 3; ++u) work += 0.02 * pinch.queries[i].normal[u] * (x1[3 * i + u] - x0[3 * i + u]) / h;
    EXPECT_NEAR(settings.kp * (squeeze[7 + j] - pinch.q[7 + j]), work, 1e-7) << "dof " << j;
  }
}

TEST(ForceSqueeze, ReportsGraspsThatCannotBalance) {
  const Pinch same_way(-1.0);  // both fingers push the same way: nothing cancels
  SqueezeSettings settings;
  settings.force = 0.02;
  std::vector<double> pregrasp, squeeze, imbalance;
  squeeze_poses(same_way.kin, same_way.fingers, same_way.queries, same_way.q, 1, settings, pregrasp, squeeze,
                &imbalance);
  EXPECT_GT(imbalance[0], 0.5);
  // One finger alone cannot balance anything.
  Pinch one(1.0);
  one.queries[1].distance = 1.0;  // far from the surface
  squeeze_poses(one.kin, one.fingers, one.queries, one.q, 1, settings, pregrasp, squeeze, &imbalance);
  EXPECT_EQ(imbalance[0], 1.0);
}

}  // namespace
}  // namespace dexwrench
