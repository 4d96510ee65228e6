#include "mesh_surface.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "dexwrench/error.h"
#include "dexwrench/math.h"

namespace dexwrench::geometry {
namespace {

using V3 = Vec3<double>;

TriangleClosest at(V3 x, V3 p, Feature feature) {
  const V3 d = x - p;
  return {{p.x, p.y, p.z}, dot(d, d), feature};
}

// Closest point of x on segment [a, b]; `edge`, `first`, `second` name its features.
TriangleClosest on_segment(V3 x, V3 a, V3 b, Feature edge, Feature first, Feature second) {
  const V3 ab = b - a;
  const double length2 = dot(ab, ab);
  const double t = length2 > 0 ? dot(x - a, ab) / length2 : 0.0;
  if (t <= 0) return at(x, a, first);
  if (t >= 1) return at(x, b, second);
  return at(x, a + t * ab, edge);
}

V3 unit(V3 v) {
  const double length = norm(v);
  return length > 0 ? (1.0 / length) * v : V3{0, 0, 0};
}

std::uint64_t undirected_key(std::int32_t a, std::int32_t b) {
  const auto lo = static_cast<std::uint32_t>(std::min(a, b));
  const auto hi = static_cast<std::uint32_t>(std::max(a, b));
  return (static_cast<std::uint64_t>(lo) << 32) | hi;
}

}  // namespace

TriangleClosest closest_on_triangle(const double* xp, const double* ap, const double* bp,
                                    const double* cp) {
  const V3 x = load3(xp), a = load3(ap), b = load3(bp), c = load3(cp);
  const V3 ab = b - a, ac = c - a;

  // Vertex region of a.
  const V3 ax = x - a;
  const double d1 = dot(ab, ax), d2 = dot(ac, ax);
  if (d1 <= 0 && d2 <= 0) return at(x, a, Feature::kVertex0);

  // Vertex region of b.
  const V3 bx = x - b;
  const double d3 = dot(ab, bx), d4 = dot(ac, bx);
  if (d3 >= 0 && d4 <= d3) return at(x, b, Feature::kVertex1);

  // Edge region of ab.
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return at(x, a + (d1 / (d1 - d3)) * ab, Feature::kEdge0);

  // Vertex region of c.
  const V3 cx = x - c;
  const double d5 = dot(ab, cx), d6 = dot(ac, cx);
  if (d6 >= 0 && d5 <= d6) return at(x, c, Feature::kVertex2);

  // Edge region of ca.
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return at(x, a + (d2 / (d2 - d6)) * ac, Feature::kEdge2);

  // Edge region of bc.
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return at(x, b + w * (c - b), Feature::kEdge1);
  }

  // Face region: barycentric coordinates (u, v, w) = (va, vb, vc) / (va + vb + vc).
  const double denom = va + vb + vc;
  if (!(denom > 0)) return closest_on_edges(xp, ap, bp, cp);
  return at(x, a + (vb / denom) * ab + (vc / denom) * ac, Feature::kFace);
}

