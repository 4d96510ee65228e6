// Test meshes, query points and checks shared by the tests of the geometry and
// penetration plugins (geometry.embree, geometry.bvh, penetration.fcl, ...).
// Header-only and free of Embree and FCL: a test includes it whichever of those
// plugins the build has.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <ctime>
#include <functional>
#include <string>
#include <vector>

#include "dexwrench/geometry.h"
#include "dexwrench/mesh.h"
#include "dexwrench/penetration.h"
#include "dexwrench/random.h"
#include "procedural_objects.h"
#include "test_util.h"

namespace dexwrench::testing {

// ---- meshes --------------------------------------------------------------------------

// A box, an ellipsoid, a torus, three random convex hulls (the last one thin: sharp
// dihedral edges) and a flat tetrahedron (tiny dihedral angles at its rim), named.
inline std::vector<TriangleMesh> test_meshes() {
  std::vector<TriangleMesh> meshes;
  TriangleMesh box = objects::make_box(0.08, 0.05, 0.03);
  objects::subdivide_mesh(box, 1);
  box.name = "box";
  meshes.push_back(box);
  TriangleMesh sphere = objects::make_sphere(0.04, 2);
  objects::scale_mesh(sphere, 1.0, 0.7, 0.5);
  objects::translate_mesh(sphere, 0.01, -0.02, 0.03);
  sphere.name = "ellipsoid";
  meshes.push_back(sphere);
  TriangleMesh torus = objects::make_torus(0.04, 0.012, 24, 10);
  torus.name = "torus";
  meshes.push_back(torus);
  Rng rng(7);
  for (int h = 0; h < 3; ++h) {
    std::vector<double> points;
    const double thin = h == 2 ? 0.1 : 1.0;
    for (int i = 0; i < 20; ++i) {
      points.push_back(0.05 * (rng.uniform() - 0.5));
      points.push_back(0.04 * (rng.uniform() - 0.5));
      points.push_back(0.03 * thin * (rng.uniform() - 0.5));
    }
    TriangleMesh hull = objects::make_convex_hull(points);
    hull.name = "hull_" + std::to_string(h);
    meshes.push_back(hull);
  }
  TriangleMesh wedge;
  wedge.name = "wedge";
  wedge.vertices = {0, 0, 0, 0.05, 0, 0, 0, 0.05, 0, 0.015, 0.015, 0.002};
  wedge.triangles = {0, 2, 1, 0, 1, 3, 1, 2, 3, 2, 0, 3};
  meshes.push_back(wedge);
  return meshes;
}

// Meshes a builder must refuse: "nothing" (no triangles), "open_box" (a 10 cm cube
// less its last triangle: 3 open edges) and "flat" (one triangle, both ways round:
// closed, but it encloses no volume).
inline TriangleMesh empty_mesh() {
  TriangleMesh empty;
  empty.name = "nothing";
  return empty;
}

inline TriangleMesh open_box() {
  TriangleMesh open = objects::make_box(0.1, 0.1, 0.1);
  open.name = "open_box";
  open.triangles.resize(open.triangles.size() - 3);
  return open;
}

inline TriangleMesh flat_mesh() {
  TriangleMesh flat;
  flat.name = "flat";
  flat.vertices = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  flat.triangles = {0, 1, 2, 0, 2, 1};
  return flat;
}

// ---- query points and queries ----------------------------------------------------------

// Points uniform in the bounds grown by half their size, and points within `offset`
// of the surface (inside and outside).
inline std::vector<double> query_points(const TriangleMesh& mesh, int uniform, int near,
                                        double offset, std::uint64_t seed) {
  const auto size = objects::bounding_box_size(mesh);
  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) lo[k] = hi[k] = mesh.vertices[k];
  for (std::int64_t v = 0; v < mesh.vertex_count(); ++v) {
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], mesh.vertices[3 * v + k]);
      hi[k] = std::max(hi[k], mesh.vertices[3 * v + k]);
    }
  }
  Rng rng(seed);
  std::vector<double> points;
  for (int i = 0; i < uniform; ++i) {
    for (int k = 0; k < 3; ++k) points.push_back(lo[k] - 0.5 * size[k] + 2 * size[k] * rng.uniform());
  }
  const SurfaceSamples samples = sample_surface(mesh, near, seed + 1);
  for (int i = 0; i < near; ++i) {
    const double s = offset * (2 * rng.uniform() - 1);
    for (int k = 0; k < 3; ++k) points.push_back(samples.points[3 * i + k] - s * samples.normals[3 * i + k]);
  }
  return points;
}

