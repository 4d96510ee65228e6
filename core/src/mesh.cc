// Geometry of triangle meshes: checks, area, volume, orientation and seeded
// surface sampling. Loaders live in mesh_io.cc.
#include "dexwrench/mesh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_map>

#include "dexwrench/error.h"
#include "dexwrench/math.h"
#include "dexwrench/random.h"

namespace dexwrench {
namespace {

using V3 = Vec3<double>;

V3 vertex(const TriangleMesh& mesh, std::int64_t index) { return load3(&mesh.vertices[3 * index]); }

// The three corners of triangle t.
std::array<V3, 3> corners(const TriangleMesh& mesh, std::int64_t t) {
  const std::int32_t* tri = &mesh.triangles[3 * t];
  return {vertex(mesh, tri[0]), vertex(mesh, tri[1]), vertex(mesh, tri[2])};
}

// Twice the area vector of a triangle (points outward for counter-clockwise winding).
V3 doubled_area_vector(const std::array<V3, 3>& c) { return cross(c[1] - c[0], c[2] - c[0]); }

// A directed edge a -> b as one 64-bit key.
std::uint64_t edge_key(std::int32_t a, std::int32_t b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}

}  // namespace

TriangleMesh moving_part(const TriangleMesh& mesh) {
  bool any_fixed = false;
  for (const ConvexPiece& p : mesh.pieces) {
    if (p.triangles.empty()) return mesh;
    any_fixed = any_fixed || p.fixed;
  }
  if (!any_fixed) return mesh;
  TriangleMesh out;
  out.name = mesh.name;
  for (const ConvexPiece& p : mesh.pieces) {
    if (p.fixed) continue;
    const auto offset = static_cast<std::int32_t>(out.vertices.size() / 3);
    out.vertices.insert(out.vertices.end(), p.vertices.begin(), p.vertices.end());
    for (std::int32_t i : p.triangles) out.triangles.push_back(i + offset);
    out.pieces.push_back(p);
  }
  return out;
}

void check_mesh(const TriangleMesh& mesh, const std::string& where) {
  // Shapes of the flat arrays.
  require(mesh.vertices.size() % 3 == 0, where + ": vertex array length " +
                                             std::to_string(mesh.vertices.size()) +
                                             " is not a multiple of 3");
  require(mesh.triangles.size() % 3 == 0, where + ": triangle array length " +
                                              std::to_string(mesh.triangles.size()) +
                                              " is not a multiple of 3");
  require(mesh.triangle_count() > 0, where + ": no triangles");
  require(mesh.vertex_count() > 0, where + ": no vertices");

  // Every coordinate finite, every index in range.
  // (Messages are built only on failure: these loops run over millions of entries.)
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (!std::isfinite(mesh.vertices[i]))
      throw Error(where + ": vertex " + std::to_string(i / 3) + " has a non-finite coordinate");
  }
  const std::int64_t vertex_count = mesh.vertex_count();
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const std::int32_t index = mesh.triangles[i];
    if (index < 0 || index >= vertex_count)
      throw Error(where + ": triangle " + std::to_string(i / 3) + " uses vertex " + std::to_string(index) +
                  ", but there are " + std::to_string(vertex_count) + " vertices");
  }
}

bool is_watertight(const TriangleMesh& mesh) {
  if (mesh.triangle_count() == 0) return false;

  // Count directed edges; a closed, consistently wound surface uses each once.
  std::unordered_map<std::uint64_t, int> directed;
  directed.reserve(mesh.triangles.size());
  for (std::int64_t t = 0; t < mesh.triangle_count(); ++t) {
    const std::int32_t* tri = &mesh.triangles[3 * t];
    for (int k = 0; k < 3; ++k) {
      const std::int32_t a = tri[k], b = tri[(k + 1) % 3];
      if (a == b) return false;  // degenerate triangle
      if (++directed[edge_key(a, b)] > 1) return false;
    }
  }

  // ... and each must be matched by the opposite edge of a neighbour.
  for (const auto& [key, count] : directed) {
    const auto a = static_cast<std::int32_t>(key >> 32);
    const auto b = static_cast<std::int32_t>(key & 0xffffffffu);
    if (directed.find(edge_key(b, a)) == directed.end()) return false;
  }
  return true;
}

double surface_area(const TriangleMesh& mesh) {
  double area = 0;
  for (std::int64_t t = 0; t < mesh.triangle_count(); ++t) {
    area += 0.5 * norm(doubled_area_vector(corners(mesh, t)));
  }
  return area;
}

double signed_volume(const TriangleMesh& mesh) {
  // Sum of tetrahedra (origin, a, b, c); exact for a closed mesh wherever the origin is.
  double six_volume = 0;
  for (std::int64_t t = 0; t < mesh.triangle_count(); ++t) {
    const auto c = corners(mesh, t);
    six_volume += dot(c[0], cross(c[1], c[2]));
  }
  return six_volume / 6.0;
}

void orient_outward(TriangleMesh& mesh) {
  if (signed_volume(mesh) >= 0) return;
  for (std::int64_t t = 0; t < mesh.triangle_count(); ++t) {
    std::swap(mesh.triangles[3 * t + 1], mesh.triangles[3 * t + 2]);
  }
}

double bounding_diagonal(const TriangleMesh& mesh) {
  if (mesh.vertex_count() == 0) return 0;
  V3 low = vertex(mesh, 0), high = low;
  for (std::int64_t v = 1; v < mesh.vertex_count(); ++v) {
    const V3 p = vertex(mesh, v);
    low = {std::min(low.x, p.x), std::min(low.y, p.y), std::min(low.z, p.z)};
    high = {std::max(high.x, p.x), std::max(high.y, p.y), std::max(high.z, p.z)};
  }
  return norm(high - low);
}

SurfaceSamples sample_surface(const TriangleMesh& mesh, std::int64_t count, std::uint64_t seed) {
  const std::string where = mesh.name.empty() ? std::string("sample_surface") : mesh.name;
  require(count >= 0, where + ": sample count must be >= 0, got " + std::to_string(count));
  check_mesh(mesh, where);

  // Cumulative areas, so a uniform draw picks a triangle with probability ~ its area.
  std::vector<double> cumulative(mesh.triangle_count());
  double total = 0;
  for (std::int64_t t = 0; t < mesh.triangle_count(); ++t) {
    total += 0.5 * norm(doubled_area_vector(corners(mesh, t)));
    cumulative[t] = total;
  }
  require(total > 0 && std::isfinite(total), where + ": surface area is zero");

  SurfaceSamples samples;
  samples.points.resize(3 * count);
  samples.normals.resize(3 * count);
  Rng rng(seed);
  for (std::int64_t i = 0; i < count; ++i) {
    // Triangle: the first whose cumulative area exceeds the draw (zero-area ones never win).
    const double draw = rng.uniform() * total;
    auto it = std::upper_bound(cumulative.begin(), cumulative.end(), draw);
    if (it == cumulative.end()) --it;  // draw rounded up to total
    const auto c = corners(mesh, it - cumulative.begin());

    // Uniform point in the triangle: the square root makes the density flat.
    const double r1 = std::sqrt(rng.uniform());
    const double r2 = rng.uniform();
    const double wa = 1 - r1, wb = r1 * (1 - r2), wc = r1 * r2;
    const V3 area_vector = doubled_area_vector(c);
    store3(&samples.points[3 * i], wa * c[0] + wb * c[1] + wc * c[2]);
    store3(&samples.normals[3 * i], (-1.0 / norm(area_vector)) * area_vector);  // inward
  }
  return samples;
}

}  // namespace dexwrench
