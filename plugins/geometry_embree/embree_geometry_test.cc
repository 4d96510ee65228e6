#include "embree_geometry.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dexwrench/error.h"
#include "dexwrench/random.h"
#include "dexwrench/registry.h"
#include "procedural_objects.h"
#include "test_meshes.h"
#include "test_util.h"

namespace dexwrench::plugins {
void register_geometry_embree(Registry& registry);
}

namespace dexwrench::geometry {
namespace {

using ::testing::HasSubstr;
using Eigen::Vector3d;
using objects::make_box;
using objects::make_sphere;
using objects::make_torus;
using testing::max_difference;
using testing::query;
using testing::query_points;
using testing::seconds_per_point;
using testing::test_meshes;
constexpr double kPi = 3.14159265358979323846;

// ---- an independent reference: brute force over all triangles --------------------

Vector3d corner(const TriangleMesh& mesh, std::int64_t t, int k) {
  return Vector3d::Map(&mesh.vertices[3 * mesh.triangles[3 * t + k]]);
}

// Closest point on a segment, and on a triangle by projection onto its plane (else
// the nearest of its edges): a different method from the plugin's Voronoi regions.
Vector3d closest_on_segment(const Vector3d& x, const Vector3d& a, const Vector3d& b) {
  const double t = std::clamp((x - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
  return a + t * (b - a);
}

Vector3d closest_on_triangle_ref(const Vector3d& x, const Vector3d& a, const Vector3d& b,
                                 const Vector3d& c) {
  const Vector3d n = (b - a).cross(c - a);
  const Vector3d q = x - n * ((x - a).dot(n) / n.squaredNorm());
  if ((b - a).cross(q - a).dot(n) >= 0 && (c - b).cross(q - b).dot(n) >= 0 &&
      (a - c).cross(q - c).dot(n) >= 0) {
    return q;
  }
  Vector3d best = closest_on_segment(x, a, b);
  for (const Vector3d& p : {closest_on_segment(x, b, c), closest_on_segment(x, c, a)}) {
    if ((x - p).squaredNorm() < (x - best).squaredNorm()) best = p;
  }
  return best;
}

// Generalized winding number: 1 inside a closed outward mesh, 0 outside.
double winding(const TriangleMesh& mesh, const Vector3d& x) {
  double total = 0;
  for (std::int64_t t = 0; t < mesh.triangle_count(); ++t) {
    const Vector3d a = corner(mesh, t, 0) - x, b = corner(mesh, t, 1) - x, c = corner(mesh, t, 2) - x;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    total += 2 * std::atan2(a.dot(b.cross(c)),
                            la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb);
  }
  return total / (4 * kPi);
}

struct Reference {
  Vector3d p;
  double distance;  // signed, > 0 outside
};

Reference brute_force(const TriangleMesh& mesh, const Vector3d& x) {
  Reference best{Vector3d::Zero(), std::numeric_limits<double>::infinity()};
  for (std::int64_t t = 0; t < mesh.triangle_count(); ++t) {
    const Vector3d p =
        closest_on_triangle_ref(x, corner(mesh, t, 0), corner(mesh, t, 1), corner(mesh, t, 2));
    if ((x - p).norm() < best.distance) best = {p, (x - p).norm()};
  }
  if (std::abs(winding(mesh, x)) > 0.5) best.distance = -best.distance;
  return best;
}

// ---- the plugin ----------------------------------------------------------------------

std::unique_ptr<ObjectGeometry> build(const TriangleMesh& mesh, EmbreeOptions options = {}) {
  return EmbreeGeometryBuilder(options).build(mesh);
}

Vector3d vec(const double* v) { return Vector3d::Map(v); }
Eigen::Matrix3d mat(const double* m) { return Eigen::Matrix<double, 3, 3, Eigen::RowMajor>::Map(m); }

// ---- closest point, normal and signed distance --------------------------------------

TEST(EmbreeGeometry, MatchesBruteForceOnBoxesEllipsoidsToriAndHulls) {
  for (const TriangleMesh& mesh : test_meshes()) {
    SCOPED_TRACE(mesh.name);
    const auto object = build(mesh);
    const std::vector<double> x = query_points(mesh, 150, 150, 0.004, 3);
    const auto hits = query(*object, x, false);
    int same_point = 0, inside = 0;
    for (std::size_t i = 0; i < hits.size(); ++i) {
      const Vector3d xi = vec(&x[3 * i]);
      const Reference ref = brute_force(mesh, xi);
      const SurfacePoint& hit = hits[i];
      // Distance and side.
      EXPECT_NEAR(hit.distance, ref.distance, 1e-12) << i;
      if (std::abs(ref.distance) > 1e-9) {
        EXPECT_EQ(hit.distance > 0, ref.distance > 0) << i;
      }
      inside += ref.distance < 0;
      // p is a closest point: on the surface, at the distance.
      EXPECT_NEAR((xi - vec(hit.closest)).norm(), std::abs(ref.distance), 1e-12) << i;
      EXPECT_NEAR(brute_force(mesh, vec(hit.closest)).distance, 0.0, 1e-12) << i;
      same_point += (vec(hit.closest) - ref.p).norm() < 1e-9;
      // n is the inward unit normal -sign(d) (x - p) / |x - p|.
      EXPECT_NEAR(vec(hit.normal).norm(), 1.0, 1e-12) << i;
      if (std::abs(ref.distance) > 1e-6) {
        const Vector3d expected = -(xi - vec(hit.closest)) / hit.distance;
        EXPECT_LT((vec(hit.normal) - expected).norm(), 1e-9) << i;
      }
    }
    // Ties (points equally far from two places) are rare; both sides are sampled.
    EXPECT_GE(same_point, 0.97 * hits.size());
    EXPECT_GT(inside, 10);
  }
}

TEST(EmbreeGeometry, SignIsRightInTheHoleAndTheTubeOfATorus) {
  const TriangleMesh torus = make_torus(0.04, 0.01, 32, 16);
  const auto object = build(torus);
  // The centre of the hole is outside; the tube's core circle is inside.
  testing::expect_sign_in_torus_hole_and_tube(*object);
  // And everywhere on a grid through the torus, the side agrees with the winding number.
  std::vector<double> grid;
  for (int i = 0; i < 15; ++i)
    for (int j = 0; j < 15; ++j)
      for (int k = 0; k < 5; ++k) grid.insert(grid.end(), {-0.06 + 0.12 * i / 14, -0.06 + 0.12 * j / 14, -0.015 + 0.03 * k / 4});
  const auto grid_hits = query(*object, grid, false);
  for (std::size_t i = 0; i < grid_hits.size(); ++i) {
    const bool inside = std::abs(winding(torus, vec(&grid[3 * i]))) > 0.5;
    EXPECT_EQ(grid_hits[i].distance < 0, inside) << i;
  }
}

TEST(EmbreeGeometry, NormalOnTheSurfaceIsMinusThePseudoNormal) {
  const auto object = build(make_box(0.2, 0.2, 0.2));
  // A corner (vertex), the middle of an edge, and a face point, each exactly on the surface.
  const std::vector<double> x = {0.1, 0.1, 0.1, 0.1, 0.1, 0.0, 0.1, 0.03, -0.02};
  const auto hits = query(*object, x, false);
  const double s3 = 1 / std::sqrt(3.0), s2 = 1 / std::sqrt(2.0);
  EXPECT_LT((vec(hits[0].normal) - Vector3d(-s3, -s3, -s3)).norm(), 1e-12);
  EXPECT_LT((vec(hits[1].normal) - Vector3d(-s2, -s2, 0)).norm(), 1e-12);
  EXPECT_LT((vec(hits[2].normal) - Vector3d(-1, 0, 0)).norm(), 1e-12);
  for (const SurfacePoint& hit : hits) EXPECT_NEAR(hit.distance, 0.0, 1e-15);
}

TEST(EmbreeGeometry, NormalTurnsContinuouslyAroundAConvexEdge) {
  const auto object = build(make_box(0.2, 0.2, 0.2));
  // Sweep a point on a quarter-and-more circle around the edge x = y = 0.1: through
  // the face region of +x, the edge region, and the face region of +y.
  std::vector<double> x;
  const int steps = 400;
  for (int i = 0; i <= steps; ++i) {
    const double a = -0.3 + (kPi / 2 + 0.6) * i / steps;
    x.insert(x.end(), {0.1 + 0.01 * std::cos(a), 0.1 + 0.01 * std::sin(a), 0.02});
  }
  const auto hits = query(*object, x, false);
  for (int i = 1; i <= steps; ++i) {
    EXPECT_LT((vec(hits[i].normal) - vec(hits[i - 1].normal)).norm(), 0.02) << i;
  }
  EXPECT_LT((vec(hits[0].normal) - Vector3d(-1, 0, 0)).norm(), 1e-12);
  EXPECT_LT((vec(hits[steps].normal) - Vector3d(0, -1, 0)).norm(), 1e-12);
}

TEST(EmbreeGeometry, InwardWoundMeshGivesTheSameAnswers) {
  const TriangleMesh torus = make_torus(0.04, 0.012, 24, 10);
  TriangleMesh flipped = torus;
  for (std::int64_t t = 0; t < flipped.triangle_count(); ++t) {
    std::swap(flipped.triangles[3 * t + 1], flipped.triangles[3 * t + 2]);
  }
  const std::vector<double> x = query_points(torus, 100, 100, 0.005, 11);
  const auto a = query(*build(torus), x, true);
  const auto b = query(*build(flipped), x, true);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(a[i].distance, b[i].distance, 1e-12);
    EXPECT_LT((vec(a[i].normal) - vec(b[i].normal)).norm(), 1e-9);
  }
}

// ---- Jacobians -----------------------------------------------------------------------

TEST(EmbreeGeometry, JacobiansMatchFiniteDifferencesAwayFromRegionBoundaries) {
  int faces = 0, edges = 0, vertices = 0;
  for (const TriangleMesh& mesh : test_meshes()) {
    SCOPED_TRACE(mesh.name);
    const auto object = build(mesh);
    // Points 2 to 20 mm from the surface on both sides, plus far ones (vertex regions).
    std::vector<double> x = query_points(mesh, 40, 0, 0.0, 5);
    Rng rng(9);
    const SurfaceSamples samples = sample_surface(mesh, 120, 13);
    for (int i = 0; i < 120; ++i) {
      const double s = (0.002 + 0.018 * rng.uniform()) * (i % 3 == 0 ? -1 : 1);
      for (int k = 0; k < 3; ++k) x.push_back(samples.points[3 * i + k] - s * samples.normals[3 * i + k]);
    }
    const auto hits = query(*object, x, true);
    for (std::size_t i = 0; i < hits.size(); ++i) {
      const SurfacePoint& hit = hits[i];
      if (std::abs(hit.distance) < 0.0015) continue;  // deep in a thin solid, say
      // Skip points whose Jacobians change within 1e-6 m: a region boundary is near.
      const double h = 1e-7, probe = 1e-6;
      const double scale = 1 + max_difference(hit.dnormal_dx, std::vector<double>(9, 0).data(), 9);
      bool stable = true;
      for (int j = 0; j < 3 && stable; ++j) {
        for (double sign : {-1.0, 1.0}) {
          std::vector<double> y(&x[3 * i], &x[3 * i] + 3);
          y[j] += sign * probe;
          SurfacePoint near;
          object->query(y.data(), 1, &near, true);
          stable = stable && max_difference(near.dclosest_dx, hit.dclosest_dx, 9) < 1e-3 &&
                   max_difference(near.dnormal_dx, hit.dnormal_dx, 9) < 1e-2 * scale;
        }
      }
      if (!stable) continue;
      // Central differences of p and n, column j = d/dx_j.
      double dp[9], dn[9];
      for (int j = 0; j < 3; ++j) {
        std::vector<double> plus(&x[3 * i], &x[3 * i] + 3), minus = plus;
        plus[j] += h;
        minus[j] -= h;
        SurfacePoint a, b;
        object->query(plus.data(), 1, &a, false);
        object->query(minus.data(), 1, &b, false);
        for (int r = 0; r < 3; ++r) {
          dp[3 * r + j] = (a.closest[r] - b.closest[r]) / (2 * h);
          dn[3 * r + j] = (a.normal[r] - b.normal[r]) / (2 * h);
        }
      }
      EXPECT_LT(max_difference(dp, hit.dclosest_dx, 9), 1e-6) << i;
      EXPECT_LT(max_difference(dn, hit.dnormal_dx, 9), 1e-6 * scale) << i;
      // The feature from the rank of dp/dx: trace 2 face, 1 edge, 0 vertex.
      const double trace = mat(hit.dclosest_dx).trace();
      faces += std::abs(trace - 2) < 1e-9;
      edges += std::abs(trace - 1) < 1e-9;
      vertices += std::abs(trace) < 1e-9;
    }
  }
  EXPECT_GT(faces, 200);
  EXPECT_GT(edges, 50);
  EXPECT_GT(vertices, 30);
}

TEST(EmbreeGeometry, SignedDistanceGradientIsMinusTheNormalAndMatchesFiniteDifferences) {
  const TriangleMesh torus = make_torus(0.04, 0.012, 24, 10);
  const auto object = build(torus);
  const std::vector<double> x = query_points(torus, 60, 60, 0.01, 21);
  const std::vector<double> d = testing::expect_signed_distance_is_the_query_distance(*object, x);
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (std::abs(d[i]) < 1e-4) continue;
    EXPECT_LT(testing::signed_distance_gradient_error(*object, &x[3 * i], 1e-7), 1e-6) << i;
  }
}

TEST(EmbreeGeometry, FiniteDifferenceVariantAgreesWithAnalyticOnSmoothRegions) {
  const TriangleMesh box = make_box(0.2, 0.16, 0.12);
  const auto analytic = build(box);
  EmbreeOptions fd_options;
  fd_options.finite_difference = true;
  fd_options.fd_step = 0.01;
  const auto fd = build(box, fd_options);
  // Above face centres (flat: both give I - n n^T and 0), out from a corner (p fixed,
  // n turning: 1 cm steps at 20 cm agree to O(h^2 / r^2)), out from an edge.
  const std::vector<double> x = {0.13, 0.01, -0.01, 0.0, -0.11, 0.02, 0.01, 0.0, 0.09,
                                 0.22, 0.2, 0.18,   0.25, 0.2, 0.0};
  const auto a = query(*analytic, x, true);
  const auto b = query(*fd, x, true);
  for (std::size_t i = 0; i < a.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(a[i].distance, b[i].distance);
    EXPECT_EQ(vec(a[i].normal), vec(b[i].normal));
    EXPECT_LT(max_difference(a[i].dclosest_dx, b[i].dclosest_dx, 9), 1e-9);
    const double scale = 1 / std::abs(a[i].distance);  // |dn/dx| <= 1 / r
    EXPECT_LT(max_difference(a[i].dnormal_dx, b[i].dnormal_dx, 9), 0.01 * scale);
  }
  EXPECT_NEAR(mat(a[3].dnormal_dx).norm(), std::sqrt(2.0) / std::abs(a[3].distance), 1e-9);
}

TEST(EmbreeGeometry, WithoutDerivativesTheJacobiansAreZero) {
  const auto object = build(make_sphere(0.05, 2));
  const auto hits = query(*object, {0.1, 0.02, 0.0}, false);
  for (int k = 0; k < 9; ++k) {
    EXPECT_EQ(hits[0].dclosest_dx[k], 0.0);
    EXPECT_EQ(hits[0].dnormal_dx[k], 0.0);
  }
}

// ---- batches, threads, grid ---------------------------------------------------------

TEST(EmbreeGeometry, LargeThreadedBatchMatchesOnePointAtATime) {
  const TriangleMesh sphere = make_sphere(0.05, 3);
  const auto object = build(sphere);
  testing::expect_batch_matches_one_point_at_a_time(*object, query_points(sphere, 600, 600, 0.01, 17));
  // A point that is not finite gives NaN, not a crash.
  SurfacePoint bad;
  const double nan_point[3] = {std::nan(""), 0, 0};
  object->query(nan_point, 1, &bad, true);
  EXPECT_TRUE(std::isnan(bad.distance));
}

// Beyond the horizon (and the grid) a box bound spares the exact query; nearer, nothing changes.
TEST(EmbreeSdfGrid, HorizonBoundsOnlyFarPoints) {
  const TriangleMesh box = make_box(0.06, 0.04, 0.08);
  for (int resolution : {0, 32}) {
    const auto object =
        EmbreeGeometryBuilder(testing::sdf_grid_options<EmbreeOptions>(resolution, 0.015)).build(box);
    const std::vector<double> x = testing::query_points(box, 600, 100, 0.01, 43);
    EXPECT_GT(testing::expect_horizon_bounds(*object, x, 0.02), 20) << resolution;
  }
}

TEST(EmbreeSdfGrid, InterpolatesTheExactDistanceAndItsGradientIsExact) {
  const TriangleMesh sphere = make_sphere(0.05, 3);
  const auto grid = build(sphere, testing::sdf_grid_options<EmbreeOptions>(48, 0.02));
  const auto exact = build(sphere);
  const double h = (0.1 + 0.04) / 48;  // bounds of a unit icosphere are +-r on every axis

  // Inside the padded bounds: within sqrt(3) h of the exact value (1-Lipschitz), and
  // much closer on average (the distance of a sphere is smooth).
  const std::vector<double> x = query_points(sphere, 200, 200, 0.01, 23);
  const std::int64_t N = static_cast<std::int64_t>(x.size() / 3);
  std::vector<double> dg(N), gg(3 * N), de(N);
  grid->signed_distance(x.data(), N, dg.data(), gg.data());
  exact->signed_distance(x.data(), N, de.data(), nullptr);
  double total_error = 0;
  int in_grid = 0;
  for (std::int64_t i = 0; i < N; ++i) {
    const bool inside_grid = vec(&x[3 * i]).cwiseAbs().maxCoeff() < 0.07 - 1e-9;
    if (!inside_grid) {
      EXPECT_EQ(dg[i], de[i]) << i;  // beyond the grid: exact
      continue;
    }
    ++in_grid;
    EXPECT_LT(std::abs(dg[i] - de[i]), std::sqrt(3.0) * h) << i;
    EXPECT_EQ(dg[i] > 0, de[i] > 0) << i;
    total_error += std::abs(dg[i] - de[i]);
  }
  EXPECT_GT(in_grid, 250);
  EXPECT_LT(total_error / in_grid, 0.05 * h);

  // The gradient is the exact gradient of the interpolant.
  for (std::int64_t i = 0; i < N; i += 5) {
    EXPECT_LT(testing::signed_distance_gradient_error(*grid, &x[3 * i], 1e-8), 1e-5) << i;
  }
}

// ---- errors and the registry ---------------------------------------------------------

TEST(EmbreeGeometry, RejectsEmptyOpenAndFlatMeshesNamingThem) {
  EmbreeGeometryBuilder builder{EmbreeOptions{}};
  try {
    builder.build(testing::empty_mesh());
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("geometry.embree: mesh 'nothing'"));
    EXPECT_THAT(e.what(), HasSubstr("no triangles"));
  }
  try {
    builder.build(testing::open_box());
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("mesh 'open_box': not watertight (3 open edges)"));
  }
  EXPECT_THAT([&] { builder.build(testing::flat_mesh()); },
              ::testing::ThrowsMessage<Error>(HasSubstr("encloses no volume")));
}

