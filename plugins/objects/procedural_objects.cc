// Shape makers and the seeded procedural object set (see procedural_objects.h).
#include "procedural_objects.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <string>
#include <unordered_map>

#include "dexwrench/error.h"
#include "dexwrench/math.h"
#include "dexwrench/random.h"

namespace dexwrench::objects {
namespace {

using V3 = Vec3<double>;
constexpr double kPi = 3.14159265358979323846;

void add_vertex(TriangleMesh& mesh, const V3& p) {
  mesh.vertices.insert(mesh.vertices.end(), {p.x, p.y, p.z});
}

void add_triangle(TriangleMesh& mesh, std::int64_t a, std::int64_t b, std::int64_t c) {
  mesh.triangles.insert(
      mesh.triangles.end(),
      {static_cast<std::int32_t>(a), static_cast<std::int32_t>(b), static_cast<std::int32_t>(c)});
}

// A mesh of sphere topology: a bottom pole, `ring_count` rings of `segments` points
// (ring r, segment j at rings[r * segments + j], counter-clockwise seen from +z) from
// bottom to top, and a top pole. Winding is outward when the rings climb in z.
TriangleMesh mesh_from_rings(const V3& bottom, const std::vector<V3>& rings, int segments,
                             const V3& top) {
  const auto ring_count = static_cast<std::int64_t>(rings.size()) / segments;
  TriangleMesh mesh;
  add_vertex(mesh, bottom);
  for (const V3& p : rings) add_vertex(mesh, p);
  add_vertex(mesh, top);
  const std::int64_t top_index = mesh.vertex_count() - 1;
  auto ring_vertex = [&](std::int64_t r, std::int64_t j) {
    return 1 + r * segments + j % segments;
  };

  // Fans around the poles, quads (two triangles) between neighbouring rings.
  for (int j = 0; j < segments; ++j) {
    add_triangle(mesh, 0, ring_vertex(0, j + 1), ring_vertex(0, j));
    add_triangle(mesh, ring_vertex(ring_count - 1, j), ring_vertex(ring_count - 1, j + 1),
                 top_index);
  }
  for (std::int64_t r = 0; r + 1 < ring_count; ++r) {
    for (int j = 0; j < segments; ++j) {
      add_triangle(mesh, ring_vertex(r, j), ring_vertex(r, j + 1), ring_vertex(r + 1, j + 1));
      add_triangle(mesh, ring_vertex(r, j), ring_vertex(r + 1, j + 1), ring_vertex(r + 1, j));
    }
  }
  return mesh;
}

// sign(x) |x|^e, the superquadric's signed power.
double signed_power(double x, double e) { return std::copysign(std::pow(std::abs(x), e), x); }

// Ring count that makes a span `length` into steps about `spacing` long.
int steps_for(double length, double spacing) {
  return std::clamp(static_cast<int>(std::lround(length / spacing)), 1, 1000);
}

void require_positive(double value, const char* what, const char* maker) {
  require(value > 0 && std::isfinite(value),
          std::string(maker) + ": " + what + " must be > 0, got " + std::to_string(value));
}

void require_segments(int segments, int minimum, const char* maker) {
  require(segments >= minimum && segments <= 100000,
          std::string(maker) + ": segments must be in [" + std::to_string(minimum) +
              ", 100000], got " + std::to_string(segments));
}

// Moves `mesh` so its centroid is the origin and scales it so its largest side is `size`.
void normalize_object(TriangleMesh& mesh, double size) {
  const auto box = bounding_box_size(mesh);
  const double factor = size / std::max({box[0], box[1], box[2]});
  scale_mesh(mesh, factor, factor, factor);
  const auto centroid = volume_centroid(mesh);
  translate_mesh(mesh, -centroid[0], -centroid[1], -centroid[2]);
}

// ---- one random object per family (shapes before normalization) -----------------
// `variant` (index / 7) alternates sub-kinds within a family.

TriangleMesh random_box(Rng& rng) {
  TriangleMesh mesh = make_box(1.0, 0.3 + 0.7 * rng.uniform(), 0.15 + 0.85 * rng.uniform());
  subdivide_mesh(mesh, 3);  // 768 triangles
  return mesh;
}

TriangleMesh random_cylinder(Rng& rng) {
  const double height_over_diameter = 0.3 + 2.7 * rng.uniform();
  return make_cylinder(1.0, 2.0 * height_over_diameter, 24);
}

TriangleMesh random_sphere(Rng& rng, int variant) {
  TriangleMesh mesh = make_sphere(1.0, 3);  // 1280 triangles
  // Every other one is an ellipsoid.
  if (variant % 2 == 1) scale_mesh(mesh, 1.0, 0.6 + 0.4 * rng.uniform(), 0.5 + 0.5 * rng.uniform());
  return mesh;
}

TriangleMesh random_capsule(Rng& rng) {
  const double length_over_diameter = 0.2 + 2.3 * rng.uniform();
  return make_capsule(1.0, 2.0 * length_over_diameter, 24);
}

TriangleMesh random_superquadric(Rng& rng, int variant) {
  // Rounded boxes (exponents < 1) and pinched diamonds (exponents > 1) in turn.
  const bool rounded = variant % 2 == 0;
  const double low = rounded ? 0.2 : 1.4, high = rounded ? 0.7 : 2.4;
  const double e1 = low + (high - low) * rng.uniform();
  const double e2 = low + (high - low) * rng.uniform();
  return make_superquadric(1.0, 0.4 + 0.6 * rng.uniform(), 0.3 + 0.7 * rng.uniform(), e1, e2, 32);
}

TriangleMesh random_torus(Rng& rng) {
  // Mug-handle-like rings: a thin tube, sometimes squashed into a D shape.
  TriangleMesh mesh = make_torus(1.0, 0.15 + 0.25 * rng.uniform(), 40, 14);
  scale_mesh(mesh, 1.0, 0.6 + 0.4 * rng.uniform(), 1.0);
  return mesh;
}

TriangleMesh random_polytope(Rng& rng) {
  // 12-40 points in a shell of a random ellipsoid.
  const int count = 12 + static_cast<int>(rng.uniform() * 29);
  const V3 axes = {1.0, 0.4 + 0.6 * rng.uniform(), 0.25 + 0.75 * rng.uniform()};
  std::vector<double> points;
  for (int i = 0; i < count; ++i) {
    V3 direction = {rng.normal(), rng.normal(), rng.normal()};
    const double radius = 0.55 + 0.45 * rng.uniform();
    direction = (radius / std::max(norm(direction), 1e-12)) * direction;
    points.insert(points.end(), {axes.x * direction.x, axes.y * direction.y, axes.z * direction.z});
  }
  // Flat faces split until the mesh has a few hundred triangles, like the other families.
  TriangleMesh mesh = make_convex_hull(points);
  while (mesh.triangle_count() < 300) subdivide_mesh(mesh, 1);
  return mesh;
}

TriangleMesh random_shape(int family, int variant, Rng& rng) {
  switch (family) {
    case 0:
      return random_box(rng);
    case 1:
      return random_cylinder(rng);
    case 2:
      return random_sphere(rng, variant);
    case 3:
      return random_capsule(rng);
    case 4:
      return random_superquadric(rng, variant);
    case 5:
      return random_torus(rng);
    default:
      return random_polytope(rng);
  }
}

// "box_07" (wider numbers for sets of 100 or more).
std::string object_name(int family, int index, int count) {
  const std::size_t width = std::max<std::size_t>(2, std::to_string(count - 1).size());
  std::string number = std::to_string(index);
  if (number.size() < width) number.insert(0, width - number.size(), '0');
  return std::string(kShapeFamilies[family]) + "_" + number;
}

}  // namespace

std::vector<TriangleMesh> make_procedural_objects(int count, std::uint64_t seed, double min_size,
                                                  double max_size) {
  require(count >= 0, "procedural objects: count must be >= 0, got " + std::to_string(count));
  std::vector<TriangleMesh> objects;
  objects.reserve(count);
  for (int index = 0; index < count; ++index)
    objects.push_back(make_procedural_object(index, count, seed, min_size, max_size));
  return objects;
}

TriangleMesh make_procedural_object(int index, int count, std::uint64_t seed, double min_size, double max_size) {
  require(index >= 0 && index < count, "procedural objects: index " + std::to_string(index) +
                                           " is out of range for " + std::to_string(count) + " objects");
  require(min_size > 0 && std::isfinite(min_size),
          "procedural objects: min_size must be > 0, got " + std::to_string(min_size));
  require(max_size >= min_size && std::isfinite(max_size),
          "procedural objects: max_size (" + std::to_string(max_size) + ") must be >= min_size (" +
              std::to_string(min_size) + ")");
  // Each object has its own stream, so it does not depend on the count.
  Rng rng(mix_seed(seed, static_cast<std::uint64_t>(index)));
  const double size = min_size + (max_size - min_size) * rng.uniform();
  const int family = index % kShapeFamilyCount;
  TriangleMesh mesh = random_shape(family, index / kShapeFamilyCount, rng);
  normalize_object(mesh, size);
  mesh.name = object_name(family, index, count);
  assert(is_watertight(mesh) && signed_volume(mesh) > 0);
  return mesh;
}

// ---- shape makers ----------------------------------------------------------------

TriangleMesh make_box(double sx, double sy, double sz) {
  require_positive(sx, "sx", "make_box");
  require_positive(sy, "sy", "make_box");
  require_positive(sz, "sz", "make_box");
  TriangleMesh mesh;
  // Corner i has x from bit 0, y from bit 1, z from bit 2.
  for (int i = 0; i < 8; ++i) {
    add_vertex(mesh,
               {(i & 1 ? 0.5 : -0.5) * sx, (i & 2 ? 0.5 : -0.5) * sy, (i & 4 ? 0.5 : -0.5) * sz});
  }
  // Two triangles per face, counter-clockwise seen from outside.
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6},   // -z, +z
                           {0, 1, 5, 4}, {2, 6, 7, 3},   // -y, +y
                           {0, 4, 6, 2}, {1, 3, 7, 5}};  // -x, +x
  for (const auto& f : faces) {
    add_triangle(mesh, f[0], f[1], f[2]);
    add_triangle(mesh, f[0], f[2], f[3]);
  }
  return mesh;
}

