#include "dexwrench/gws.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "dexwrench/error.h"
#include "dexwrench/io.h"
#include "dexwrench/random.h"
#include "dexwrench/task.h"
#include "test_util.h"

namespace dexwrench {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

TEST(Directions, UnitUniformAndSeeded) {
  const Directions a = sample_directions(20000, 3), b = sample_directions(20000, 3),
                   c = sample_directions(20000, 4);
  EXPECT_EQ(a.values, b.values);
  EXPECT_NE(a.values, c.values);
  double mean[6] = {0}, second[6] = {0};
  for (std::int64_t k = 0; k < a.count; ++k) {
    double len2 = 0;
    for (int j = 0; j < 6; ++j) {
      const double x = a.values[j * a.count + k];
      len2 += x * x;
      mean[j] += x / a.count;
      second[j] += x * x / a.count;
    }
    ASSERT_NEAR(len2, 1.0, 1e-6);
  }
  // Uniform on S^5: zero mean, E[x_j^2] = 1/6.
  for (int j = 0; j < 6; ++j) {
    EXPECT_NEAR(mean[j], 0.0, 0.02);
    EXPECT_NEAR(second[j], 1.0 / 6.0, 0.01);
  }
  EXPECT_THAT([] { sample_directions(0, 0); }, ThrowsMessage<Error>(HasSubstr("samples")));
}

TEST(Normalization, CentresAndScalesAndItsGradientMatchesFiniteDifferences) {
  const std::vector<double> p = {0.1, 0.0, 0.0, -0.1, 0.02, 0.0, 0.0, 0.1, 0.03, 0.01, -0.05, 0.08};
  const int m = 4;
  const Normalization f = normalization_of(p.data(), m, true);
  std::vector<double> out(3 * m);
  apply_normalization(f, p.data(), m, out.data());
  double mean_dist = 0, centroid[3] = {0, 0, 0};
  for (int i = 0; i < m; ++i) {
    mean_dist += std::sqrt(out[3 * i] * out[3 * i] + out[3 * i + 1] * out[3 * i + 1] + out[3 * i + 2] * out[3 * i + 2]) / m;
    for (int c = 0; c < 3; ++c) centroid[c] += out[3 * i + c] / m;
  }
  EXPECT_NEAR(mean_dist, 1.0, 1e-12);
  for (double c : centroid) EXPECT_NEAR(c, 0.0, 1e-12);

  Rng rng(5);
  std::vector<double> g(3 * m);
  for (double& x : g) x = rng.normal();
  const auto energy = [&](const std::vector<double>& x, std::vector<double>* grad) {
    const Normalization fr = normalization_of(x.data(), m, true);
    std::vector<double> y(3 * m);
    apply_normalization(fr, x.data(), m, y.data());
    double e = 0;
    for (int i = 0; i < 3 * m; ++i) e += g[i] * y[i];
    if (grad) {
      grad->resize(3 * m);
      normalization_vjp(x.data(), m, true, g.data(), grad->data());
    }
    return e;
  };
  EXPECT_LT(testing::check_gradient(energy, p, 1e-7).max_rel_error, 1e-6);

  // Coincident contacts: centred, not scaled.
  const std::vector<double> same(6, 0.2);
  const Normalization single = normalization_of(same.data(), 2, true);
  EXPECT_DOUBLE_EQ(single.scale, 1.0);
  EXPECT_DOUBLE_EQ(single.center[1], 0.2);
}

TEST(Contacts, RejectsBadNormalsAndPoints) {
  const std::vector<double> p = {0, 0, 0, 1, 0, 0};
  const std::vector<double> zero_normal = {0, 0, 0, 1, 0, 0}, nan_normal = {1, 0, 0, NAN, 0, 0};
  const std::vector<double> inf_point = {INFINITY, 0, 0}, one_normal = {1, 0, 0};
  EXPECT_THAT([&] { check_contacts(p.data(), zero_normal.data(), 2); },
              ThrowsMessage<Error>(HasSubstr("contact 0: expected a unit normal, got length 0")));
  EXPECT_THAT([&] { check_contacts(p.data(), nan_normal.data(), 2); },
              ThrowsMessage<Error>(HasSubstr("contact 1: normal is not finite")));
  EXPECT_THAT([&] { check_contacts(inf_point.data(), one_normal.data(), 1); },
              ThrowsMessage<Error>(HasSubstr("contact 0: point is not finite")));
}

TEST(TaskWrenchSpace, SupportIsTheNearestCapPoint) {
  const TaskWrenchSpace tws = make_tws({0, 0, 0, 0, 0, 2}, 15);
  EXPECT_NEAR(tws.w[5], 1.0, 1e-15);
  // Inside the cap: u itself (normalized).
  const double inside[6] = {0.1, 0, 0, 0, 0, 1};
  double s[6];
  tws_support(tws, inside, s);
  EXPECT_NEAR(s[0], 0.1 / std::sqrt(1.01), 1e-12);
  // Outside: on the rim, at angle gamma from w_t, and it maximizes u over many cap samples.
  const double outside[6] = {1, 0.5, 0, 0, 0, 0.2};
  tws_support(tws, outside, s);
  EXPECT_NEAR(s[5], std::cos(15 * M_PI / 180), 1e-12);
  double best = -1, ours = 0;
  for (int j = 0; j < 6; ++j) ours += outside[j] * s[j];
  const std::vector<double> cap = sample_cap(tws, 5000, 1);
  for (int c = 0; c < 5000; ++c) {
    double v = 0, len = 0;
    for (int j = 0; j < 6; ++j) {
      v += outside[j] * cap[6 * c + j];
      len += cap[6 * c + j] * cap[6 * c + j];
    }
    ASSERT_NEAR(len, 1.0, 1e-9);
    double cos_to_w = cap[6 * c + 5];
    ASSERT_GE(cos_to_w, std::cos(15 * M_PI / 180) - 1e-12);
    best = std::max(best, v);
  }
  EXPECT_GE(ours, best - 1e-12);
  EXPECT_THAT([] { make_tws({0, 0, 0, 0, 0, 0}, 10); }, ThrowsMessage<Error>(HasSubstr("non-zero")));
  EXPECT_THAT([] { make_tws({1, 0, 0}, 10); }, ThrowsMessage<Error>(HasSubstr("6 numbers")));
  EXPECT_THAT([] { make_tws({1, 0, 0, 0, 0, 0}, 200); }, ThrowsMessage<Error>(HasSubstr("gamma_deg")));
}

TEST(Npy, WritesAHeaderNumpyReads) {
  const std::string dir = testing::make_temp_dir("dw-npy");
  write_npy(dir + "/a.npy", std::vector<float>{1, 2, 3, 4, 5, 6}, {2, 3});
  const std::string bytes = testing::read_text(dir + "/a.npy");
  EXPECT_EQ(bytes.substr(0, 6), "\x93NUMPY");
  EXPECT_NE(bytes.find("'shape': (2,3)"), std::string::npos);
  EXPECT_EQ(bytes.size() % 64, 24u);
}

}  // namespace
}  // namespace dexwrench
