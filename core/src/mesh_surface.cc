#include "dexwrench/mesh_surface.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "dexwrench/error.h"
#include "dexwrench/math.h"

namespace dexwrench::geometry {
namespace {

using V3 = Vec3<double>;

std::uint64_t undirected_key(std::int32_t a, std::int32_t b) {
  const auto lo = static_cast<std::uint32_t>(std::min(a, b));
  const auto hi = static_cast<std::uint32_t>(std::max(a, b));
  return (static_cast<std::uint64_t>(lo) << 32) | hi;
}

}  // namespace

TriangleClosest closest_on_triangle(const double* x, const double* a, const double* b,
                                    const double* c) {
  return closest_point_on_triangle(load3(x), load3(a), load3(b), load3(c));
}

TriangleClosest closest_on_edges(const double* x, const double* a, const double* b,
                                 const double* c) {
  return closest_point_on_edges(load3(x), load3(a), load3(b), load3(c));
}

MeshSurface::MeshSurface(const TriangleMesh& input, const std::string& where) {
  check_mesh(input, where);
  const std::int64_t T = input.triangle_count();
  const std::int64_t V = input.vertex_count();
  const double* vertices = input.vertices.data();

  // Bounds.
  for (int k = 0; k < 3; ++k) {
    lower_[k] = std::numeric_limits<double>::infinity();
    upper_[k] = -std::numeric_limits<double>::infinity();
  }
  for (std::int64_t v = 0; v < V; ++v) {
    for (int k = 0; k < 3; ++k) {
      lower_[k] = std::min(lower_[k], vertices[3 * v + k]);
      upper_[k] = std::max(upper_[k], vertices[3 * v + k]);
    }
  }
  diagonal_ = std::hypot(upper_[0] - lower_[0], upper_[1] - lower_[1], upper_[2] - lower_[2]);
  on_surface_ = 1e-9 * diagonal_;

  // Edges: each must be used once in each direction by two triangles.
  struct EdgeUse {
    std::int32_t id;
    int forward = 0, backward = 0;  // uses as (lo -> hi) and (hi -> lo)
  };
  std::unordered_map<std::uint64_t, EdgeUse> edges;
  edges.reserve(static_cast<std::size_t>(3 * T));
  std::vector<std::int32_t> triangle_edges(static_cast<std::size_t>(3 * T));  // [T][3]
  std::int64_t open_edges = 0;
  for (std::int64_t t = 0; t < T; ++t) {
    for (int k = 0; k < 3; ++k) {
      const std::int32_t a = input.triangles[3 * t + k], b = input.triangles[3 * t + (k + 1) % 3];
      if (a == b) {
        ++open_edges;  // a triangle that repeats a vertex has an edge of no length
        triangle_edges[3 * t + k] = -1;
        continue;
      }
      auto [it, inserted] = edges.try_emplace(undirected_key(a, b));
      if (inserted) it->second.id = static_cast<std::int32_t>(edges.size() - 1);
      (a < b ? it->second.forward : it->second.backward) += 1;
      triangle_edges[3 * t + k] = it->second.id;
    }
  }
  for (const auto& [key, use] : edges) {
    if (use.forward != 1 || use.backward != 1) ++open_edges;
  }
  require(open_edges == 0, where + ": not watertight (" + std::to_string(open_edges) +
                               " open edges), so inside and outside are undefined");

  // Winding: flip every triangle if the mesh is wound inward.
  const double volume = signed_volume(input);
  require(std::abs(volume) > 1e-12 * diagonal_ * diagonal_ * diagonal_,
          where + ": encloses no volume");
  const bool flip = volume < 0;
  std::vector<std::int32_t> triangle_vertices(input.triangles.begin(), input.triangles.end());
  if (flip) {
    for (std::int64_t t = 0; t < T; ++t) {
      std::swap(triangle_vertices[3 * t + 1], triangle_vertices[3 * t + 2]);
      // Edges 0 (v0 v1) and 2 (v2 v0) swap places; edge 1 stays.
      std::swap(triangle_edges[3 * t + 0], triangle_edges[3 * t + 2]);
    }
  }

  // Corners, face normals and the pseudo-normals of edges and vertices.
  corners_.resize(static_cast<std::size_t>(9 * T));
  face_normals_.resize(static_cast<std::size_t>(3 * T));
  degenerate_.assign(static_cast<std::size_t>(T), 0);
  std::vector<double> edge_sums(3 * edges.size(), 0.0);               // [E][3]
  std::vector<double> vertex_sums(static_cast<std::size_t>(3 * V), 0.0);  // [V][3]
  for (std::int64_t t = 0; t < T; ++t) {
    V3 corner[3];
    for (int k = 0; k < 3; ++k) {
      corner[k] = load3(vertices + 3 * triangle_vertices[3 * t + k]);
      store3(&corners_[9 * t + 3 * k], corner[k]);
    }
    const V3 ab = corner[1] - corner[0], ac = corner[2] - corner[0];
    const V3 area_normal = cross(ab, ac);
    // Zero-area triangles (sin of the corner angle below 1e-12) get no normal and
    // are searched by their edges only.
    const bool flat = dot(area_normal, area_normal) <= 1e-24 * dot(ab, ab) * dot(ac, ac);
    degenerate_[t] = flat ? 1 : 0;
    const V3 normal = flat ? V3{0, 0, 0} : unit_or_zero(area_normal);
    store3(&face_normals_[3 * t], normal);
    for (int k = 0; k < 3; ++k) {
      const std::int32_t e = triangle_edges[3 * t + k];
      if (e >= 0) add3(&edge_sums[3 * e], normal);
      // Angle at corner k weighs the face normal at that vertex.
      const V3 u = corner[(k + 1) % 3] - corner[k], w = corner[(k + 2) % 3] - corner[k];
      const double angle = std::atan2(norm(cross(u, w)), dot(u, w));
      add3(&vertex_sums[3 * triangle_vertices[3 * t + k]], angle * normal);
    }
  }
  for (std::size_t i = 0; i < edge_sums.size(); i += 3) {
    store3(&edge_sums[i], unit_or_zero(load3(&edge_sums[i])));
  }
  for (std::size_t i = 0; i < vertex_sums.size(); i += 3) {
    store3(&vertex_sums[i], unit_or_zero(load3(&vertex_sums[i])));
  }

  // Per triangle, the pseudo-normals of its 3 edges and 3 corners (the kernels' layout).
  edge_normals_.resize(static_cast<std::size_t>(9 * T));
  vertex_normals_.resize(static_cast<std::size_t>(9 * T));
  for (std::int64_t t = 0; t < T; ++t) {
    for (int k = 0; k < 3; ++k) {
      const std::int32_t e = triangle_edges[3 * t + k];  // >= 0: the mesh is watertight
      store3(&edge_normals_[9 * t + 3 * k], load3(&edge_sums[3 * e]));
      store3(&vertex_normals_[9 * t + 3 * k], load3(&vertex_sums[3 * triangle_vertices[3 * t + k]]));
    }
  }
}

std::int64_t MeshSurface::closest_brute_force(const double* x, TriangleClosest* hit) const {
  std::int64_t best = -1;
  hit->d2 = std::numeric_limits<double>::infinity();
  for (std::int64_t t = 0; t < triangle_count(); ++t) {
    const TriangleClosest candidate = closest_on(t, x);
    if (candidate.d2 < hit->d2) {
      *hit = candidate;
      best = t;
    }
  }
  return best;
}

void MeshSurface::evaluate(const double* x, std::int64_t t, const TriangleClosest& hit,
                           bool derivatives, SurfacePoint* out) const {
  evaluate_surface_point(view(), load3(x), t, hit, out->closest, out->normal, &out->distance,
                         derivatives ? out->dclosest_dx : nullptr,
                         derivatives ? out->dnormal_dx : nullptr);
  if (derivatives) return;
  std::fill(out->dclosest_dx, out->dclosest_dx + 9, 0.0);
  std::fill(out->dnormal_dx, out->dnormal_dx + 9, 0.0);
}

}  // namespace dexwrench::geometry
