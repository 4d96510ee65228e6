// The per-point arithmetic of closed-mesh queries, shared by every geometry plugin and
// by both backends (header-only, __host__ __device__, T = float or double):
//   - the closest point of x on one triangle, with the Voronoi feature that holds it;
//   - the SurfacePoint of x given its closest triangle: p, the inward normal n, the
//     signed distance d (sign from the feature's angle-weighted pseudo-normal) and the
//     Jacobians dp/dx, dn/dx;
//   - the trilinear sample of a signed-distance grid and its gradient.
// They read plain pointer "views" of the precomputed arrays (MeshSurface and SdfGrid
// make them in double; a plugin may copy them to the device in float):
//
//   const SurfaceView<double> view = surface.view();
//   const ClosestOnTriangle<double> hit = closest_on(view, t, x);
//   evaluate_surface_point(view, x, t, hit, p, n, &d, dp, dn);   // dp, dn nullable
//
// The formulas are in plugins/geometry_embree/README.md ("What a query returns").
#pragma once

#include <cmath>
#include <cstdint>

#include "dexwrench/math.h"

namespace dexwrench::geometry {

// Where on a triangle (corners 0, 1, 2) the closest point lies. Edge k joins corners
// k and (k + 1) % 3.
enum class Feature : std::uint8_t { kFace, kEdge0, kEdge1, kEdge2, kVertex0, kVertex1, kVertex2 };

template <class T>
struct ClosestOnTriangle {
  T p[3];
  T d2;  // squared distance |x - p|^2
  Feature feature;
};

// The arrays of one closed, outward-wound mesh, per triangle (t in [0, count)).
template <class T>
struct SurfaceView {
  const T* corners = nullptr;               // [T][3][3], wound outward
  const T* face_normals = nullptr;          // [T][3], outward unit (0 for zero-area triangles)
  const T* edge_normals = nullptr;          // [T][3][3]: pseudo-normal of edge k of triangle t
  const T* vertex_normals = nullptr;        // [T][3][3]: pseudo-normal of corner k of triangle t
  const std::uint8_t* degenerate = nullptr; // [T], 1 for zero-area triangles
  std::int64_t count = 0;                   // triangles
  T on_surface = 0;  // below this |x - p| the point counts as on the surface
};

// A regular grid of signed distances (nodes [dims[0]][dims[1]][dims[2]], z fastest).
template <class T>
struct GridView {
  T origin[3] = {0, 0, 0};
  T h = 0;                              // cubic cell side
  std::int64_t dims[3] = {0, 0, 0};     // nodes per axis (>= 2)
  const float* values = nullptr;
};

// ---- closest point on one triangle ------------------------------------------------

template <class T>
DW_HD ClosestOnTriangle<T> closest_at(Vec3<T> x, Vec3<T> p, Feature feature) {
  const Vec3<T> d = x - p;
  return {{p.x, p.y, p.z}, dot(d, d), feature};
}

template <class T>
DW_HD Vec3<T> unit_or_zero(Vec3<T> v) {
  const T length = norm(v);
  return length > T(0) ? (T(1) / length) * v : Vec3<T>{0, 0, 0};
}

// Closest point of x on segment [a, b]; `edge`, `first`, `second` name its features.
template <class T>
DW_HD ClosestOnTriangle<T> closest_on_segment(Vec3<T> x, Vec3<T> a, Vec3<T> b, Feature edge,
                                              Feature first, Feature second) {
  const Vec3<T> ab = b - a;
  const T length2 = dot(ab, ab);
  const T t = length2 > T(0) ? dot(x - a, ab) / length2 : T(0);
  if (t <= T(0)) return closest_at(x, a, first);
  if (t >= T(1)) return closest_at(x, b, second);
  return closest_at(x, a + t * ab, edge);
}

// Closest point of x on the three edges of (a, b, c): the fallback for zero-area triangles.
template <class T>
DW_HD ClosestOnTriangle<T> closest_point_on_edges(Vec3<T> x, Vec3<T> a, Vec3<T> b, Vec3<T> c) {
  ClosestOnTriangle<T> best =
      closest_on_segment(x, a, b, Feature::kEdge0, Feature::kVertex0, Feature::kVertex1);
  const ClosestOnTriangle<T> bc =
      closest_on_segment(x, b, c, Feature::kEdge1, Feature::kVertex1, Feature::kVertex2);
  const ClosestOnTriangle<T> ca =
      closest_on_segment(x, c, a, Feature::kEdge2, Feature::kVertex2, Feature::kVertex0);
  if (bc.d2 < best.d2) best = bc;
  if (ca.d2 < best.d2) best = ca;
  return best;
}

// Closest point of x on the triangle (a, b, c) (Ericson, Real-Time Collision
// Detection, 5.1.5, with the Voronoi region reported). Falls back to the edges when
// the face's barycentric denominator vanishes.
template <class T>
DW_HD ClosestOnTriangle<T> closest_point_on_triangle(Vec3<T> x, Vec3<T> a, Vec3<T> b, Vec3<T> c) {
  const Vec3<T> ab = b - a, ac = c - a;

  // Vertex region of a.
  const Vec3<T> ax = x - a;
  const T d1 = dot(ab, ax), d2 = dot(ac, ax);
  if (d1 <= T(0) && d2 <= T(0)) return closest_at(x, a, Feature::kVertex0);

  // Vertex region of b.
  const Vec3<T> bx = x - b;
  const T d3 = dot(ab, bx), d4 = dot(ac, bx);
  if (d3 >= T(0) && d4 <= d3) return closest_at(x, b, Feature::kVertex1);

  // Edge region of ab.
  const T vc = d1 * d4 - d3 * d2;
  if (vc <= T(0) && d1 >= T(0) && d3 <= T(0))
    return closest_at(x, a + (d1 / (d1 - d3)) * ab, Feature::kEdge0);

  // Vertex region of c.
  const Vec3<T> cx = x - c;
  const T d5 = dot(ab, cx), d6 = dot(ac, cx);
  if (d6 >= T(0) && d5 <= d6) return closest_at(x, c, Feature::kVertex2);

  // Edge region of ca.
  const T vb = d5 * d2 - d1 * d6;
  if (vb <= T(0) && d2 >= T(0) && d6 <= T(0))
    return closest_at(x, a + (d2 / (d2 - d6)) * ac, Feature::kEdge2);

  // Edge region of bc.
  const T va = d3 * d6 - d5 * d4;
  if (va <= T(0) && (d4 - d3) >= T(0) && (d5 - d6) >= T(0)) {
    const T w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return closest_at(x, b + w * (c - b), Feature::kEdge1);
  }

  // Face region: barycentric coordinates (u, v, w) = (va, vb, vc) / (va + vb + vc).
  const T denom = va + vb + vc;
  if (!(denom > T(0))) return closest_point_on_edges(x, a, b, c);
  return closest_at(x, a + (vb / denom) * ab + (vc / denom) * ac, Feature::kFace);
}

// Closest point of x on triangle t of a view (zero-area triangles: their edges).
template <class T>
DW_HD ClosestOnTriangle<T> closest_on(const SurfaceView<T>& view, std::int64_t t, Vec3<T> x) {
  const T* c = view.corners + 9 * t;
  const Vec3<T> a = load3(c), b = load3(c + 3), d = load3(c + 6);
  return view.degenerate[t] ? closest_point_on_edges(x, a, b, d)
                            : closest_point_on_triangle(x, a, b, d);
}

// Outward unit pseudo-normal of a feature of triangle t.
template <class T>
DW_HD const T* pseudo_normal(const SurfaceView<T>& view, std::int64_t t, Feature feature) {
  const int f = static_cast<int>(feature);
  if (f == 0) return view.face_normals + 3 * t;
  if (f <= 3) return view.edge_normals + 9 * t + 3 * (f - 1);
  return view.vertex_normals + 9 * t + 3 * (f - 4);
}

// ---- the SurfacePoint of x, given its closest triangle ------------------------------

// Writes p [3], n [3], d [1] of query point x whose closest point `hit` lies on
// triangle t, and, when `dp` and `dn` are non-null, dp/dx [9] and dn/dx [9] (row-major).
template <class T>
DW_HD void evaluate_surface_point(const SurfaceView<T>& view, Vec3<T> x, std::int64_t t,
                                  const ClosestOnTriangle<T>& hit, T* closest, T* normal,
                                  T* distance, T* dp, T* dn) {
  const Vec3<T> p = load3(hit.p);
  const Vec3<T> diff = x - p;
  const T r = std::sqrt(hit.d2);
  const Vec3<T> N = load3(pseudo_normal(view, t, hit.feature));

  // Signed distance: the pseudo-normal decides the side.
  const T s = dot(diff, N) >= T(0) ? T(1) : T(-1);
  *distance = s * r;
  store3(closest, p);

  // Inward normal: minus the face normal on a face, else the direction from x to p
  // (outside) or from p to x (inside); on the surface, minus the pseudo-normal.
  const bool on_face = hit.feature == Feature::kFace;
  const bool on_surface = r <= view.on_surface;
  const Vec3<T> u = on_surface ? Vec3<T>{0, 0, 0} : (T(1) / r) * diff;
  const Vec3<T> n = (on_face || on_surface) ? T(-1) * N : (-s) * u;
  store3(normal, n);
  if (dp == nullptr || dn == nullptr) return;

  // dp/dx: the projection onto the feature (plane, edge line or a point).
  const int f = static_cast<int>(hit.feature);
  T J[9];
  for (int i = 0; i < 9; ++i) J[i] = T(0);
  if (on_face) {
    const T m[3] = {N.x, N.y, N.z};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) J[3 * i + j] = (i == j ? T(1) : T(0)) - m[i] * m[j];
  } else if (f <= 3) {
    const T* c = view.corners + 9 * t;
    const int k = f - 1;
    const Vec3<T> e = unit_or_zero(load3(c + 3 * ((k + 1) % 3)) - load3(c + 3 * k));
    const T m[3] = {e.x, e.y, e.z};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) J[3 * i + j] = m[i] * m[j];
  }
  for (int i = 0; i < 9; ++i) dp[i] = J[i];

  // dn/dx: zero on a face; off a face n = -s (x - p) / r, whose Jacobian is
  // -s (I - u u^T) (I - dp/dx) / r.
  if (on_face || on_surface) {
    for (int i = 0; i < 9; ++i) dn[i] = T(0);
    return;
  }
  const T uu[3] = {u.x, u.y, u.z};
  T a[9], b[9];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      a[3 * i + j] = (i == j ? T(1) : T(0)) - uu[i] * uu[j];
      b[3 * i + j] = (i == j ? T(1) : T(0)) - J[3 * i + j];
    }
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      T sum = 0;
      for (int k = 0; k < 3; ++k) sum += a[3 * i + k] * b[3 * k + j];
      dn[3 * i + j] = -s * sum / r;
    }
  }
}