// signed_distance with a horizon: points within it (or on the grid) get what they get
// without one; the others a lower bound on their distance that is at least the horizon,
// with a unit gradient. Returns how many points were bounded.
inline int expect_horizon_bounds(const ObjectGeometry& object, const std::vector<double>& x, double horizon) {
  const auto N = static_cast<std::int64_t>(x.size() / 3);
  std::vector<double> exact(N), bounded(N), g_exact(3 * N), g_bounded(3 * N);
  object.signed_distance(x.data(), N, exact.data(), g_exact.data());
  object.signed_distance(x.data(), N, bounded.data(), g_bounded.data(), horizon);
  int bounds = 0;
  for (std::int64_t i = 0; i < N; ++i) {
    if (bounded[i] == exact[i]) {
      for (int k = 0; k < 3; ++k) EXPECT_EQ(g_bounded[3 * i + k], g_exact[3 * i + k]) << i;
      continue;
    }
    ++bounds;
    EXPECT_GE(bounded[i], horizon) << i;
    EXPECT_LE(bounded[i], exact[i]) << i;
    const double* g = &g_bounded[3 * i];
    EXPECT_NEAR(g[0] * g[0] + g[1] * g[1] + g[2] * g[2], 1.0, 1e-9) << i;
  }
  return bounds;
}

// The surface points of the points x [N][3].
inline std::vector<SurfacePoint> query(const ObjectGeometry& object, const std::vector<double>& x,
                                       bool derivatives) {
  std::vector<SurfacePoint> out(x.size() / 3);
  object.query(x.data(), static_cast<std::int64_t>(out.size()), out.data(), derivatives);
  return out;
}

// Max |a - b| over the entries.
inline double max_difference(const double* a, const double* b, int n) {
  double worst = 0;
  for (int i = 0; i < n; ++i) worst = std::max(worst, std::abs(a[i] - b[i]));
  return worst;
}

// Max abs error of the signed-distance gradient at x [3] against central differences
// with step h.
inline double signed_distance_gradient_error(const ObjectGeometry& object, const double* x, double h) {
  const GradientCheck check = check_gradient(
      [&](const std::vector<double>& y, std::vector<double>* grad) {
        double value, gradient[3];
        object.signed_distance(y.data(), 1, &value, gradient);
        if (grad) grad->assign(gradient, gradient + 3);
        return value;
      },
      std::vector<double>(x, x + 3), h, 1.0);
  return check.max_abs_error;
}

// Options (geometry.embree's, geometry.bvh's, ...) with an SDF grid of `resolution`
// cells on its longest side, padded by `padding` metres.
template <class Options>
Options sdf_grid_options(int resolution, double padding) {
  Options options;
  options.sdf_resolution = resolution;
  options.sdf_padding = padding;
  return options;
}

// ---- checks every surface geometry passes ------------------------------------------------

// `object` is make_torus(0.04, 0.01, 32, 16): the centre of its hole and a point above
// it are outside; points on the tube's core circle are inside by the tube radius.
inline void expect_sign_in_torus_hole_and_tube(const ObjectGeometry& object) {
  std::vector<double> x = {0, 0, 0, 0, 0, 0.02};
  for (int i = 0; i < 12; ++i) {
    const double a = 2 * M_PI * i / 12 + 0.1;
    x.insert(x.end(), {0.04 * std::cos(a), 0.04 * std::sin(a), 0.0});
  }
  const auto hits = query(object, x, false);
  EXPECT_NEAR(hits[0].distance, 0.03, 1e-3);
  EXPECT_GT(hits[1].distance, 0.0);
  for (std::size_t i = 2; i < hits.size(); ++i) {
    EXPECT_LT(hits[i].distance, -0.009) << i;
    EXPECT_GT(hits[i].distance, -0.0101) << i;
  }
}

// signed_distance at the points x gives the distances of query and, as their gradients,
// minus its normals. Returns the distances.
inline std::vector<double> expect_signed_distance_is_the_query_distance(const ObjectGeometry& object,
                                                                         const std::vector<double>& x) {
  const std::int64_t N = static_cast<std::int64_t>(x.size() / 3);
  std::vector<double> d(N), g(3 * N);
  object.signed_distance(x.data(), N, d.data(), g.data());
  const auto hits = query(object, x, false);
  for (std::int64_t i = 0; i < N; ++i) {
    EXPECT_EQ(d[i], hits[i].distance) << i;
    for (int k = 0; k < 3; ++k) EXPECT_EQ(g[3 * i + k], -hits[i].normal[k]) << i;
  }
  return d;
}

// A large (threaded) batch of queries at x gives, at every 7th point, what a query of
// that point alone gives.
inline void expect_batch_matches_one_point_at_a_time(const ObjectGeometry& object,
                                                     const std::vector<double>& x) {
  const auto batch = query(object, x, true);
  for (std::size_t i = 0; i < batch.size(); i += 7) {
    SurfacePoint one;
    object.query(&x[3 * i], 1, &one, true);
    EXPECT_EQ(one.distance, batch[i].distance);
    EXPECT_EQ(max_difference(one.dnormal_dx, batch[i].dnormal_dx, 9), 0.0);
  }
}

// ---- penetration depths -------------------------------------------------------------------

