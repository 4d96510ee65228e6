#include "bvh_geometry.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <omp.h>
#include <string>
#include <vector>

#include "dexwrench/cuda.h"
#include "dexwrench/device.h"
#include "dexwrench/error.h"
#include "dexwrench/mesh_surface.h"
#include "dexwrench/random.h"
#include "dexwrench/registry.h"
#include "procedural_objects.h"
#include "test_meshes.h"
#include "test_util.h"

// The CPU-only plugins to compare with, where this build has them.
#if __has_include("embree_geometry.h")
#include "embree_geometry.h"
#define DW_BVH_TEST_EMBREE 1
#endif
#if __has_include("fcl_penetration.h")
#include "fcl_penetration.h"
#define DW_BVH_TEST_FCL 1
#endif
#if defined(DEXWRENCH_WITH_CUDA) && __has_include(<cuda_runtime.h>)
#include <cuda_runtime.h>
#define DW_BVH_TEST_CUDA_GRAPH 1
#endif

namespace dexwrench::plugins {
void register_geometry_bvh(Registry& registry);
}

namespace dexwrench::geometry {
namespace {

using ::testing::HasSubstr;
using objects::make_box;
using objects::make_sphere;
using objects::make_torus;
using testing::Depths;
using testing::depths;
using testing::max_difference;
using testing::query;
using testing::query_points;
using testing::seconds_per_point;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---- meshes and query points ---------------------------------------------------------

// The meshes of embree_geometry_test.cc (testing::test_meshes: box, ellipsoid, torus,
// random convex hulls, one thin, a flat tetrahedron) and a torus far from the origin.
std::vector<TriangleMesh> test_meshes() {
  std::vector<TriangleMesh> meshes = testing::test_meshes();
  TriangleMesh far = make_torus(0.04, 0.012, 24, 10);
  objects::translate_mesh(far, 3.0, -2.0, 5.0);
  far.name = "far_torus";
  meshes.push_back(far);
  return meshes;
}

std::unique_ptr<BvhGeometry> build(const TriangleMesh& mesh, BvhOptions options = {}) {
  return std::make_unique<BvhGeometry>(mesh, options, "test: mesh '" + mesh.name + "'");
}

double distance3(const double* a, const double* b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

// The reference: every triangle tried (MeshSurface::closest_brute_force), then the
// surface arithmetic. `tie` when another place on the surface is as close within
// 1e-9 m (then p, n and the Jacobians may legitimately differ).
struct Reference {
  SurfacePoint point;
  bool tie = false;
};

Reference brute_force(const MeshSurface& surface, const double* x) {
  Reference ref;
  TriangleClosest hit;
  const std::int64_t t = surface.closest_brute_force(x, &hit);
  surface.evaluate(x, t, hit, true, &ref.point);
  const double r = std::sqrt(hit.d2);
  for (std::int64_t u = 0; u < surface.triangle_count() && !ref.tie; ++u) {
    const TriangleClosest other = surface.closest_on(u, x);
    ref.tie = distance3(other.p, hit.p) > 1e-9 && std::sqrt(other.d2) - r < 1e-9;
  }
  return ref;
}

// ---- the tree ------------------------------------------------------------------------

TEST(BvhTree, LeavesHoldAtMostFourTrianglesEachOnceAndBoxesContainTheirContents) {
  std::vector<TriangleMesh> meshes = test_meshes();
  meshes.push_back(make_sphere(0.05, 5));  // 20480 triangles
  TriangleMesh fine_box = make_box(0.1, 0.1, 0.1);
  objects::subdivide_mesh(fine_box, 4);  // many triangles with centroids on one plane
  meshes.push_back(fine_box);
  for (const TriangleMesh& mesh : meshes) {
    SCOPED_TRACE(mesh.name);
    const MeshSurface surface(mesh, "test");
    const BvhTree tree = build_bvh(surface.corners(0), surface.triangle_count());
    const std::int64_t T = surface.triangle_count();
    ASSERT_EQ(static_cast<std::int64_t>(tree.order.size()), T);
    EXPECT_LE(tree.depth, kBvhMaxDepth);
    std::vector<int> seen_slot(T, 0), seen_triangle(T, 0);
    int leaves = 0;
    // Walk the tree, checking that every child box lies inside its parent's.
    std::vector<std::pair<std::int32_t, int>> stack = {{0, 0}};
    int deepest = 0;
    while (!stack.empty()) {
      const auto [index, depth] = stack.back();
      stack.pop_back();
      deepest = std::max(deepest, depth);
      const BvhNode& node = tree.nodes[index];
      if (node.count > 0) {
        ++leaves;
        EXPECT_LE(node.count, kBvhLeafSize);
        for (int k = 0; k < node.count; ++k) {
          const std::int64_t slot = node.first + k;
          ++seen_slot[slot];
          ++seen_triangle[tree.order[slot]];
          const double* c = surface.corners(tree.order[slot]);
          for (int v = 0; v < 3; ++v) {
            for (int a = 0; a < 3; ++a) {
              EXPECT_LE(static_cast<double>(node.lower[a]), c[3 * v + a]);
              EXPECT_GE(static_cast<double>(node.upper[a]), c[3 * v + a]);
            }
          }
        }
        continue;
      }
      EXPECT_EQ(node.count, 0);
      for (std::int32_t child : {node.first, node.first + 1}) {
        ASSERT_LT(child, static_cast<std::int32_t>(tree.nodes.size()));
        for (int a = 0; a < 3; ++a) {
          EXPECT_LE(node.lower[a], tree.nodes[child].lower[a]);
          EXPECT_GE(node.upper[a], tree.nodes[child].upper[a]);
        }
        stack.push_back({child, depth + 1});
      }
    }
    EXPECT_EQ(deepest, tree.depth);
    for (std::int64_t i = 0; i < T; ++i) {
      EXPECT_EQ(seen_slot[i], 1) << i;
      EXPECT_EQ(seen_triangle[i], 1) << i;
    }
    EXPECT_GE(leaves, (T + kBvhLeafSize - 1) / kBvhLeafSize);
  }
}

// ---- the CPU path: closest point, normal, signed distance, Jacobians --------------------

TEST(BvhGeometry, MatchesBruteForceOverAllTriangles) {
  for (const TriangleMesh& mesh : test_meshes()) {
    SCOPED_TRACE(mesh.name);
    const MeshSurface surface(mesh, "test");
    const auto object = build(mesh);
    const std::vector<double> x = query_points(mesh, 150, 150, 0.004, 3);
    const auto hits = query(*object, x, true);
    int compared = 0, inside = 0;
    for (std::size_t i = 0; i < hits.size(); ++i) {
      const Reference ref = brute_force(surface, &x[3 * i]);
      const SurfacePoint& hit = hits[i];
      EXPECT_NEAR(hit.distance, ref.point.distance, 1e-12) << i;
      inside += ref.point.distance < 0;
      if (ref.tie) continue;
      ++compared;
      EXPECT_LT(max_difference(hit.closest, ref.point.closest, 3), 1e-12) << i;
      EXPECT_LT(max_difference(hit.normal, ref.point.normal, 3), 1e-12) << i;
      EXPECT_LT(max_difference(hit.dclosest_dx, ref.point.dclosest_dx, 9), 1e-12) << i;
      const double scale = 1 + 1 / std::abs(ref.point.distance);  // |dn/dx| <= 1 / r
      EXPECT_LT(max_difference(hit.dnormal_dx, ref.point.dnormal_dx, 9), 1e-12 * scale) << i;
    }
    EXPECT_GE(compared, 0.97 * hits.size());
    EXPECT_GT(inside, 10);
  }
}

TEST(BvhGeometry, SignIsRightInTheHoleAndTheTubeOfATorus) {
  testing::expect_sign_in_torus_hole_and_tube(*build(make_torus(0.04, 0.01, 32, 16)));
}

TEST(BvhGeometry, NormalOnTheSurfaceIsMinusThePseudoNormal) {
  const auto object = build(make_box(0.2, 0.2, 0.2));
  const std::vector<double> x = {0.1, 0.1, 0.1, 0.1, 0.1, 0.0, 0.1, 0.03, -0.02};
  const auto hits = query(*object, x, false);
  const double s3 = 1 / std::sqrt(3.0), s2 = 1 / std::sqrt(2.0);
  const double expected[3][3] = {{-s3, -s3, -s3}, {-s2, -s2, 0}, {-1, 0, 0}};
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(max_difference(hits[i].normal, expected[i], 3), 1e-12) << i;
    EXPECT_NEAR(hits[i].distance, 0.0, 1e-15) << i;
  }
}

TEST(BvhGeometry, SignedDistanceIsTheQueryDistanceWithGradientMinusTheNormal) {
  const TriangleMesh torus = make_torus(0.04, 0.012, 24, 10);
  const auto object = build(torus);
  const std::vector<double> x = query_points(torus, 100, 100, 0.01, 21);
  const std::vector<double> d = testing::expect_signed_distance_is_the_query_distance(*object, x);
  // Without a gradient array: the same distances.
  std::vector<double> d2(d.size());
  object->signed_distance(x.data(), static_cast<std::int64_t>(d2.size()), d2.data(), nullptr);
  EXPECT_EQ(d, d2);
}

TEST(BvhGeometry, WithoutDerivativesTheJacobiansAreZeroAndNonFinitePointsGiveNaN) {
  for (int resolution : {0, 16}) {
    BvhOptions options;
    options.sdf_resolution = resolution;
    const auto object = build(make_sphere(0.05, 2), options);
    const std::vector<double> x = {0.1, 0.02, 0.0, kNaN, 0, 0, 0, std::numeric_limits<double>::infinity(), 0};
    for (bool derivatives : {false, true}) {
      const auto hits = query(*object, x, derivatives);
      for (int k = 0; k < 9 && !derivatives; ++k) {
        EXPECT_EQ(hits[0].dclosest_dx[k], 0.0);
        EXPECT_EQ(hits[0].dnormal_dx[k], 0.0);
      }
      for (int i = 1; i < 3; ++i) {
        const SurfacePoint& h = hits[i];
        EXPECT_TRUE(std::isnan(h.distance)) << i;
        for (int k = 0; k < 3; ++k) EXPECT_TRUE(std::isnan(h.closest[k]) && std::isnan(h.normal[k]));
        for (int k = 0; k < 9; ++k) EXPECT_TRUE(std::isnan(h.dclosest_dx[k]) && std::isnan(h.dnormal_dx[k]));
      }
    }
    double d[3], g[9];
    object->signed_distance(x.data(), 3, d, g);
    EXPECT_NEAR(d[0], std::hypot(0.1, 0.02) - 0.05, 1e-3);
    for (int i = 1; i < 3; ++i) {
      EXPECT_TRUE(std::isnan(d[i]));
      for (int k = 0; k < 3; ++k) EXPECT_TRUE(std::isnan(g[3 * i + k]));
    }
  }
}

TEST(BvhGeometry, LargeThreadedBatchMatchesOnePointAtATime) {
  const TriangleMesh sphere = make_sphere(0.05, 3);
  const auto object = build(sphere);
  testing::expect_batch_matches_one_point_at_a_time(*object, query_points(sphere, 600, 600, 0.01, 17));
}

#ifdef DW_BVH_TEST_EMBREE
TEST(BvhGeometry, AgreesWithEmbreeOnPointsNormalsDistancesAndJacobians) {
  int compared = 0, total = 0;
  for (const TriangleMesh& mesh : test_meshes()) {
    SCOPED_TRACE(mesh.name);
    const MeshSurface surface(mesh, "test");
    const auto bvh = build(mesh);
    const auto embree = EmbreeGeometryBuilder(EmbreeOptions{}).build(mesh);
    const std::vector<double> x = query_points(mesh, 200, 200, 0.005, 41);
    const auto a = query(*bvh, x, true);
    const auto b = query(*embree, x, true);
    for (std::size_t i = 0; i < a.size(); ++i) {
      ++total;
      EXPECT_NEAR(a[i].distance, b[i].distance, 1e-9) << i;
      if (brute_force(surface, &x[3 * i]).tie) continue;
      ++compared;
      EXPECT_LT(max_difference(a[i].closest, b[i].closest, 3), 1e-9) << i;
      EXPECT_LT(max_difference(a[i].normal, b[i].normal, 3), 1e-9) << i;
      EXPECT_LT(max_difference(a[i].dclosest_dx, b[i].dclosest_dx, 9), 1e-9) << i;
      const double scale = 1 + 1 / std::abs(b[i].distance);
      EXPECT_LT(max_difference(a[i].dnormal_dx, b[i].dnormal_dx, 9), 1e-9 * scale) << i;
    }
    // The exact signed distances too.
    const std::int64_t N = static_cast<std::int64_t>(a.size());
    std::vector<double> da(N), db(N), ga(3 * N), gb(3 * N);
    bvh->signed_distance(x.data(), N, da.data(), ga.data());
    embree->signed_distance(x.data(), N, db.data(), gb.data());
    for (std::int64_t i = 0; i < N; ++i) EXPECT_NEAR(da[i], db[i], 1e-9) << i;
  }
  EXPECT_GE(compared, 0.97 * total);
}

TEST(BvhSdfGrid, MatchesEmbreesGridPath) {
  for (const TriangleMesh& mesh : {make_sphere(0.05, 3), make_torus(0.04, 0.012, 24, 10)}) {
    const auto bvh = build(mesh, testing::sdf_grid_options<BvhOptions>(32, 0.015));
    const auto embree =
        EmbreeGeometryBuilder(testing::sdf_grid_options<EmbreeOptions>(32, 0.015)).build(mesh);
    const std::vector<double> x = query_points(mesh, 300, 300, 0.01, 29);
    const std::int64_t N = static_cast<std::int64_t>(x.size() / 3);
    std::vector<double> da(N), db(N), ga(3 * N), gb(3 * N);
    bvh->signed_distance(x.data(), N, da.data(), ga.data());
    embree->signed_distance(x.data(), N, db.data(), gb.data());
    for (std::int64_t i = 0; i < N; ++i) {
      EXPECT_NEAR(da[i], db[i], 1e-9) << i;
      EXPECT_LT(max_difference(&ga[3 * i], &gb[3 * i], 3), 1e-6) << i;
    }
  }
}
#endif  // DW_BVH_TEST_EMBREE

// Beyond the horizon (and the grid) a box bound spares the exact query; nearer, nothing changes.
TEST(BvhSdfGrid, HorizonBoundsOnlyFarPoints) {
  const TriangleMesh torus = make_torus(0.04, 0.012, 24, 10);
  for (int resolution : {0, 32}) {
    const auto object = build(torus, testing::sdf_grid_options<BvhOptions>(resolution, 0.015));
    const std::vector<double> x = query_points(torus, 600, 100, 0.01, 41);
    EXPECT_GT(testing::expect_horizon_bounds(*object, x, 0.02), 20) << resolution;
  }
}

TEST(BvhSdfGrid, InterpolatesTheExactDistanceAndIsExactBeyondIt) {
  const TriangleMesh sphere = make_sphere(0.05, 3);
  const auto grid = build(sphere, testing::sdf_grid_options<BvhOptions>(48, 0.02));
  const auto exact = build(sphere);
  const double h = (0.1 + 0.04) / 48;
  const std::vector<double> x = query_points(sphere, 200, 200, 0.01, 23);
  const std::int64_t N = static_cast<std::int64_t>(x.size() / 3);
  std::vector<double> dg(N), gg(3 * N), de(N);
  grid->signed_distance(x.data(), N, dg.data(), gg.data());
  exact->signed_distance(x.data(), N, de.data(), nullptr);
  int in_grid = 0, beyond = 0;
  for (std::int64_t i = 0; i < N; ++i) {
    const double m = std::max({std::abs(x[3 * i]), std::abs(x[3 * i + 1]), std::abs(x[3 * i + 2])});
    if (m > 0.07 + 1e-9) {
      EXPECT_EQ(dg[i], de[i]) << i;
      ++beyond;
      continue;
    }
    if (m > 0.07 - 1e-9) continue;
    ++in_grid;
    EXPECT_LT(std::abs(dg[i] - de[i]), std::sqrt(3.0) * h) << i;
    EXPECT_NE(dg[i], de[i]) << i;  // the grid was used
  }
  EXPECT_GT(in_grid, 250);
  EXPECT_GT(beyond, 20);
  // The gradient is the exact gradient of the interpolant.
  for (std::int64_t i = 0; i < N; i += 5) {
    EXPECT_LT(testing::signed_distance_gradient_error(*grid, &x[3 * i], 1e-8), 1e-5) << i;
  }
  // query never uses the grid.
  const auto hits = query(*grid, x, false);
  for (std::int64_t i = 0; i < N; ++i) EXPECT_EQ(hits[i].distance, de[i]) << i;
}

// ---- the float path, run on the CPU (the code of the CUDA kernels) ------------------------

// Compares float results at points x_f with the double path at the same points.
// Tolerances (relative 1e-4 with floors): distance and closest point within
// 1e-4 max(|d|, 1 mm) (p also within 4e-7 |p|, a few float ulps of its own
// coordinates, for meshes far from the origin); n within 1e-4 max(1, 1 mm / |d|) (off a face n = -s (x - p) / r,
// so a position error e turns it by e / r); dp/dx within 1e-4; dn/dx within
// 1e-4 max(1, 1 mm / |d|) max(1, |dn/dx|). Skipped for n and the Jacobians: points
// within 1 um of the surface (the float path's on-surface threshold is 1e-6 of the
// diagonal), and points whose double results change under a 1 um step (a region
// boundary or a tie within 1 um: there the two precisions may pick different features).
struct FloatResults {
  std::vector<float> closest, normal, distance, dclosest, dnormal;
  explicit FloatResults(std::int64_t N)
      : closest(3 * N), normal(3 * N), distance(N), dclosest(9 * N), dnormal(9 * N) {}
};

struct ParityCount {
  int compared = 0, unstable = 0, on_surface = 0;
};

bool stable_at(const ObjectGeometry& object, const double* x, const SurfacePoint& at) {
  for (int j = 0; j < 3; ++j) {
    for (double sign : {-1.0, 1.0}) {
      double y[3] = {x[0], x[1], x[2]};
      y[j] += sign * 1e-6;
      SurfacePoint near;
      object.query(y, 1, &near, true);
      if (distance3(near.closest, at.closest) > 1e-5) return false;
      if (max_difference(near.dclosest_dx, at.dclosest_dx, 9) > 1e-3) return false;
    }
  }
  return true;
}

ParityCount expect_float_matches_double(const ObjectGeometry& object, const std::vector<double>& xd,
                                        const FloatResults& f, bool derivatives) {
  ParityCount count;
  const auto ref = query(object, xd, true);
  for (std::size_t i = 0; i < ref.size(); ++i) {
    const SurfacePoint& r = ref[i];
    const double ad = std::abs(r.distance);
    const double tol_d = 1e-4 * std::max(ad, 1e-3);
    EXPECT_FALSE(std::isnan(f.distance[i])) << i << ": not written";
    EXPECT_NEAR(f.distance[i], r.distance, tol_d) << i;
    const bool stable = stable_at(object, &xd[3 * i], r);
    count.unstable += !stable;
    if (!stable) continue;
    // p itself is a float: it cannot be nearer than half an ulp of its coordinates.
    const double tol_p = std::max(tol_d, 4e-7 * std::max({std::abs(r.closest[0]),
                                                          std::abs(r.closest[1]),
                                                          std::abs(r.closest[2])}));
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(f.closest[3 * i + k], r.closest[k], tol_p) << i;
    if (ad < 1e-6) {
      ++count.on_surface;
      continue;
    }
    ++count.compared;
    const double tol_n = 1e-4 * std::max(1.0, 1e-3 / ad);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(f.normal[3 * i + k], r.normal[k], tol_n) << i;
    if (!derivatives) continue;
    double jn = 0;
    for (int k = 0; k < 9; ++k) jn = std::max(jn, std::abs(r.dnormal_dx[k]));
    for (int k = 0; k < 9; ++k) {
      EXPECT_NEAR(f.dclosest[9 * i + k], r.dclosest_dx[k], 1e-4) << i;
      EXPECT_NEAR(f.dnormal[9 * i + k], r.dnormal_dx[k], tol_n * std::max(1.0, jn)) << i;
    }
  }
  return count;
}

// The float twins of the points, and the points they round to, in double.
std::vector<float> to_float(const std::vector<double>& x) { return {x.begin(), x.end()}; }
std::vector<double> to_double(const std::vector<float>& x) { return {x.begin(), x.end()}; }

// Where x lies in a grid: `inside` and `outside` keep 1e-3 cells from its boundary
// (between them float and double may decide differently); `clear_of_faces`: 1e-3
// cells from every cell face (across which the interpolant's gradient jumps).
struct GridPlace {
  bool inside = false, outside = false, clear_of_faces = true;
};
GridPlace grid_place(const GridView<double>& g, const double* x) {
  GridPlace place;
  if (g.values == nullptr) {
    place.outside = true;
    return place;
  }
  place.inside = true;
  for (int k = 0; k < 3; ++k) {
    const double u = (x[k] - g.origin[k]) / g.h, last = static_cast<double>(g.dims[k] - 1);
    place.outside = place.outside || u < -1e-3 || u > last + 1e-3;
    place.inside = place.inside && u > 1e-3 && u < last - 1e-3;
    place.clear_of_faces = place.clear_of_faces && std::abs(u - std::round(u)) > 1e-3;
  }
  return place;
}

TEST(BvhFloatPath, DeviceCodeOnTheCpuMatchesTheDoublePath) {
  int compared = 0, total = 0;
  for (const TriangleMesh& mesh : test_meshes()) {
    SCOPED_TRACE(mesh.name);
    const auto object = build(mesh);
    const std::vector<float> xf = to_float(query_points(mesh, 150, 250, 0.004, 43));
    const std::vector<double> xd = to_double(xf);
    const std::int64_t N = static_cast<std::int64_t>(xf.size() / 3);
    FloatResults f(N);
    const BvhView<float> view = object->host_float_view();
    for (std::int64_t i = 0; i < N; ++i) {
      bvh_query_point(view, &xf[3 * i], &f.closest[3 * i], &f.normal[3 * i], &f.distance[i],
                      &f.dclosest[9 * i], &f.dnormal[9 * i]);
    }
    const ParityCount count = expect_float_matches_double(*object, xd, f, true);
    std::printf("%-10s %lld points: %d compared, %d near a region boundary or tie, %d on the surface\n",
                mesh.name.c_str(), static_cast<long long>(N), count.compared, count.unstable,
                count.on_surface);
    compared += count.compared;
    total += static_cast<int>(N);
  }
  EXPECT_GE(compared, 0.95 * total);
}

// Near an edge the foot of x inside one face and the neighbour's point on the shared edge are
// within float32's rounding of each other's distance (up to about 10 µm apart at d = 1 cm), and
// a plain comparison of squared distances picks either (with a normal 1e-3 off and the edge's
// Jacobians). The float path must return the face's foot, the exact answer on a convex mesh.
TEST(BvhFloatPath, TheFaceFootWinsOverTheNeighboursEdgeWithinRounding) {
  const TriangleMesh mesh = objects::make_sphere(0.04, 3);  // convex: every face foot is exact
  const auto object = build(mesh);
  const BvhView<float> view = object->host_float_view();
  int tried = 0, wrong = 0;
  for (std::int64_t t = 0; t < mesh.triangle_count(); t += 3) {
    double corner[3][3];
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) corner[k][c] = mesh.vertices[3 * mesh.triangles[3 * t + k] + c];
    double e[3], f[3], n[3], w[3];
    for (int c = 0; c < 3; ++c) e[c] = corner[1][c] - corner[0][c], f[c] = corner[2][c] - corner[0][c];
    n[0] = e[1] * f[2] - e[2] * f[1], n[1] = e[2] * f[0] - e[0] * f[2], n[2] = e[0] * f[1] - e[1] * f[0];
    const double nn = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]), ee = e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
    const double fe = f[0] * e[0] + f[1] * e[1] + f[2] * e[2];
    for (int c = 0; c < 3; ++c) n[c] /= nn, w[c] = f[c] - fe / ee * e[c];  // w: in the face, away from edge 01
    const double ww = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    for (const double from_edge : {1e-6, 3e-6, 6e-6, 1.2e-5}) {
      double x[3];
      for (int c = 0; c < 3; ++c) x[c] = corner[0][c] + 0.5 * e[c] + from_edge * w[c] / ww + 0.01 * n[c];
      const std::vector<float> xf = to_float(std::vector<double>(x, x + 3));
      const std::vector<double> xd = to_double(xf);
      SurfacePoint exact;
      object->query(xd.data(), 1, &exact, true);
      float p[3], normal[3], d;
      bvh_query_point(view, xf.data(), p, normal, &d, static_cast<float*>(nullptr), static_cast<float*>(nullptr));
      ++tried;
      const double off = std::max({std::abs(p[0] - exact.closest[0]), std::abs(p[1] - exact.closest[1]),
                                   std::abs(p[2] - exact.closest[2])});
      if (off > 1e-7) ++wrong;
      EXPECT_LT(off, 1e-7) << "triangle " << t << ", " << from_edge << " m from its edge";
    }
  }
  std::printf("%d points 1 to 12 um from an edge, 1 cm out: %d with the wrong closest point\n", tried, wrong);
}