TriangleMesh make_revolution(const std::vector<std::array<double, 2>>& profile, int segments) {
  require_segments(segments, 3, "make_revolution");
  require(profile.size() >= 3, "make_revolution: profile needs at least 3 points, got " +
                                   std::to_string(profile.size()));
  require(profile.front()[0] == 0 && profile.back()[0] == 0,
          "make_revolution: the profile must start and end on the axis (radius 0)");
  std::vector<V3> rings;
  for (std::size_t k = 1; k + 1 < profile.size(); ++k) {
    const auto [radius, z] = profile[k];
    require(radius > 0, "make_revolution: profile point " + std::to_string(k) +
                            " must have radius > 0, got " + std::to_string(radius));
    for (int j = 0; j < segments; ++j) {
      const double angle = 2 * kPi * j / segments;
      rings.push_back({radius * std::cos(angle), radius * std::sin(angle), z});
    }
  }
  return mesh_from_rings({0, 0, profile.front()[1]}, rings, segments, {0, 0, profile.back()[1]});
}

TriangleMesh make_cylinder(double r, double h, int segments) {
  require_positive(r, "radius", "make_cylinder");
  require_positive(h, "height", "make_cylinder");
  require_segments(segments, 3, "make_cylinder");
  // Rings as far apart as the points on a ring.
  const double spacing = 2 * kPi * r / segments;
  const int cap_rings = steps_for(r, spacing), side_steps = steps_for(h, spacing);
  std::vector<std::array<double, 2>> profile = {{0, -h / 2}};
  for (int k = 1; k <= cap_rings; ++k) profile.push_back({r * k / cap_rings, -h / 2});
  for (int k = 1; k <= side_steps; ++k) profile.push_back({r, -h / 2 + h * k / side_steps});
  for (int k = cap_rings - 1; k >= 0; --k) profile.push_back({r * k / cap_rings, h / 2});
  return make_revolution(profile, segments);
}

