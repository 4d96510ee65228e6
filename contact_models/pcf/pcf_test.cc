#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "contact_model_checks.h"
#include "dexwrench/registry.h"
#include "pcf.h"

namespace dexwrench {
namespace plugins {
void register_contact_pcf(Registry& registry);
}
namespace {

using ::testing::HasSubstr;
using namespace dexwrench::testing;

constexpr double kDeg = M_PI / 180.0;

TEST(Pcf, GradientMatchesFiniteDifferencesExact) {
  expect_vjp_matches_finite_differences(PcfModel(0.0), {0.5}, 5, 1, 1e-5);
}

TEST(Pcf, GradientMatchesFiniteDifferencesRelaxed) {
  for (double delta : {15.0, 30.0})
    expect_vjp_matches_finite_differences(PcfModel(delta * kDeg), {0.3}, 4, 2, 1e-5);
}

TEST(Pcf, ExactSupportIsMaximalAndRelaxedStaysInside) {
  expect_support_is_maximal(PcfModel(0.0), {0.5}, 5, 3, true);
  expect_support_is_maximal(PcfModel(15 * kDeg), {0.5}, 5, 3, false);
}

TEST(Pcf, MinkowskiSumAndLinearMapProperties) {
  expect_minkowski_additivity(PcfModel(15 * kDeg), {0.5}, 5, 4);
  expect_linear_map_property(PcfModel(15 * kDeg), {1.0}, 4, 5);
}

// One contact: G s_F(G^T u) against brute-force maximization of y . f over dense
// samples of the cone {0 <= f1 <= 1, |f_t| <= mu f1}.
TEST(Pcf, ExactSupportMatchesBruteForceOverTheCone) {
  const double mu = 0.4;
  const PcfModel model(0.0);
  std::vector<double> p, n;
  sphere_contacts(1, 11, p, n, 1.0);
  // A tangent basis d, e with n = d x e.
  const Vec3<double> N = load3(n.data());
  const Vec3<double> helper = std::abs(N.x) < 0.9 ? Vec3<double>{1, 0, 0} : Vec3<double>{0, 1, 0};
  Vec3<double> d = cross(helper, N);
  d = (1.0 / norm(d)) * d;
  const Vec3<double> e = cross(N, d);
  const Vec3<double> P = load3(p.data());
  const Vec3<double> basis[3] = {N, d, e};
  const std::int64_t K = 200;
  const std::vector<double> u = directions_double(K, 12);
  const std::vector<double> w = support_double(model, {mu}, p, n, u, K);
  for (std::int64_t k = 0; k < K; ++k) {
    const Vec3<double> uf{u[k], u[K + k], u[2 * K + k]}, ut{u[3 * K + k], u[4 * K + k], u[5 * K + k]};
    double y[3];
    for (int c = 0; c < 3; ++c) y[c] = dot(basis[c], uf) + dot(cross(P, basis[c]), ut);
    // Dense samples: scale lambda, radius r, angle phi.
    double best = 0, best_f[3] = {0, 0, 0};
    for (int li = 1; li <= 10; ++li)
      for (int ri = 0; ri <= 10; ++ri)
        for (int ai = 0; ai < 720; ++ai) {
          const double lambda = li / 10.0, r = ri / 10.0, phi = 2 * M_PI * ai / 720;
          const double f[3] = {lambda, lambda * r * mu * std::cos(phi), lambda * r * mu * std::sin(phi)};
          const double value = y[0] * f[0] + y[1] * f[1] + y[2] * f[2];
          if (value > best) {
            best = value;
            std::copy(f, f + 3, best_f);
          }
        }
    // Ours: the same value (to the sampling resolution) and the same point.
    double ours = 0;
    for (int j = 0; j < 6; ++j) ours += u[j * K + k] * w[j * K + k];
    EXPECT_NEAR(ours, best, 1e-4 * (1 + std::abs(best)));
    EXPECT_GE(ours, best - 1e-12);
    const Vec3<double> F = best_f[0] * N + best_f[1] * d + best_f[2] * e;
    if (best > 1e-3) {
      EXPECT_NEAR(w[k], F.x, 2e-2);
      EXPECT_NEAR(w[K + k], F.y, 2e-2);
      EXPECT_NEAR(w[2 * K + k], F.z, 2e-2);
    } else {
      EXPECT_NEAR(w[k], 0.0, 1e-12);
    }
  }
}

TEST(Pcf, CudaMatchesCpu) { expect_cuda_matches_cpu(PcfModel(15 * kDeg), {0.5}); }

TEST(Pcf, RejectsBadFrictionAndDelta) {
  const PcfModel model(0.0);
  EXPECT_THAT([&] { model.check({0.0}); }, ::testing::ThrowsMessage<Error>(HasSubstr("mu")));
  EXPECT_THAT([&] { model.check({-1.0}); }, ::testing::ThrowsMessage<Error>(HasSubstr("> 0")));
  EXPECT_THAT([&] { model.check({NAN}); }, ::testing::ThrowsMessage<Error>(HasSubstr("mu")));
  Registry registry;
  plugins::register_contact_pcf(registry);
  nlohmann::json block = {{"type", "contact.pcf"}, {"delta_deg", 60}};
  EXPECT_THAT([&] { registry.create<ContactModel>(block, "p.json: contact"); },
              ::testing::ThrowsMessage<Error>(HasSubstr("p.json: contact.delta_deg: expected a number in [0, 45], got 60")));
  block = {{"type", "contact.pcf"}, {"delta", 5}};
  EXPECT_THAT([&] { registry.create<ContactModel>(block, "p.json: contact"); },
              ::testing::ThrowsMessage<Error>(HasSubstr("p.json: contact.delta: unknown key")));
}

}  // namespace
}  // namespace dexwrench