// Checks float signed distances df [N] and gradients gf [N][3] at points xf against the
// double path: distances within 1e-4 max(|d|, 1 mm) except on the grid's boundary;
// gradients on the grid away from its cell faces within 1e-4, exact ones as n in
// expect_float_matches_double. The last point of xf is NaN and must give NaN.
void expect_signed_distance_matches(const BvhGeometry& object, const std::vector<float>& xf,
                                    const std::vector<float>& df, const std::vector<float>& gf) {
  const std::int64_t N = static_cast<std::int64_t>(xf.size() / 3);
  const std::vector<double> xd = to_double(xf);
  std::vector<double> dd(N), gd(3 * N);
  object.signed_distance(xd.data(), N, dd.data(), gd.data());
  const GridView<double> g = object.host_view().grid;
  int compared = 0, in_grid = 0;
  for (std::int64_t i = 0; i + 1 < N; ++i) {
    EXPECT_FALSE(std::isnan(df[i])) << i << ": not written";
    const GridPlace place = grid_place(g, &xd[3 * i]);
    if (!place.inside && !place.outside) continue;  // on the grid's boundary
    in_grid += place.inside;
    EXPECT_NEAR(df[i], dd[i], 1e-4 * std::max(std::abs(dd[i]), 1e-3)) << i;
    double tol = 1e-4;
    if (place.inside) {
      if (!place.clear_of_faces) continue;
    } else {
      SurfacePoint at;
      object.query(&xd[3 * i], 1, &at, true);
      if (std::abs(dd[i]) < 1e-6 || !stable_at(object, &xd[3 * i], at)) continue;
      tol = 1e-4 * std::max(1.0, 1e-3 / std::abs(dd[i]));
    }
    ++compared;
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(gf[3 * i + k], gd[3 * i + k], tol) << i;
  }
  EXPECT_GE(compared, 0.9 * static_cast<double>(N - 1));
  if (g.values != nullptr) {
    EXPECT_GT(in_grid, N / 3);
  }
  EXPECT_TRUE(std::isnan(df[N - 1]));
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(std::isnan(gf[3 * (N - 1) + k]));
}