// Depth of each sphere (centres [S][3], radii [S]) and the pose maximum.
struct Depths {
  double max;
  std::vector<double> each;
};
inline Depths depths(const ObjectPenetration& object, const std::vector<double>& centres,
                     const std::vector<double>& radii) {
  Depths out{0, std::vector<double>(radii.size())};
  out.max = object.max_depth(centres.data(), radii.data(), static_cast<std::int64_t>(radii.size()),
                             out.each.data());
  return out;
}

// `object` is make_box(0.2, 0.2, 0.2), a 0.2 m cube: spheres of radius 1 cm near the
// middle of its +z face (z = 0.1), near a corner from outside, and no spheres at all.
inline void expect_known_depths_in_cube(const ObjectPenetration& object) {
  const double r = 0.01;
  const std::vector<double> centres = {
      0.01, 0.02, 0.1 + 0.02,   // clear of the face by 1 cm: 0
      0.01, 0.02, 0.1 + 0.004,  // centre outside, 4 mm above: r - 4 mm
      0.01, 0.02, 0.1,          // centre on the face: r
      0.01, 0.02, 0.1 - 0.003,  // centre 3 mm inside: r + 3 mm (not r - 3 mm)
      0.01, 0.02, 0.1 - 0.03,   // wholly inside, 3 cm deep (FCL alone sees no contact): r + 3 cm
      0.0,  0.0,  0.0,          // at the centre of the cube: r + 10 cm
  };
  const Depths d = depths(object, centres, std::vector<double>(6, r));
  EXPECT_EQ(d.each[0], 0.0);
  EXPECT_NEAR(d.each[1], r - 0.004, 1e-12);
  EXPECT_NEAR(d.each[2], r, 1e-12);
  EXPECT_NEAR(d.each[3], r + 0.003, 1e-12);
  EXPECT_NEAR(d.each[4], r + 0.03, 1e-12);
  EXPECT_NEAR(d.each[5], r + 0.1, 1e-12);
  EXPECT_NEAR(d.max, r + 0.1, 1e-12);
  // Near a corner from outside: the distance is to the corner point.
  EXPECT_NEAR(depths(object, {0.1 + 0.003, 0.1 + 0.004, 0.1}, {r}).max, r - 0.005, 1e-12);
  // No spheres: 0.
  EXPECT_EQ(object.max_depth(nullptr, nullptr, 0, nullptr), 0.0);
}

// S spheres (centres [S][3], radii [S]) all over and around an object at the origin:
// centres uniform in a 12 cm cube, radii 2 to 20 mm.
struct Spheres {
  std::vector<double> centres, radii;
};
inline Spheres random_spheres(Rng& rng, int S) {
  Spheres s{std::vector<double>(3 * S), std::vector<double>(S)};
  for (int i = 0; i < S; ++i) {
    for (int k = 0; k < 3; ++k) s.centres[3 * i + k] = 0.12 * (rng.uniform() - 0.5);
    s.radii[i] = 0.002 + 0.018 * rng.uniform();
  }
  return s;
}

// ---- timing (the DISABLED_ tests) ----------------------------------------------------------

// CPU time of this thread (not wall time: the development machine is shared).
inline double thread_seconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// A mesh of a timing test, named with its triangle count ("box 768").
struct TimingCase {
  std::string name;
  TriangleMesh mesh;
};

// The box of the timing tests: 12 x 8 x 6 cm, subdivided into 768 triangles.
inline TriangleMesh timing_box() {
  TriangleMesh box = objects::make_box(0.12, 0.08, 0.06);
  objects::subdivide_mesh(box, 3);
  return box;
}

// The points of a timing case, `count` of each kind (`near`: within 2 cm of the
// surface; `far`: uniform in the bounds grown by half their size), and room for the
// answers at them.
struct TimingBatch {
  std::vector<double> near, far;
  std::int64_t N;
  std::vector<SurfacePoint> out;
  std::vector<double> d, g;
};
inline TimingBatch timing_batch(const TriangleMesh& mesh, int count) {
  return {query_points(mesh, 0, count, 0.02, 31), query_points(mesh, count, 0, 0.0, 37), count,
          std::vector<SurfacePoint>(count), std::vector<double>(count),
          std::vector<double>(3 * static_cast<std::size_t>(count))};
}

// Thread CPU seconds per point of run(x, n) over the points x, in chunks below the
// plugins' parallel threshold (one thread).
inline double seconds_per_point(const std::function<void(const double*, std::int64_t)>& run,
                                const std::vector<double>& x) {
  const std::int64_t N = static_cast<std::int64_t>(x.size() / 3), chunk = 128;
  const double start = thread_seconds();
  for (std::int64_t i = 0; i < N; i += chunk) run(&x[3 * i], std::min(chunk, N - i));
  return (thread_seconds() - start) / static_cast<double>(N);
}

}  // namespace dexwrench::testing