TEST(GeometryPlugins, EmbreeConstructsFromConfigAndRejectsBadKeys) {
  Registry registry;
  plugins::register_geometry_embree(registry);
  const auto builder =
      registry.create<GeometryBuilder>(nlohmann::json{{"type", "geometry.embree"}}, "p.json: geometry");
  ASSERT_NE(builder, nullptr);
  const auto object = builder->build(make_box(0.1, 0.1, 0.1));
  double d;
  const double x[3] = {0.2, 0, 0};
  object->signed_distance(x, 1, &d, nullptr);
  EXPECT_NEAR(d, 0.15, 1e-12);

  const auto configured = registry.create<GeometryBuilder>(
      nlohmann::json{{"type", "geometry.embree"}, {"derivatives", "finite_difference"},
                     {"fd_step", 0.02}, {"sdf_resolution", 16}},
      "p.json: geometry");
  const auto& options = dynamic_cast<const EmbreeGeometryBuilder&>(*configured).options();
  EXPECT_TRUE(options.finite_difference);
  EXPECT_EQ(options.fd_step, 0.02);
  EXPECT_EQ(options.sdf_resolution, 16);

  EXPECT_THAT(
      [&] {
        registry.create<GeometryBuilder>(
            nlohmann::json{{"type", "geometry.embree"}, {"derivatives", "central"}}, "p.json: geometry");
      },
      ::testing::ThrowsMessage<Error>(HasSubstr("derivatives")));
  EXPECT_THAT(
      [&] {
        registry.create<GeometryBuilder>(
            nlohmann::json{{"type", "geometry.embree"}, {"fd_step", -1}}, "p.json: geometry");
      },
      ::testing::ThrowsMessage<Error>(HasSubstr("fd_step")));
}