// The points of the signed-distance parity tests: near and around a torus, and a NaN.
std::vector<float> signed_distance_points(const TriangleMesh& mesh) {
  std::vector<float> xf = to_float(query_points(mesh, 300, 300, 0.01, 53));
  xf.insert(xf.end(), {std::numeric_limits<float>::quiet_NaN(), 0.f, 0.f});
  return xf;
}

TEST(BvhFloatPath, SignedDistanceOnTheCpuMatchesTheDoublePathExactlyAndOnTheGrid) {
  const TriangleMesh torus = make_torus(0.04, 0.012, 24, 10);
  for (int resolution : {0, 40}) {
    SCOPED_TRACE(resolution);
    BvhOptions options;
    options.sdf_resolution = resolution;
    const auto object = build(torus, options);
    const std::vector<float> xf = signed_distance_points(torus);
    const std::int64_t N = static_cast<std::int64_t>(xf.size() / 3);
    const BvhView<float> view = object->host_float_view();
    std::vector<float> df(N), gf(3 * N);
    for (std::int64_t i = 0; i < N; ++i) bvh_signed_distance_point(view, &xf[3 * i], &df[i], &gf[3 * i]);
    expect_signed_distance_matches(*object, xf, df, gf);
  }
}

// ---- the CUDA path (on machines with a GPU) -----------------------------------------------

