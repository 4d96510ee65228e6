// The exact geometry of a closed triangle mesh, independent of any BVH: closest point
// on one triangle (with the feature that holds it), angle-weighted pseudo-normals for
// the sign, and the SurfacePoint (p, n, d, dp/dx, dn/dx) of a query point given its
// closest triangle. A geometry plugin (geometry.embree, geometry.bvh) finds the
// closest triangle; this class holds the arrays, in double precision, and the
// per-point arithmetic is the shared __host__ __device__ code of surface_kernels.h
// (so a CUDA path computes the same function from a float copy of view()).
//
// Sign: d = sign((x - p) . N) |x - p|, where N is the outward angle-weighted
// pseudo-normal of the feature holding p (face normal; sum of the two face normals of
// an edge; sum of the face normals around a vertex weighted by their corner angles).
// For a closed, consistently wound mesh this sign is exact (Baerentzen and Aanaes,
// "Signed distance computation using the angle weighted pseudonormal", 2005).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dexwrench/geometry.h"
#include "dexwrench/mesh.h"
#include "dexwrench/surface_kernels.h"

namespace dexwrench::geometry {

using TriangleClosest = ClosestOnTriangle<double>;

// Closest point of x on the triangle (a, b, c) (Ericson, Real-Time Collision
// Detection, 5.1.5, with the Voronoi region reported). The triangle must not be
// degenerate (see closest_on_edges).
TriangleClosest closest_on_triangle(const double* x, const double* a, const double* b,
                                    const double* c);
// Closest point of x on the three edges of (a, b, c): the fallback for zero-area triangles.
TriangleClosest closest_on_edges(const double* x, const double* a, const double* b,
                                 const double* c);

class MeshSurface {
 public:
  // Checks the mesh (valid, watertight, encloses a volume), winds it outward if it is
  // wound inward, and precomputes the normals. Throws Error prefixed by `where`.
  MeshSurface(const TriangleMesh& mesh, const std::string& where);

  std::int64_t triangle_count() const { return static_cast<std::int64_t>(corners_.size() / 9); }
  // Corners of triangle t, [3][3], wound outward.
  const double* corners(std::int64_t t) const { return &corners_[9 * t]; }
  // Axis-aligned bounds and their diagonal length.
  const double* lower() const { return lower_; }
  const double* upper() const { return upper_; }
  double diagonal() const { return diagonal_; }
  // Below this |x - p| (1e-9 x the diagonal) a point counts as on the surface.
  double on_surface() const { return on_surface_; }

  // The per-triangle arrays, for surface_kernels.h (valid while this object lives).
  SurfaceView<double> view() const {
    SurfaceView<double> v;
    v.corners = corners_.data();
    v.face_normals = face_normals_.data();
    v.edge_normals = edge_normals_.data();
    v.vertex_normals = vertex_normals_.data();
    v.degenerate = degenerate_.data();
    v.count = triangle_count();
    v.on_surface = on_surface_;
    return v;
  }

  // Closest point of x on triangle t.
  TriangleClosest closest_on(std::int64_t t, const double* x) const {
    return geometry::closest_on(view(), t, load3(x));
  }
  // Closest triangle of x by trying every triangle (tests, fallback); fills `hit`.
  std::int64_t closest_brute_force(const double* x, TriangleClosest* hit) const;

  // Fills `out` for query point x whose closest point `hit` lies on triangle t
  // (p, n, d; the Jacobians only when `derivatives`, else zero). See
  // plugins/geometry_embree/README.md for the exact normal function.
  void evaluate(const double* x, std::int64_t t, const TriangleClosest& hit, bool derivatives,
                SurfacePoint* out) const;

 private:
  std::vector<double> corners_;              // [T][3][3]
  std::vector<double> face_normals_;         // [T][3], outward unit
  std::vector<double> edge_normals_;         // [T][3][3], outward unit, of edge k of t
  std::vector<double> vertex_normals_;       // [T][3][3], outward unit, angle-weighted, of corner k
  std::vector<std::uint8_t> degenerate_;     // [T], zero-area triangles
  double lower_[3], upper_[3], diagonal_ = 0;
  double on_surface_ = 0;  // below this |x - p| the point counts as on the surface
};

}  // namespace dexwrench::geometry