TriangleMesh make_capsule(double r, double cylinder_length, int segments) {
  require_positive(r, "radius", "make_capsule");
  require(cylinder_length >= 0 && std::isfinite(cylinder_length),
          "make_capsule: cylinder_length must be >= 0, got " + std::to_string(cylinder_length));
  require_segments(segments, 4, "make_capsule");
  const double half = cylinder_length / 2;
  const int arc_steps = std::max(2, segments / 4);
  const int side_steps =
      cylinder_length > 0 ? steps_for(cylinder_length, 2 * kPi * r / segments) : 0;

  // Bottom hemisphere up to the equator, the straight part, then the top hemisphere.
  std::vector<std::array<double, 2>> profile = {{0, -half - r}};
  for (int k = 1; k <= arc_steps; ++k) {
    const double angle = -kPi / 2 + (kPi / 2) * k / arc_steps;
    profile.push_back({k == arc_steps ? r : r * std::cos(angle), -half + r * std::sin(angle)});
  }
  for (int k = 1; k <= side_steps; ++k)
    profile.push_back({r, -half + cylinder_length * k / side_steps});
  for (int k = 1; k < arc_steps; ++k) {
    const double angle = (kPi / 2) * k / arc_steps;
    profile.push_back({r * std::cos(angle), half + r * std::sin(angle)});
  }
  profile.push_back({0, half + r});
  return make_revolution(profile, segments);
}