std::vector<float> nan_floats(std::size_t n) {
  return std::vector<float>(n, std::numeric_limits<float>::quiet_NaN());
}

TEST(BvhCuda, QueryMatchesTheCpuDoublePath) {
  if (!cuda_available()) GTEST_SKIP() << "no CUDA device: " << cuda_device_description();
  DeviceStream stream;
  int compared = 0, total = 0;
  for (const TriangleMesh& mesh : test_meshes()) {
    SCOPED_TRACE(mesh.name);
    const auto object = build(mesh);
    ASSERT_TRUE(object->prepare_cuda());
    const std::vector<float> xf = to_float(query_points(mesh, 150, 250, 0.004, 43));
    const std::int64_t N = static_cast<std::int64_t>(xf.size() / 3);
    DeviceArray<float> x, closest, normal, distance, dclosest, dnormal;
    x.upload(xf);
    // Poisoned outputs: an unwritten value stays NaN and fails.
    closest.upload(nan_floats(3 * N));
    normal.upload(nan_floats(3 * N));
    distance.upload(nan_floats(N));
    dclosest.upload(nan_floats(9 * N));
    dnormal.upload(nan_floats(9 * N));
    const DeviceSurfaceQuery out{closest.data(), normal.data(), distance.data(), dclosest.data(),
                                 dnormal.data()};
    object->query_cuda(x.data(), N, out, true, stream.get());
    stream.synchronize();
    FloatResults f(N);
    f.closest = closest.download(3 * N);
    f.normal = normal.download(3 * N);
    f.distance = distance.download(N);
    f.dclosest = dclosest.download(9 * N);
    f.dnormal = dnormal.download(9 * N);
    for (float v : f.closest) ASSERT_FALSE(std::isnan(v)) << "closest not written";
    for (float v : f.normal) ASSERT_FALSE(std::isnan(v)) << "normal not written";
    for (float v : f.dclosest) ASSERT_FALSE(std::isnan(v)) << "dclosest_dx not written";
    for (float v : f.dnormal) ASSERT_FALSE(std::isnan(v)) << "dnormal_dx not written";
    const ParityCount count = expect_float_matches_double(*object, to_double(xf), f, true);
    compared += count.compared;
    total += static_cast<int>(N);

    // Without derivatives: p, n, d written, the Jacobian arrays left alone.
    distance.upload(nan_floats(N));
    dclosest.upload(nan_floats(9 * N));
    object->query_cuda(x.data(), N, out, false, stream.get());
    stream.synchronize();
    const std::vector<float> d2 = distance.download(N);
    for (std::int64_t i = 0; i < N; ++i) EXPECT_EQ(d2[i], f.distance[i]) << i;
    for (float v : dclosest.download(9 * N)) ASSERT_TRUE(std::isnan(v));
  }
  EXPECT_GE(compared, 0.95 * total);
}

