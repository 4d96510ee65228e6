#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <vector>

#include "dexwrench/error.h"
#include "dexwrench/gws.h"
#include "dexwrench/random.h"
#include "dexwrench/registry.h"
#include "discretized.h"
#include "exact_metrics.h"
#include "pcf.h"

namespace dexwrench {
namespace plugins {
void register_gws_baseline(Registry& registry);
}
namespace {

using ::testing::HasSubstr;

struct Contacts {
  int m = 0;
  std::vector<double> p, n;  // object frame
};

// m random points on the unit sphere, normals to its centre (a well-spread case is
// drawn until it is force closure).
Contacts sphere_contacts(int m, const Friction& f, Rng& rng) {
  PcfModel model(0);
  for (;;) {
    Contacts c;
    c.m = m;
    for (int i = 0; i < m; ++i) {
      double x[3], len = 0;
      for (double& v : x) {
        v = rng.normal();
        len += v * v;
      }
      for (double v : x) {
        c.p.push_back(v / std::sqrt(len));
        c.n.push_back(-v / std::sqrt(len));
      }
    }
    const Normalization frame = normalization_of(c.p.data(), m, true);
    std::vector<double> pn(3 * m);
    apply_normalization(frame, c.p.data(), m, pn.data());
    if (is_force_closure(model, f, pn.data(), c.n.data(), m)) return c;
  }
}

// Contact positions in the estimate's frame.
std::vector<double> in_frame(const BoundaryEstimate& b, const Contacts& c) {
  std::vector<double> pn(3 * c.m);
  apply_normalization(b.frame, c.p.data(), c.m, pn.data());
  return pn;
}

// Smallest support value h(u) = sum_i max(0, g_i(u)) over many unit u: an upper bound
// of the true inscribed radius (the true epsilon is the minimum over all u).
double inscribed_radius_bound(const ContactModel& model, const Friction& f, const double* p,
                              const double* n, int m) {
  const Directions u = sample_directions(20000, 17);
  double best = std::numeric_limits<double>::infinity();
  for (std::int64_t k = 0; k < u.count; ++k) {
    double uk[6];
    for (int j = 0; j < 6; ++j) uk[j] = u.values[j * u.count + k];
    double h = 0;
    for (int i = 0; i < m; ++i)
      h += std::max(0.0, model.face_support(f, p + 3 * i, n + 3 * i, uk, nullptr));
    best = std::min(best, h);
  }
  return best;
}

TEST(Baseline, MinkowskiSumAndTangentBasis) {
  const double n[3] = {0.6, 0.0, 0.8};
  double d[3], e[3];
  tangent_basis(n, d, e);
  // n = d x e, all unit and orthogonal.
  EXPECT_NEAR(d[1] * e[2] - d[2] * e[1], n[0], 1e-12);
  EXPECT_NEAR(d[2] * e[0] - d[0] * e[2], n[1], 1e-12);
  EXPECT_NEAR(d[0] * e[1] - d[1] * e[0], n[2], 1e-12);
  EXPECT_NEAR(d[0] * n[0] + d[1] * n[1] + d[2] * n[2], 0.0, 1e-12);
  EXPECT_EQ(discretized_point_count(4, 5), 3125);
  EXPECT_EQ(discretized_point_count(32, 20), std::numeric_limits<std::int64_t>::max());

  // Two contacts, d = 4: 25 points; point 0 is the origin, point 1 contact 0's first
  // vertex (1, mu, 0) in its basis.
  const double p[6] = {0, 0, 0, 1, 0, 0}, nn[6] = {0.6, 0, 0.8, -1, 0, 0};
  const std::vector<double> w = discretized_points(p, nn, 2, 0.5, 4);
  ASSERT_EQ(w.size(), 25u * 6);
  for (int j = 0; j < 6; ++j) EXPECT_EQ(w[j], 0.0);
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(w[6 + j], n[j] + 0.5 * d[j], 1e-12);
}

TEST(Baseline, HullVerticesLieInTheTrueGws) {
  PcfModel model(0);
  Rng rng(3);
  const Friction f{0.5};
  const Contacts c = sphere_contacts(3, f, rng);
  const BoundaryEstimate b = DiscretizedGws({4, true, 2000000}).estimate(c.p.data(), c.n.data(), 3, f);
  const std::vector<double> pn = in_frame(b, c);
  const std::size_t N = b.points.size() / 6;
  ASSERT_GT(N, 20u);
  int on_boundary = 0;
  for (std::size_t k = 0; k < N; ++k) {
    const double* v = b.points.data() + 6 * k;
    const double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3] +
                                 v[4] * v[4] + v[5] * v[5]);
    if (len == 0) continue;
    double dir[6];
    for (int j = 0; j < 6; ++j) dir[j] = v[j] / len;
    const double rho = exact_ray_length(model, f, pn.data(), c.n.data(), 3, dir);
    EXPECT_GE(rho, len * (1 - 1e-9));
    on_boundary += rho < len * (1 + 1e-6);
  }
  // Sums of rim vertices that share a supporting direction are on the true boundary.
  EXPECT_GT(on_boundary, 0);
  EXPECT_GT(b.seconds, 0);
}

