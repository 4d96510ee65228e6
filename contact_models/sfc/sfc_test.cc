#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "contact_model_checks.h"
#include "dexwrench/error.h"
#include "pcf.h"
#include "sfc.h"

namespace dexwrench {
namespace {

using ::testing::HasSubstr;
using namespace dexwrench::testing;

constexpr double kDeg = M_PI / 180.0;

TEST(Sfc, GradientMatchesFiniteDifferencesExact) {
  expect_vjp_matches_finite_differences(SfcModel(0.0), {0.5, 0.2}, 5, 21, 1e-5);
}

TEST(Sfc, GradientMatchesFiniteDifferencesRelaxed) {
  for (double delta : {15.0, 30.0})
    expect_vjp_matches_finite_differences(SfcModel(delta * kDeg), {0.3, 0.1}, 4, 22, 1e-5);
}

TEST(Sfc, ExactSupportIsMaximalAndRelaxedStaysInside) {
  expect_support_is_maximal(SfcModel(0.0), {0.5, 0.2}, 5, 23, true);
  expect_support_is_maximal(SfcModel(15 * kDeg), {0.5, 0.2}, 5, 23, false);
}

TEST(Sfc, MinkowskiSumAndLinearMapProperties) {
  expect_minkowski_additivity(SfcModel(15 * kDeg), {0.5, 0.2}, 5, 24);
  expect_linear_map_property(SfcModel(15 * kDeg), {1.0, 0.3}, 4, 25);
}

// One contact: s_W(u) against brute-force maximization over dense samples of the 4D
// cone {0 <= f1 <= 1, (f2^2 + f3^2)/mu1^2 + f4^2/mu2^2 <= f1^2}.
TEST(Sfc, ExactSupportMatchesBruteForceOverTheCone) {
  const double mu1 = 0.5, mu2 = 0.3;
  const SfcModel model(0.0);
  std::vector<double> p, n;
  sphere_contacts(1, 26, p, n, 1.0);
  const Vec3<double> N = load3(n.data()), P = load3(p.data());
  const Vec3<double> helper = std::abs(N.x) < 0.9 ? Vec3<double>{1, 0, 0} : Vec3<double>{0, 1, 0};
  Vec3<double> d = cross(helper, N);
  d = (1.0 / norm(d)) * d;
  const Vec3<double> e = cross(N, d);
  const std::int64_t K = 100;
  const std::vector<double> u = directions_double(K, 27);
  const std::vector<double> w = support_double(model, {mu1, mu2}, p, n, u, K);
  for (std::int64_t k = 0; k < K; ++k) {
    const Vec3<double> uf{u[k], u[K + k], u[2 * K + k]}, ut{u[3 * K + k], u[4 * K + k], u[5 * K + k]};
    const double y[4] = {dot(N, uf) + dot(cross(P, N), ut), dot(d, uf) + dot(cross(P, d), ut),
                         dot(e, uf) + dot(cross(P, e), ut), dot(N, ut)};
    // The top face is an ellipsoid surface: sample it by spherical angles, plus the apex.
    double best = 0;
    for (int ai = 0; ai <= 180; ++ai)
      for (int bi = 0; bi < 360; ++bi) {
        const double a = M_PI * ai / 180, b = 2 * M_PI * bi / 360;
        const double f[4] = {1, mu1 * std::sin(a) * std::cos(b), mu1 * std::sin(a) * std::sin(b),
                             mu2 * std::cos(a)};
        best = std::max(best, y[0] * f[0] + y[1] * f[1] + y[2] * f[2] + y[3] * f[3]);
      }
    double ours = 0;
    for (int j = 0; j < 6; ++j) ours += u[j * K + k] * w[j * K + k];
    EXPECT_NEAR(ours, best, 2e-4 * (1 + std::abs(best)));
    EXPECT_GE(ours, best - 1e-12);
  }
}

// Without torsion along the normal the soft contact is the point contact.
TEST(Sfc, ReducesToPcfWithoutNormalTorque) {
  std::vector<double> p, n;
  sphere_contacts(3, 28, p, n, 1.0);
  const std::int64_t K = 400;
  std::vector<double> u = directions_double(K, 29);
  // Only force directions: u_tau = 0, so y4 = 0 for every contact.
  for (std::int64_t k = 0; k < K; ++k)
    for (int j = 3; j < 6; ++j) u[j * K + k] = 0;
  const auto a = support_double(SfcModel(15 * kDeg), {0.4, 0.2}, p, n, u, K);
  const auto b = support_double(PcfModel(15 * kDeg), {0.4}, p, n, u, K);
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_NEAR(a[i], b[i], 1e-12);
}

TEST(Sfc, CudaMatchesCpu) { expect_cuda_matches_cpu(SfcModel(15 * kDeg), {0.5, 0.2}); }

TEST(Sfc, RejectsMissingTorsionalFriction) {
  const SfcModel model(0.0);
  EXPECT_THAT([&] { model.check({0.5, 0.0}); }, ::testing::ThrowsMessage<Error>(HasSubstr("mu2")));
  EXPECT_THAT([&] { model.check({0.0, 0.1}); }, ::testing::ThrowsMessage<Error>(HasSubstr("mu:")));
}

}  // namespace
}  // namespace dexwrench