TEST(BvhCuda, SignedDistanceMatchesTheCpuExactlyAndOnTheGrid) {
  if (!cuda_available()) GTEST_SKIP() << "no CUDA device: " << cuda_device_description();
  DeviceStream stream;
  const TriangleMesh torus = make_torus(0.04, 0.012, 24, 10);
  for (int resolution : {0, 40}) {
    SCOPED_TRACE(resolution);
    BvhOptions options;
    options.sdf_resolution = resolution;
    const auto object = build(torus, options);
    ASSERT_TRUE(object->prepare_cuda());
    const std::vector<float> xf = signed_distance_points(torus);
    const std::int64_t N = static_cast<std::int64_t>(xf.size() / 3);
    DeviceArray<float> x, distance, gradient, distance_only;
    x.upload(xf);
    distance.upload(nan_floats(N));  // poisoned: an unwritten value stays NaN and fails
    gradient.upload(nan_floats(3 * N));
    distance_only.upload(nan_floats(N));
    object->signed_distance_cuda(x.data(), N, distance.data(), gradient.data(), stream.get());
    object->signed_distance_cuda(x.data(), N, distance_only.data(), nullptr, stream.get());
    stream.synchronize();
    const std::vector<float> df = distance.download(N), gf = gradient.download(3 * N);
    const std::vector<float> d_only = distance_only.download(N);
    for (std::int64_t i = 0; i + 1 < N; ++i) EXPECT_EQ(d_only[i], df[i]) << i;
    expect_signed_distance_matches(*object, xf, df, gf);
  }
}