TEST(Baseline, EpsilonGrowsWithEdgesAndStaysBelowTheTrueRadius) {
  // The 8-edge pyramids contain the 4-edge ones (same first vertex), so their hulls
  // are nested; both lie inside the true GWS.
  PcfModel model(0);
  Rng rng(21);
  const Friction f{0.5};
  const Contacts c = sphere_contacts(3, f, rng);
  const BoundaryEstimate b4 = DiscretizedGws({4, true, 2000000}).estimate(c.p.data(), c.n.data(), 3, f);
  const BoundaryEstimate b8 = DiscretizedGws({8, true, 2000000}).estimate(c.p.data(), c.n.data(), 3, f);
  const std::vector<double> pn = in_frame(b8, c);
  const double radius = inscribed_radius_bound(model, f, pn.data(), c.n.data(), 3);
  EXPECT_GT(b8.epsilon, 0);
  EXPECT_LE(b4.epsilon, b8.epsilon + 1e-12);
  EXPECT_LE(b8.epsilon, radius);
  EXPECT_GT(b8.points.size(), b4.points.size());
}

TEST(Baseline, NormalizesLikeOurEstimator) {
  Rng rng(2);
  const Friction f{0.5};
  Contacts c = sphere_contacts(3, f, rng);
  for (double& x : c.p) x = 0.01 * x + 0.002;  // a 1 cm object: tiny torques
  const BoundaryEstimate on = DiscretizedGws({4, true, 2000000}).estimate(c.p.data(), c.n.data(), 3, f);
  const Normalization frame = normalization_of(c.p.data(), 3, true);
  for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(on.frame.center[k], frame.center[k]);
  EXPECT_DOUBLE_EQ(on.frame.scale, frame.scale);
  const BoundaryEstimate off = DiscretizedGws({4, false, 2000000}).estimate(c.p.data(), c.n.data(), 3, f);
  EXPECT_EQ(off.frame.scale, 1.0);
  EXPECT_LT(off.epsilon, on.epsilon);  // tiny torques: a flat GWS
}

TEST(Baseline, RefusesTooManyPoints) {
  Rng rng(4);
  const Contacts c = sphere_contacts(7, {0.5}, rng);
  DiscretizedGws baseline({32, true, 2000000});
  EXPECT_THAT([&] { baseline.estimate(c.p.data(), c.n.data(), 7, {0.5}); },
              ::testing::ThrowsMessage<Error>(
                  AllOf(HasSubstr("33^7 = 42618442977 points"), HasSubstr("max_points = 2000000"))));
}

TEST(Baseline, RejectsBadFrictionAndDegenerateContacts) {
  Rng rng(5);
  const Contacts c = sphere_contacts(3, {0.5}, rng);
  DiscretizedGws baseline({4, true, 2000000});
  EXPECT_THAT([&] { baseline.estimate(c.p.data(), c.n.data(), 3, {0.0}); },
              ::testing::ThrowsMessage<Error>(HasSubstr("mu: expected a friction coefficient > 0")));
  EXPECT_THAT([&] { baseline.estimate(c.p.data(), c.n.data(), 3, {-1.0}); },
              ::testing::ThrowsMessage<Error>(HasSubstr("mu")));
  EXPECT_THAT([&] { baseline.estimate(c.p.data(), c.n.data(), 3, {0.5, 0.1}); },
              ::testing::ThrowsMessage<Error>(HasSubstr("torsional")));
  // Two contacts on a sphere: no torque about the line through them, a 5-d set.
  const double p[6] = {-1, 0, 0, 1, 0, 0}, n[6] = {1, 0, 0, -1, 0, 0};
  EXPECT_THAT([&] { baseline.estimate(p, n, 2, {0.5}); },
              ::testing::ThrowsMessage<Error>(HasSubstr("Qhull could not build the hull")));
}

TEST(Baseline, RegisteredWithDefaults) {
  Registry registry;
  plugins::register_gws_baseline(registry);
  auto method = registry.create<GwsMethod>(nlohmann::json{{"type", "gws.discretized"}}, "test");
  EXPECT_EQ(method->label(), "baseline d=4");
  const auto* options = &dynamic_cast<const DiscretizedGws&>(*method).options();
  EXPECT_TRUE(options->normalize);
  EXPECT_EQ(options->max_points, 2000000);
  auto six = registry.create<GwsMethod>(nlohmann::json{{"type", "gws.discretized"}, {"edges", 6}}, "test");
  EXPECT_EQ(six->label(), "baseline d=6");
  EXPECT_THAT([&] { registry.create<GwsMethod>(nlohmann::json{{"type", "gws.discretized"}, {"edges", 2}}, "test"); },
              ::testing::ThrowsMessage<Error>(HasSubstr("edges")));
}

// Timings for the record (run with --gtest_also_run_disabled_tests).
TEST(Baseline, DISABLED_Timings) {
  Rng rng(1);
  const Friction f{0.5};
  const Contacts c = sphere_contacts(5, f, rng);
  for (int d : {4, 6}) {
    const BoundaryEstimate b = DiscretizedGws({d, true, 2000000}).estimate(c.p.data(), c.n.data(), 5, f);
    std::printf("baseline m = 5, d = %d: %.3f s, %zu hull vertices, epsilon %.4f\n", d, b.seconds,
                b.points.size() / 6, b.epsilon);
  }
}

}  // namespace
}  // namespace dexwrench
