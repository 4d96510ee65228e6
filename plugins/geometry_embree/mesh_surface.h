// The exact geometry of a closed triangle mesh, independent of any BVH: closest point
// on one triangle (with the feature that holds it), angle-weighted pseudo-normals for
// the sign, and the SurfacePoint (p, n, d, dp/dx, dn/dx) of a query point given its
// closest triangle. The Embree plugin finds the closest triangle; this file does the
// arithmetic, in double precision.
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

namespace dexwrench::geometry {

// Where on a triangle (corners 0, 1, 2) the closest point lies. Edge k joins corners
// k and (k + 1) % 3.
enum class Feature : std::uint8_t { kFace, kEdge0, kEdge1, kEdge2, kVertex0, kVertex1, kVertex2 };

struct TriangleClosest {
  double p[3];
  double d2;  // squared distance |x - p|^2
  Feature feature;
};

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

  // Closest point of x on triangle t.
  TriangleClosest closest_on(std::int64_t t, const double* x) const {
    const double* c = corners(t);
    return degenerate_[t] ? closest_on_edges(x, c, c + 3, c + 6)
                          : closest_on_triangle(x, c, c + 3, c + 6);
  }
  // Closest triangle of x by trying every triangle (tests, fallback); fills `hit`.
  std::int64_t closest_brute_force(const double* x, TriangleClosest* hit) const;

  // Fills `out` for query point x whose closest point `hit` lies on triangle t
  // (p, n, d; the Jacobians only when `derivatives`, else zero). See the README for
  // the exact normal function.
  void evaluate(const double* x, std::int64_t t, const TriangleClosest& hit, bool derivatives,
                SurfacePoint* out) const;

 private:
  // Outward unit pseudo-normal of the feature of triangle t.
  const double* pseudo_normal(std::int64_t t, Feature feature) const;

  std::vector<double> corners_;              // [T][3][3]
  std::vector<double> face_normals_;         // [T][3], outward unit
  std::vector<std::int32_t> triangle_edges_; // [T][3], edge k of each triangle
  std::vector<std::int32_t> triangle_vertices_;  // [T][3]
  std::vector<double> edge_normals_;         // [E][3], outward unit
  std::vector<double> vertex_normals_;       // [V][3], outward unit, angle-weighted
  std::vector<std::uint8_t> degenerate_;     // [T], zero-area triangles
  double lower_[3], upper_[3], diagonal_ = 0;
  double on_surface_ = 0;  // below this |x - p| the point counts as on the surface
};

}  // namespace dexwrench::geometry