// grid_fill "cuda": the nodes by the float query on the GPU, within float rounding of the
// CPU's double ones, and the CPU and the GPU sample that same grid.
TEST(BvhCuda, GridFilledOnTheGpuMatchesTheCpuFill) {
  if (!cuda_available()) GTEST_SKIP() << "no CUDA device: " << cuda_device_description();
  for (const TriangleMesh& mesh : {make_sphere(0.05, 3), make_torus(0.04, 0.012, 24, 10)}) {
    BvhOptions cpu = testing::sdf_grid_options<BvhOptions>(40, 0.02), gpu = cpu;
    gpu.grid_on_gpu = true;
    const auto on_cpu = build(mesh, cpu), on_gpu = build(mesh, gpu);
    const std::vector<double> x = query_points(mesh, 300, 300, 0.01, 31);
    const std::int64_t N = static_cast<std::int64_t>(x.size() / 3);
    std::vector<double> dc(N), dg(N);
    on_cpu->signed_distance(x.data(), N, dc.data(), nullptr);
    on_gpu->signed_distance(x.data(), N, dg.data(), nullptr);
    for (std::int64_t i = 0; i < N; ++i) EXPECT_NEAR(dc[i], dg[i], 1e-6) << i;
    // The device samples the grid the host holds.
    ASSERT_TRUE(on_gpu->prepare_cuda());
    const std::vector<float> xf(x.begin(), x.end());
    DeviceArray<float> xd, dd;
    xd.upload(xf);
    dd.upload(nan_floats(N));
    DeviceStream stream;
    on_gpu->signed_distance_cuda(xd.data(), N, dd.data(), nullptr, stream.get());
    stream.synchronize();
    const std::vector<float> df = dd.download(N);
    for (std::int64_t i = 0; i < N; ++i) EXPECT_NEAR(df[i], dg[i], 1e-6) << i;
    // With a horizon the device bounds the points the host bounds.
    std::vector<double> dh(N);
    on_gpu->signed_distance(x.data(), N, dh.data(), nullptr, 0.02);
    dd.upload(nan_floats(N));
    on_gpu->signed_distance_cuda(xd.data(), N, dd.data(), nullptr, stream.get(), 0.02f);
    stream.synchronize();
    const std::vector<float> dhf = dd.download(N);
    for (std::int64_t i = 0; i < N; ++i) EXPECT_NEAR(dhf[i], dh[i], 1e-6) << i;
  }
}

TEST(BvhCuda, GridFillOnTheGpuWithoutOneSaysSo) {
  if (cuda_available()) GTEST_SKIP() << "a CUDA device is here";
  BvhOptions gpu = testing::sdf_grid_options<BvhOptions>(16, 0.02);
  gpu.grid_on_gpu = true;
  try {
    build(make_sphere(0.05, 2), gpu);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("grid_fill \"cuda\" needs a CUDA device"), std::string::npos) << e.what();
  }
}

// Several objects in one launch (ObjectSetCuda): each point on its pose's object, as a
// query of that object alone gives. Poses [0, 1, 2, 1], three points each, two blocks.
TEST(BvhCuda, SeveralObjectsInOneLaunchMatchEachObjectAlone) {
  if (!cuda_available()) GTEST_SKIP() << "no CUDA device: " << cuda_device_description();
  DeviceStream stream;
  BvhOptions options;
  options.sdf_resolution = 32;
  std::vector<std::unique_ptr<BvhGeometry>> objects;
  for (const TriangleMesh& mesh : {make_sphere(0.05, 2), make_box(0.06, 0.04, 0.08), make_torus(0.04, 0.012, 24, 10)})
    objects.push_back(build(mesh, options));
  std::vector<const ObjectGeometry*> views;
  for (auto& object : objects) {
    ASSERT_TRUE(object->prepare_cuda());
    views.push_back(object.get());
  }
  const std::vector<std::int32_t> pose_object = {0, 1, 2, 1};
  const auto set = objects[0]->make_set_cuda(views, pose_object);
  ASSERT_NE(set, nullptr);
  const int per_pose = 3;
  const std::vector<float> xf = to_float(query_points(make_box(0.1, 0.1, 0.1), 24, 0, 0.0, 61));
  const std::int64_t N = 24;  // 2 blocks x 4 poses x 3 points
  ASSERT_EQ(xf.size(), 3u * N);
  DeviceArray<float> x, closest(3 * N), normal(3 * N), distance(N), dclosest(9 * N), dnormal(9 * N), sdf(N), grad(3 * N);
  x.upload(xf);
  const DeviceSurfaceQuery out{closest.data(), normal.data(), distance.data(), dclosest.data(), dnormal.data()};
  const auto results = [&] {
    stream.synchronize();
    return std::vector<std::vector<float>>{closest.download(3 * N), normal.download(3 * N), distance.download(N),
                                           dclosest.download(9 * N), dnormal.download(9 * N), sdf.download(N),
                                           grad.download(3 * N)};
  };
  set->query(x.data(), N, per_pose, out, true, stream.get());
  set->signed_distance(x.data(), N, per_pose, sdf.data(), grad.data(), stream.get());
  const auto together = results();
  std::vector<std::vector<std::vector<float>>> alone;
  for (auto& object : objects) {
    object->query_cuda(x.data(), N, out, true, stream.get());
    object->signed_distance_cuda(x.data(), N, sdf.data(), grad.data(), stream.get());
    alone.push_back(results());
  }
  const int widths[] = {3, 3, 1, 9, 9, 1, 3};
  for (std::int64_t i = 0; i < N; ++i) {
    const int k = pose_object[(i / per_pose) % 4];
    for (int r = 0; r < 7; ++r)
      for (int c = 0; c < widths[r]; ++c)
        EXPECT_FLOAT_EQ(together[r][widths[r] * i + c], alone[k][r][widths[r] * i + c]) << "point " << i << " result " << r;
  }
  EXPECT_THROW(set->query(x.data(), N - per_pose, per_pose, out, false, stream.get()), Error) << "not whole batches";
}