TriangleClosest closest_on_edges(const double* xp, const double* ap, const double* bp,
                                 const double* cp) {
  const V3 x = load3(xp), a = load3(ap), b = load3(bp), c = load3(cp);
  TriangleClosest best = on_segment(x, a, b, Feature::kEdge0, Feature::kVertex0, Feature::kVertex1);
  const TriangleClosest bc = on_segment(x, b, c, Feature::kEdge1, Feature::kVertex1, Feature::kVertex2);
  const TriangleClosest ca = on_segment(x, c, a, Feature::kEdge2, Feature::kVertex2, Feature::kVertex0);
  if (bc.d2 < best.d2) best = bc;
  if (ca.d2 < best.d2) best = ca;
  return best;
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
  triangle_edges_.resize(static_cast<std::size_t>(3 * T));
  std::int64_t open_edges = 0;
  for (std::int64_t t = 0; t < T; ++t) {
    for (int k = 0; k < 3; ++k) {
      const std::int32_t a = input.triangles[3 * t + k], b = input.triangles[3 * t + (k + 1) % 3];
      if (a == b) {
        ++open_edges;  // a triangle that repeats a vertex has an edge of no length
        triangle_edges_[3 * t + k] = -1;
        continue;
      }
      auto [it, inserted] = edges.try_emplace(undirected_key(a, b));
      if (inserted) it->second.id = static_cast<std::int32_t>(edges.size() - 1);
      (a < b ? it->second.forward : it->second.backward) += 1;
      triangle_edges_[3 * t + k] = it->second.id;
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
  triangle_vertices_.assign(input.triangles.begin(), input.triangles.end());
  if (flip) {
    for (std::int64_t t = 0; t < T; ++t) {
      std::swap(triangle_vertices_[3 * t + 1], triangle_vertices_[3 * t + 2]);
      // Edges 0 (v0 v1) and 2 (v2 v0) swap places; edge 1 stays.
      std::swap(triangle_edges_[3 * t + 0], triangle_edges_[3 * t + 2]);
    }
  }

  // Corners, face normals and the pseudo-normals of edges and vertices.
  corners_.resize(static_cast<std::size_t>(9 * T));
  face_normals_.resize(static_cast<std::size_t>(3 * T));
  degenerate_.assign(static_cast<std::size_t>(T), 0);
  edge_normals_.assign(3 * edges.size(), 0.0);
  vertex_normals_.assign(static_cast<std::size_t>(3 * V), 0.0);
  for (std::int64_t t = 0; t < T; ++t) {
    V3 corner[3];
    for (int k = 0; k < 3; ++k) {
      corner[k] = load3(vertices + 3 * triangle_vertices_[3 * t + k]);
      store3(&corners_[9 * t + 3 * k], corner[k]);
    }
    const V3 ab = corner[1] - corner[0], ac = corner[2] - corner[0];
    const V3 area_normal = cross(ab, ac);
    // Zero-area triangles (sin of the corner angle below 1e-12) get no normal and
    // are searched by their edges only.
    const bool flat = dot(area_normal, area_normal) <= 1e-24 * dot(ab, ab) * dot(ac, ac);
    degenerate_[t] = flat ? 1 : 0;
    const V3 normal = flat ? V3{0, 0, 0} : unit(area_normal);
    store3(&face_normals_[3 * t], normal);
    for (int k = 0; k < 3; ++k) {
      const std::int32_t e = triangle_edges_[3 * t + k];
      if (e >= 0) add3(&edge_normals_[3 * e], normal);
      // Angle at corner k weighs the face normal at that vertex.
      const V3 u = corner[(k + 1) % 3] - corner[k], w = corner[(k + 2) % 3] - corner[k];
      const double angle = std::atan2(norm(cross(u, w)), dot(u, w));
      add3(&vertex_normals_[3 * triangle_vertices_[3 * t + k]], angle * normal);
    }
  }
  for (std::size_t i = 0; i < edge_normals_.size(); i += 3) {
    store3(&edge_normals_[i], unit(load3(&edge_normals_[i])));
  }
  for (std::size_t i = 0; i < vertex_normals_.size(); i += 3) {
    store3(&vertex_normals_[i], unit(load3(&vertex_normals_[i])));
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

const double* MeshSurface::pseudo_normal(std::int64_t t, Feature feature) const {
  switch (feature) {
    case Feature::kFace:
      return &face_normals_[3 * t];
    case Feature::kEdge0:
    case Feature::kEdge1:
    case Feature::kEdge2:
      return &edge_normals_[3 * triangle_edges_[3 * t + (static_cast<int>(feature) - 1)]];
    default:
      return &vertex_normals_[3 * triangle_vertices_[3 * t + (static_cast<int>(feature) - 4)]];
  }
}

void MeshSurface::evaluate(const double* xp, std::int64_t t, const TriangleClosest& hit,
                           bool derivatives, SurfacePoint* out) const {
  const V3 x = load3(xp), p = load3(hit.p);
  const V3 diff = x - p;
  const double r = std::sqrt(hit.d2);
  const V3 N = load3(pseudo_normal(t, hit.feature));

  // Signed distance: the pseudo-normal decides the side.
  const double s = dot(diff, N) >= 0 ? 1.0 : -1.0;
  out->distance = s * r;
  store3(out->closest, p);

  // Inward normal: minus the face normal on a face, else the direction from x to p
  // (outside) or from p to x (inside); on the surface, minus the pseudo-normal.
  const bool on_face = hit.feature == Feature::kFace;
  const bool on_surface = r <= on_surface_;
  const V3 u = on_surface ? V3{0, 0, 0} : (1.0 / r) * diff;
  const V3 n = (on_face || on_surface) ? -1.0 * N : -s * u;
  store3(out->normal, n);
  if (!derivatives) {
    std::fill(out->dclosest_dx, out->dclosest_dx + 9, 0.0);
    std::fill(out->dnormal_dx, out->dnormal_dx + 9, 0.0);
    return;
  }

  // dp/dx: the projection onto the feature (plane, edge line or a point).
  double dp[9] = {0};
  const int f = static_cast<int>(hit.feature);
  if (on_face) {
    const double m[3] = {N.x, N.y, N.z};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) dp[3 * i + j] = (i == j ? 1.0 : 0.0) - m[i] * m[j];
  } else if (f <= 3) {
    const double* c = corners(t);
    const int k = f - 1;
    const V3 e = unit(load3(c + 3 * ((k + 1) % 3)) - load3(c + 3 * k));
    const double m[3] = {e.x, e.y, e.z};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) dp[3 * i + j] = m[i] * m[j];
  }
  std::copy(dp, dp + 9, out->dclosest_dx);

  // dn/dx: zero on a face; off a face n = -s (x - p) / r, whose Jacobian is
  // -s (I - u u^T) (I - dp/dx) / r.
  std::fill(out->dnormal_dx, out->dnormal_dx + 9, 0.0);
  if (on_face || on_surface) return;
  const double uu[3] = {u.x, u.y, u.z};
  double a[9], b[9];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      a[3 * i + j] = (i == j ? 1.0 : 0.0) - uu[i] * uu[j];
      b[3 * i + j] = (i == j ? 1.0 : 0.0) - dp[3 * i + j];
    }
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      double sum = 0;
      for (int k = 0; k < 3; ++k) sum += a[3 * i + k] * b[3 * k + j];
      out->dnormal_dx[3 * i + j] = -s * sum / r;
    }
  }
}

}  // namespace dexwrench::geometry