TriangleMesh make_sphere(double r, int subdivisions) {
  require_positive(r, "radius", "make_sphere");
  require(subdivisions >= 0 && subdivisions <= 7,
          "make_sphere: subdivisions must be in [0, 7], got " + std::to_string(subdivisions));
  // The icosahedron: 12 vertices on three golden rectangles, 20 outward faces.
  const double t = (1 + std::sqrt(5.0)) / 2;
  TriangleMesh mesh;
  const double corners[12][3] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                 {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                 {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (const auto& c : corners) add_vertex(mesh, {c[0], c[1], c[2]});
  const int faces[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                            {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                            {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                            {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (const auto& f : faces) add_triangle(mesh, f[0], f[1], f[2]);

  // Split and push the new vertices onto the sphere, one level at a time.
  auto project = [&] {
    for (std::int64_t v = 0; v < mesh.vertex_count(); ++v) {
      const V3 p = load3(&mesh.vertices[3 * v]);
      store3(&mesh.vertices[3 * v], (r / norm(p)) * p);
    }
  };
  project();
  for (int level = 0; level < subdivisions; ++level) {
    subdivide_mesh(mesh, 1);
    project();
  }
  return mesh;
}

TriangleMesh make_superquadric(double ax, double ay, double az, double e1, double e2,
                               int segments) {
  require_positive(ax, "ax", "make_superquadric");
  require_positive(ay, "ay", "make_superquadric");
  require_positive(az, "az", "make_superquadric");
  require_positive(e1, "e1", "make_superquadric");
  require_positive(e2, "e2", "make_superquadric");
  require_segments(segments, 4, "make_superquadric");
  // Latitude eta from pole to pole, longitude omega around z.
  const int ring_count = segments / 2 - 1;
  std::vector<V3> rings;
  for (int k = 1; k <= ring_count; ++k) {
    const double eta = -kPi / 2 + kPi * k / (ring_count + 1);
    const double across = signed_power(std::cos(eta), e1), up = signed_power(std::sin(eta), e1);
    for (int j = 0; j < segments; ++j) {
      const double omega = 2 * kPi * j / segments;
      rings.push_back({ax * across * signed_power(std::cos(omega), e2),
                       ay * across * signed_power(std::sin(omega), e2), az * up});
    }
  }
  return mesh_from_rings({0, 0, -az}, rings, segments, {0, 0, az});
}

TriangleMesh make_torus(double major_radius, double minor_radius, int major_segments,
                        int minor_segments) {
  require_positive(major_radius, "major_radius", "make_torus");
  require_positive(minor_radius, "minor_radius", "make_torus");
  require(minor_radius < major_radius, "make_torus: minor_radius (" + std::to_string(minor_radius) +
                                           ") must be < major_radius (" +
                                           std::to_string(major_radius) + ")");
  require_segments(major_segments, 3, "make_torus");
  require_segments(minor_segments, 3, "make_torus");
  // Vertex (i, j): angle u around z, angle v around the tube.
  TriangleMesh mesh;
  for (int i = 0; i < major_segments; ++i) {
    const double u = 2 * kPi * i / major_segments;
    for (int j = 0; j < minor_segments; ++j) {
      const double v = 2 * kPi * j / minor_segments;
      const double ring = major_radius + minor_radius * std::cos(v);
      add_vertex(mesh, {ring * std::cos(u), ring * std::sin(u), minor_radius * std::sin(v)});
    }
  }
  // d/du x d/dv points out of the tube, so (i, j) -> (i+1, j) -> (i+1, j+1) is outward.
  auto index = [&](int i, int j) {
    return (i % major_segments) * minor_segments + (j % minor_segments);
  };
  for (int i = 0; i < major_segments; ++i) {
    for (int j = 0; j < minor_segments; ++j) {
      add_triangle(mesh, index(i, j), index(i + 1, j), index(i + 1, j + 1));
      add_triangle(mesh, index(i, j), index(i + 1, j + 1), index(i, j + 1));
    }
  }
  return mesh;
}

// ---- mesh utilities ----------------------------------------------------------------

void subdivide_mesh(TriangleMesh& mesh, int levels) {
  for (int level = 0; level < levels; ++level) {
    // One midpoint per undirected edge, shared by the two triangles on it.
    std::unordered_map<std::uint64_t, std::int32_t> midpoints;
    auto midpoint = [&](std::int32_t a, std::int32_t b) {
      const std::uint64_t key = (static_cast<std::uint64_t>(std::min(a, b)) << 32) |
                                static_cast<std::uint32_t>(std::max(a, b));
      auto [it, inserted] =
          midpoints.try_emplace(key, static_cast<std::int32_t>(mesh.vertex_count()));
      if (inserted) {
        const V3 p = 0.5 * (load3(&mesh.vertices[3 * a]) + load3(&mesh.vertices[3 * b]));
        add_vertex(mesh, p);
      }
      return it->second;
    };
    // Each triangle becomes three corner triangles and a middle one, same winding.
    std::vector<std::int32_t> old_triangles;
    old_triangles.swap(mesh.triangles);
    mesh.triangles.reserve(4 * old_triangles.size());
    for (std::size_t t = 0; t < old_triangles.size(); t += 3) {
      const std::int32_t a = old_triangles[t], b = old_triangles[t + 1], c = old_triangles[t + 2];
      const std::int32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      add_triangle(mesh, a, ab, ca);
      add_triangle(mesh, ab, b, bc);
      add_triangle(mesh, ca, bc, c);
      add_triangle(mesh, ab, bc, ca);
    }
  }
}

void scale_mesh(TriangleMesh& mesh, double sx, double sy, double sz) {
  for (std::size_t i = 0; i < mesh.vertices.size(); i += 3) {
    mesh.vertices[i] *= sx;
    mesh.vertices[i + 1] *= sy;
    mesh.vertices[i + 2] *= sz;
  }
  // A mirror turns the winding inside out; turn it back.
  if (sx * sy * sz < 0) {
    for (std::size_t t = 0; t < mesh.triangles.size(); t += 3) {
      std::swap(mesh.triangles[t + 1], mesh.triangles[t + 2]);
    }
  }
}

void translate_mesh(TriangleMesh& mesh, double dx, double dy, double dz) {
  for (std::size_t i = 0; i < mesh.vertices.size(); i += 3) {
    mesh.vertices[i] += dx;
    mesh.vertices[i + 1] += dy;
    mesh.vertices[i + 2] += dz;
  }
}

std::array<double, 3> volume_centroid(const TriangleMesh& mesh) {
  // Tetrahedra (origin, a, b, c) weighted by signed volume; their centroids are (a+b+c)/4.
  V3 moment = {0, 0, 0};
  double six_volume = 0;
  for (std::int64_t t = 0; t < mesh.triangle_count(); ++t) {
    const std::int32_t* tri = &mesh.triangles[3 * t];
    const V3 a = load3(&mesh.vertices[3 * tri[0]]), b = load3(&mesh.vertices[3 * tri[1]]),
             c = load3(&mesh.vertices[3 * tri[2]]);
    const double weight = dot(a, cross(b, c));
    six_volume += weight;
    moment = moment + (weight / 4) * (a + b + c);
  }
  require(six_volume != 0, "volume_centroid: mesh '" + mesh.name + "' encloses no volume");
  return {moment.x / six_volume, moment.y / six_volume, moment.z / six_volume};
}

std::array<double, 3> bounding_box_size(const TriangleMesh& mesh) {
  if (mesh.vertex_count() == 0) return {0, 0, 0};
  std::array<double, 3> low = {mesh.vertices[0], mesh.vertices[1], mesh.vertices[2]}, high = low;
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    low[i % 3] = std::min(low[i % 3], mesh.vertices[i]);
    high[i % 3] = std::max(high[i % 3], mesh.vertices[i]);
  }
  return {high[0] - low[0], high[1] - low[1], high[2] - low[2]};
}

}  // namespace dexwrench::objects