// Runs anywhere: a set needs every object prepared for CUDA, else the caller queries apart.
TEST(BvhGeometry, NoObjectSetWithoutTheDevice) {
  const auto a = build(make_sphere(0.05, 1)), b = build(make_box(0.05, 0.05, 0.05));
  EXPECT_EQ(a->make_set_cuda({a.get(), b.get()}, {0, 1, 1}), nullptr);
}

#ifdef DW_BVH_TEST_CUDA_GRAPH
TEST(BvhCuda, QueriesCanBeCapturedInACudaGraph) {
  if (!cuda_available()) GTEST_SKIP() << "no CUDA device: " << cuda_device_description();
  const TriangleMesh sphere = make_sphere(0.05, 3);
  BvhOptions options;
  options.sdf_resolution = 32;
  const auto object = build(sphere, options);
  ASSERT_TRUE(object->prepare_cuda());
  DeviceStream stream;
  const std::vector<float> xf = to_float(query_points(sphere, 200, 200, 0.01, 59));
  const std::int64_t N = static_cast<std::int64_t>(xf.size() / 3);
  DeviceArray<float> x, closest, normal, distance, dclosest, dnormal, sd, sg;
  x.upload(xf);
  for (DeviceArray<float>* a : {&closest, &normal, &sg}) a->upload(nan_floats(3 * N));
  for (DeviceArray<float>* a : {&distance, &sd}) a->upload(nan_floats(N));
  for (DeviceArray<float>* a : {&dclosest, &dnormal}) a->upload(nan_floats(9 * N));
  const DeviceSurfaceQuery out{closest.data(), normal.data(), distance.data(), dclosest.data(),
                               dnormal.data()};
  auto s = static_cast<cudaStream_t>(stream.get());
  // Capture both queries (an allocation or a synchronization inside would fail the capture).
  ASSERT_EQ(cudaStreamBeginCapture(s, cudaStreamCaptureModeThreadLocal), cudaSuccess);
  object->query_cuda(x.data(), N, out, true, s);
  object->signed_distance_cuda(x.data(), N, sd.data(), sg.data(), s);
  cudaGraph_t graph = nullptr;
  ASSERT_EQ(cudaStreamEndCapture(s, &graph), cudaSuccess);
  cudaGraphExec_t exec = nullptr;
  ASSERT_EQ(cudaGraphInstantiate(&exec, graph, 0), cudaSuccess);
  ASSERT_EQ(cudaGraphLaunch(exec, s), cudaSuccess);
  stream.synchronize();
  // query_cuda is exact; signed_distance_cuda samples the grid where it reaches.
  const std::vector<float> d = distance.download(N), dsd = sd.download(N);
  const std::vector<double> xd = to_double(xf);
  const auto exact = query(*object, xd, false);
  std::vector<double> expected(N);
  object->signed_distance(xd.data(), N, expected.data(), nullptr);
  const GridView<double> g = object->host_view().grid;
  for (std::int64_t i = 0; i < N; ++i) {
    EXPECT_NEAR(d[i], exact[i].distance, 1e-4 * std::max(std::abs(exact[i].distance), 1e-3)) << i;
    const GridPlace place = grid_place(g, &xd[3 * i]);
    if (!place.inside && !place.outside) continue;
    EXPECT_NEAR(dsd[i], expected[i], 1e-4 * std::max(std::abs(expected[i]), 1e-3)) << i;
  }
  cudaGraphExecDestroy(exec);
  cudaGraphDestroy(graph);
}
#endif  // DW_BVH_TEST_CUDA_GRAPH

TEST(BvhCuda, WithoutADeviceOrBeforePrepareTheCudaCallsRefuse) {
  const auto object = build(make_box(0.1, 0.1, 0.1));
  EXPECT_THAT([&] { object->signed_distance_cuda(nullptr, 1, nullptr, nullptr, nullptr); },
              ::testing::ThrowsMessage<Error>(HasSubstr("before prepare_cuda")));
  if (!cuda_available()) {
    EXPECT_FALSE(object->prepare_cuda());
  }
}

// ---- penetration.bvh ---------------------------------------------------------------------

TEST(BvhPenetration, SpheresAtKnownDepthsInABox) {
  const auto object = BvhPenetrationMeter().build(make_box(0.2, 0.2, 0.2));
  testing::expect_known_depths_in_cube(*object);
  EXPECT_THAT([&] { depths(*object, {0, 0, 0, 1, 1, 1}, {0.01, -0.01}); },
              ::testing::ThrowsMessage<Error>(HasSubstr("penetration.bvh: sphere 1: radius must be >= 0")));
  EXPECT_THAT([&] { depths(*object, {kNaN, 0, 0}, {0.01}); },
              ::testing::ThrowsMessage<Error>(HasSubstr("sphere 0: centre is not finite")));
}

