// Non-convex test objects the tests and the decomposition figures make themselves (metres,
// 10-15 cm like household objects): a mug (a cavity and a handle), a bowl, a torus, an
// L-shaped block, a D-shaped handle and a thin plate. Header-only; needs procedural_objects.h.
#pragma once

#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "dexwrench/mesh.h"
#include "procedural_objects.h"

namespace dexwrench::testing {

using namespace dexwrench::objects;  // the shape makers

// Turns the mesh about x by 90 degrees (y -> z): a ring around z stands up in the x-z plane.
inline void stand_up(TriangleMesh& mesh) {
  for (std::size_t i = 0; i < mesh.vertices.size(); i += 3) {
    const double y = mesh.vertices[i + 1], z = mesh.vertices[i + 2];
    mesh.vertices[i + 1] = -z;
    mesh.vertices[i + 2] = y;
  }
}

// Two meshes as one (separate components).
inline TriangleMesh join(TriangleMesh a, const TriangleMesh& b) {
  const auto offset = static_cast<std::int32_t>(a.vertex_count());
  a.vertices.insert(a.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (std::int32_t i : b.triangles) a.triangles.push_back(i + offset);
  return a;
}

// A cup of radius `radius`, height `height`, walls `wall` thick, with `segments` around and
// `rows` steps up each wall; and a ring handle beside it, 0.5 mm clear of the wall.
inline TriangleMesh make_mug(double radius = 0.04, double height = 0.1, double wall = 0.004, int segments = 96,
                             int rows = 16) {
  std::vector<std::array<double, 2>> profile = {{0, 0}};
  for (int k = 1; k <= 6; ++k) profile.push_back({radius * k / 6, 0});
  for (int k = 1; k <= rows; ++k) profile.push_back({radius, height * k / rows});
  profile.push_back({radius - wall, height});
  const double floor = 1.5 * wall;
  for (int k = rows - 1; k >= 0; --k) profile.push_back({radius - wall, floor + (height - floor) * k / rows});
  for (int k = 5; k >= 0; --k) profile.push_back({(radius - wall) * k / 6, floor});
  TriangleMesh cup = make_revolution(profile, segments);
  const double major = 0.25 * height, minor = 0.06 * height;
  TriangleMesh handle = make_torus(major, minor, 64, 24);
  stand_up(handle);
  translate_mesh(handle, radius + major + minor + 0.0005, 0, height / 2);
  TriangleMesh mug = join(cup, handle);
  mug.name = "mug";
  return mug;
}

// A hemispherical bowl: outer radius `radius`, walls `wall` thick.
inline TriangleMesh make_bowl(double radius = 0.065, double wall = 0.004, int segments = 64, int rows = 16) {
  constexpr double kPi = 3.14159265358979323846;
  std::vector<std::array<double, 2>> profile = {{0, -radius}};
  for (int k = 1; k <= rows; ++k) {
    const double a = 0.5 * kPi * k / rows;
    profile.push_back({radius * std::sin(a), -radius * std::cos(a)});
  }
  const double inner = radius - wall;
  for (int k = rows; k >= 1; --k) {
    const double a = 0.5 * kPi * k / rows;
    profile.push_back({inner * std::sin(a), -inner * std::cos(a)});
  }
  profile.push_back({0, -inner});
  TriangleMesh bowl = make_revolution(profile, segments);
  bowl.name = "bowl";
  return bowl;
}

// A prism over a polygon (counter-clockwise, seen from +z) whose vertex `fan` sees every
// other vertex (the cap is a fan around it), `height` tall.
inline TriangleMesh extrude(const std::vector<std::array<double, 2>>& polygon, int fan, double height) {
  TriangleMesh mesh;
  const auto n = static_cast<std::int32_t>(polygon.size());
  for (double z : {0.0, height})
    for (const auto& p : polygon) mesh.vertices.insert(mesh.vertices.end(), {p[0], p[1], z});
  for (std::int32_t k = 1; k + 1 < n; ++k) {
    const std::int32_t a = (fan + k) % n, b = (fan + k + 1) % n;
    mesh.triangles.insert(mesh.triangles.end(), {fan, b, a});              // bottom, facing -z
    mesh.triangles.insert(mesh.triangles.end(), {n + fan, n + a, n + b});  // top, facing +z
  }
  for (std::int32_t k = 0; k < n; ++k) {
    const std::int32_t a = k, b = (k + 1) % n;
    mesh.triangles.insert(mesh.triangles.end(), {a, b, n + b});
    mesh.triangles.insert(mesh.triangles.end(), {a, n + b, n + a});
  }
  return mesh;
}

// An L-shaped block, 12 cm legs, 3 cm thick and 4 cm deep.
inline TriangleMesh make_l_shape() {
  TriangleMesh l = extrude({{0, 0}, {0.12, 0}, {0.12, 0.03}, {0.03, 0.03}, {0.03, 0.12}, {0, 0.12}}, 3, 0.04);
  subdivide_mesh(l, 2);
  l.name = "l_shape";
  return l;
}

// A D-shaped ring handle (as on a bag or a drawer), 12 cm across.
inline TriangleMesh make_handle() {
  TriangleMesh handle = make_torus(0.052, 0.008, 64, 16);
  scale_mesh(handle, 1.0, 0.55, 1.0);
  handle.name = "handle";
  return handle;
}

inline TriangleMesh make_thin_plate() {
  TriangleMesh plate = make_box(0.12, 0.08, 0.003);
  plate.name = "thin_plate";
  return plate;
}

inline TriangleMesh make_test_torus() {
  TriangleMesh torus = make_torus(0.045, 0.012, 64, 24);
  torus.name = "torus";
  return torus;
}

// The mesh as OBJ text ("v x y z" with 9 significant digits, "f a b c" from 1).
inline std::string obj_text(const TriangleMesh& mesh) {
  std::string text;
  char line[128];
  for (std::int64_t v = 0; v < mesh.vertex_count(); ++v) {
    std::snprintf(line, sizeof(line), "v %.9g %.9g %.9g\n", mesh.vertices[3 * v], mesh.vertices[3 * v + 1],
                  mesh.vertices[3 * v + 2]);
    text += line;
  }
  for (std::int64_t t = 0; t < mesh.triangle_count(); ++t) {
    std::snprintf(line, sizeof(line), "f %d %d %d\n", mesh.triangles[3 * t] + 1, mesh.triangles[3 * t + 1] + 1,
                  mesh.triangles[3 * t + 2] + 1);
    text += line;
  }
  return text;
}

// The non-convex set of the docs' figures, and its convex counterparts of similar size.
inline std::vector<TriangleMesh> non_convex_shapes() {
  return {make_mug(), make_bowl(), make_test_torus(), make_l_shape(), make_handle(), make_thin_plate()};
}

}  // namespace dexwrench::testing