// ---- timing (run with --gtest_also_run_disabled_tests) ----------------------------------

// Times are thread CPU time (testing::seconds_per_point), not wall time: the development
// machine is shared.
TEST(EmbreeGeometry, DISABLED_Timing) {
  const std::vector<testing::TimingCase> cases = {{"box 768", testing::timing_box()},
                                                  {"sphere 1280", make_sphere(0.05, 3)},
                                                  {"torus 1024", make_torus(0.04, 0.012, 32, 16)},
                                                  {"sphere 20480", make_sphere(0.05, 5)}};
  for (const testing::TimingCase& c : cases) {
    testing::TimingBatch b = testing::timing_batch(c.mesh, 20000);
    auto t0 = std::chrono::steady_clock::now();
    const auto exact = build(c.mesh);
    const double build_exact = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EmbreeOptions fd_options;
    fd_options.finite_difference = true;
    const auto fd = build(c.mesh, fd_options);
    EmbreeOptions grid_options;
    grid_options.sdf_resolution = 64;
    t0 = std::chrono::steady_clock::now();
    const auto grid = build(c.mesh, grid_options);
    const double build_grid = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double q_plain = seconds_per_point([&](const double* p, std::int64_t n) { exact->query(p, n, b.out.data(), false); }, b.near);
    const double q_analytic = seconds_per_point([&](const double* p, std::int64_t n) { exact->query(p, n, b.out.data(), true); }, b.near);
    const double q_fd = seconds_per_point([&](const double* p, std::int64_t n) { fd->query(p, n, b.out.data(), true); }, b.near);
    const double sd_exact = seconds_per_point([&](const double* p, std::int64_t n) { exact->signed_distance(p, n, b.d.data(), b.g.data()); }, b.near);
    const double sd_far = seconds_per_point([&](const double* p, std::int64_t n) { exact->signed_distance(p, n, b.d.data(), b.g.data()); }, b.far);
    const double sd_grid = seconds_per_point([&](const double* p, std::int64_t n) { grid->signed_distance(p, n, b.d.data(), b.g.data()); }, b.near);
    // Grid error near the surface (within 2 cm), in units of the grid spacing.
    std::vector<double> de(b.N);
    exact->signed_distance(b.near.data(), b.N, de.data(), nullptr);
    grid->signed_distance(b.near.data(), b.N, b.d.data(), nullptr);
    double max_error = 0, mean_error = 0;
    for (std::int64_t i = 0; i < b.N; ++i) {
      max_error = std::max(max_error, std::abs(b.d[i] - de[i]));
      mean_error += std::abs(b.d[i] - de[i]) / static_cast<double>(b.N);
    }
    const auto size = objects::bounding_box_size(c.mesh);
    const double h = (std::max({size[0], size[1], size[2]}) + 2 * grid_options.sdf_padding) / 64;
    std::printf("%-13s grid 64: h %.2f mm, error max %.3f mm, mean %.4f mm\n", c.name.c_str(), 1e3 * h,
                1e3 * max_error, 1e3 * mean_error);
    std::printf("%-13s build %.2f ms (grid 64: %.0f ms) | query %.3f us, +analytic %.3f us, "
                "+fd %.3f us | sd exact %.3f us (far %.3f us), grid %.3f us\n",
                c.name.c_str(), 1e3 * build_exact, 1e3 * build_grid, 1e6 * q_plain, 1e6 * q_analytic,
                1e6 * q_fd, 1e6 * sd_exact, 1e6 * sd_far, 1e6 * sd_grid);
  }
}

}  // namespace
}  // namespace dexwrench::geometry