#ifdef DW_BVH_TEST_FCL
TEST(BvhPenetration, AgreesWithFclOnRandomSpheres) {
  Rng rng(3);
  std::vector<TriangleMesh> meshes = test_meshes();
  meshes.resize(6);  // box, ellipsoid, torus, hulls (centred near the origin)
  for (const TriangleMesh& mesh : meshes) {
    SCOPED_TRACE(mesh.name);
    const auto fcl = FclPenetrationMeter().build(mesh);
    const auto bvh = BvhPenetrationMeter().build(mesh);
    const int S = 400;
    const testing::Spheres s = testing::random_spheres(rng, S);
    const Depths a = depths(*bvh, s.centres, s.radii), b = depths(*fcl, s.centres, s.radii);
    int penetrating = 0;
    for (int i = 0; i < S; ++i) {
      EXPECT_NEAR(a.each[i], b.each[i], 1e-6) << i;
      penetrating += b.each[i] > 0;
    }
    EXPECT_NEAR(a.max, b.max, 1e-6);
    EXPECT_GT(penetrating, 20);
  }
}
#endif  // DW_BVH_TEST_FCL

// ---- errors and the registry ------------------------------------------------------------

TEST(BvhGeometry, RejectsEmptyOpenAndFlatMeshesNamingThem) {
  const BvhGeometryBuilder builder{BvhOptions{}};
  EXPECT_THAT([&] { builder.build(testing::empty_mesh()); },
              ::testing::ThrowsMessage<Error>(HasSubstr("geometry.bvh: mesh 'nothing'")));
  const TriangleMesh open = testing::open_box();
  EXPECT_THAT([&] { builder.build(open); },
              ::testing::ThrowsMessage<Error>(
                  HasSubstr("geometry.bvh: mesh 'open_box': not watertight (3 open edges)")));
  EXPECT_THAT([&] { builder.build(testing::flat_mesh()); },
              ::testing::ThrowsMessage<Error>(HasSubstr("encloses no volume")));
  EXPECT_THAT([&] { BvhPenetrationMeter().build(open); },
              ::testing::ThrowsMessage<Error>(HasSubstr("penetration.bvh: mesh 'open_box'")));
}

TEST(BvhPlugins, ConstructFromTheRegistryAndRefuseBadKeys) {
  Registry registry;
  plugins::register_geometry_bvh(registry);
  const auto builder =
      registry.create<GeometryBuilder>(nlohmann::json{{"type", "geometry.bvh"}}, "p.json: geometry");
  ASSERT_NE(builder, nullptr);
  double d;
  const double x[3] = {0.2, 0, 0};
  builder->build(make_box(0.1, 0.1, 0.1))->signed_distance(x, 1, &d, nullptr);
  EXPECT_NEAR(d, 0.15, 1e-12);
  const auto configured = registry.create<GeometryBuilder>(
      nlohmann::json{{"type", "geometry.bvh"}, {"derivatives", "analytic"}, {"sdf_resolution", 16},
                     {"sdf_padding", 0.01}},
      "p.json: geometry");
  const auto& options = dynamic_cast<const BvhGeometryBuilder&>(*configured).options();
  EXPECT_EQ(options.sdf_resolution, 16);
  EXPECT_EQ(options.sdf_padding, 0.01);
  for (const auto& [key, value] : std::vector<std::pair<std::string, nlohmann::json>>{
           {"derivatives", "finite_difference"}, {"sdf_resolution", 300}, {"sdf_padding", -1}}) {
    EXPECT_THAT(
        [&] {
          registry.create<GeometryBuilder>(nlohmann::json{{"type", "geometry.bvh"}, {key, value}},
                                           "p.json: geometry");
        },
        ::testing::ThrowsMessage<Error>(HasSubstr(key)));
  }
  const auto meter = registry.create<PenetrationMeter>(nlohmann::json{{"type", "penetration.bvh"}},
                                                       "p.json: metrics");
  ASSERT_NE(meter, nullptr);
  EXPECT_NEAR(depths(*meter->build(make_box(0.1, 0.1, 0.1)), {0, 0, 0}, {0.01}).max, 0.06, 1e-12);
}

// ---- speed against geometry.embree (run with --gtest_also_run_disabled_tests) -------------

TEST(BvhGeometry, DISABLED_TimingAgainstEmbree) {
  const std::vector<testing::TimingCase> cases = {{"torus 2048", make_torus(0.04, 0.012, 64, 16)},
                                                  {"box 768", testing::timing_box()},
                                                  {"sphere 1280", make_sphere(0.05, 3)},
                                                  {"sphere 20480", make_sphere(0.05, 5)}};
  for (const testing::TimingCase& c : cases) {
    testing::TimingBatch b = testing::timing_batch(c.mesh, 100000);
    struct Plugin {
      const char* name;
      std::unique_ptr<ObjectGeometry> object;
      double build_ms;
    };
    std::vector<Plugin> plugins;
    auto t0 = std::chrono::steady_clock::now();
    auto bvh = build(c.mesh);
    plugins.push_back({"bvh", std::move(bvh),
                       1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()});
#ifdef DW_BVH_TEST_EMBREE
    t0 = std::chrono::steady_clock::now();
    auto embree = EmbreeGeometryBuilder(EmbreeOptions{}).build(c.mesh);
    plugins.push_back({"embree", std::move(embree),
                       1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()});
#endif
    for (const Plugin& p : plugins) {
      const ObjectGeometry& o = *p.object;
      const double q = seconds_per_point([&](const double* x, std::int64_t n) { o.query(x, n, b.out.data(), false); }, b.near);
      const double qj = seconds_per_point([&](const double* x, std::int64_t n) { o.query(x, n, b.out.data(), true); }, b.near);
      const double sd = seconds_per_point([&](const double* x, std::int64_t n) { o.signed_distance(x, n, b.d.data(), b.g.data()); }, b.near);
      const double sd_far = seconds_per_point([&](const double* x, std::int64_t n) { o.signed_distance(x, n, b.d.data(), b.g.data()); }, b.far);
      // The whole batch at once (OpenMP over the threads), wall time.
      const auto w0 = std::chrono::steady_clock::now();
      o.query(b.near.data(), b.N, b.out.data(), true);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
      std::printf("%-13s %-7s build %6.2f ms | one thread: query %.3f us (%.2f M/s), +J %.3f us "
                  "(%.2f M/s), sd %.3f us, sd far %.3f us | batch of %lld with J, %d threads: "
                  "%.1f ms (%.2f M/s)\n",
                  c.name.c_str(), p.name, p.build_ms, 1e6 * q, 1e-6 / q, 1e6 * qj, 1e-6 / qj,
                  1e6 * sd, 1e6 * sd_far, static_cast<long long>(b.N), omp_get_max_threads(),
                  1e3 * wall, 1e-6 * static_cast<double>(b.N) / wall);
    }
  }
}

}  // namespace
}  // namespace dexwrench::geometry