// ---- far points: a bound instead of a query ------------------------------------------

// Where x lies at least `horizon` (> 0) from the box [lower, upper] that holds the whole
// surface: that distance less `slack` (rounding), a lower bound on x's distance to the
// surface, into distance, and its gradient (the unit direction away from the box) into
// gradient when non-null. Returns false, writing nothing, nearer than that (or for NaN).
template <class T>
DW_HD bool beyond_box(const T* lower, const T* upper, const T* x, T horizon, T slack, T* distance, T* gradient) {
  if (!(horizon > T(0))) return false;
  T gap[3], d2 = T(0);
  for (int k = 0; k < 3; ++k) {
    gap[k] = x[k] < lower[k] ? x[k] - lower[k] : (x[k] > upper[k] ? x[k] - upper[k] : T(0));
    d2 += gap[k] * gap[k];
  }
  const T norm = std::sqrt(d2), d = norm - slack;
  if (!(d >= horizon)) return false;
  *distance = d;
  if (gradient != nullptr)
    for (int k = 0; k < 3; ++k) gradient[k] = gap[k] / norm;
  return true;
}

// ---- the signed-distance grid ---------------------------------------------------------

// Trilinear interpolant of the node values at x and, when `gradient` is non-null, its
// exact gradient [3]. Returns false (writing nothing) when x is outside the grid.
template <class T>
DW_HD bool grid_sample(const GridView<T>& grid, const T* x, T* distance, T* gradient) {
  // Cell index and the position inside the cell, per axis.
  std::int64_t cell[3];
  T t[3];
  for (int k = 0; k < 3; ++k) {
    const T g = (x[k] - grid.origin[k]) / grid.h;
    if (!(g >= T(0) && g <= static_cast<T>(grid.dims[k] - 1))) return false;
    cell[k] = min_of(static_cast<std::int64_t>(g), grid.dims[k] - 2);
    t[k] = g - static_cast<T>(cell[k]);
  }

  // The 8 corner values, c[a][b][c] with a, b, c in {0, 1} along x, y, z.
  const std::int64_t sz = 1, sy = grid.dims[2], sx = grid.dims[1] * grid.dims[2];
  const float* v = grid.values + (cell[0] * sx + cell[1] * sy + cell[2] * sz);
  const T c000 = v[0], c001 = v[sz], c010 = v[sy], c011 = v[sy + sz];
  const T c100 = v[sx], c101 = v[sx + sz], c110 = v[sx + sy], c111 = v[sx + sy + sz];

  // Interpolate along z, then y, then x.
  const T c00 = c000 + t[2] * (c001 - c000), c01 = c010 + t[2] * (c011 - c010);
  const T c10 = c100 + t[2] * (c101 - c100), c11 = c110 + t[2] * (c111 - c110);
  const T c0 = c00 + t[1] * (c01 - c00), c1 = c10 + t[1] * (c11 - c10);
  *distance = c0 + t[0] * (c1 - c0);
  if (gradient == nullptr) return true;

  // Exact partial derivatives of the trilinear interpolant.
  const T dz00 = c001 - c000, dz01 = c011 - c010, dz10 = c101 - c100, dz11 = c111 - c110;
  const T dz0 = dz00 + t[1] * (dz01 - dz00), dz1 = dz10 + t[1] * (dz11 - dz10);
  gradient[0] = (c1 - c0) / grid.h;
  gradient[1] = ((c01 - c00) + t[0] * ((c11 - c10) - (c01 - c00))) / grid.h;
  gradient[2] = (dz0 + t[0] * (dz1 - dz0)) / grid.h;
  return true;
}

}  // namespace dexwrench::geometry
