// Object geometry queries: closest surface point, inward normal and signed distance.
//
// Every synthesis iteration asks, for a batch of points x (contact points of the
// fingers, collision-sphere centres of the hand), where the object surface is:
//   p(x)  the closest point on the surface,
//   n(x)  the inward unit normal used for the contact there (the paper's n_i),
//   d(x)  the signed distance |x - p|: positive outside, negative inside,
// and, when asked, the Jacobians dp/dx and dn/dx (row-major 3x3, J[i*3+j] = d out_i / d x_j)
// that carry the energies' adjoints back to the hand pose. A plugin of kind
// "geometry" is a builder made from a validated config; `build` makes the query
// structure of one object mesh (a BVH, optionally a signed-distance grid):
//
//   auto builder = registry.create<GeometryBuilder>(block, "pipeline.json: geometry");
//   std::unique_ptr<ObjectGeometry> object = builder->build(mesh);
//   std::vector<SurfacePoint> hits(N);
//   object->query(points.data(), N, hits.data(), /*derivatives=*/true);
//
// Conventions: object frame, metres; the mesh is closed (watertight), so inside and
// outside are defined. Away from the surface n = -grad d, so n is continuous wherever
// the closest point is unique (each plugin's README says what it returns on the surface).
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "dexwrench/device.h"
#include "dexwrench/mesh.h"

namespace dexwrench {

struct SurfacePoint {
  double closest[3];      // p: closest point on the surface
  double normal[3];       // n: inward unit normal
  double distance;        // d: signed distance, > 0 outside, < 0 inside
  double dclosest_dx[9];  // dp/dx, row-major 3x3 (zero when derivatives are not asked)
  double dnormal_dx[9];   // dn/dx, row-major 3x3 (zero when derivatives are not asked)
};

// The chain rule through one object query: dE/dx [3] of a contact point x whose query is
// `s`, from the partials with p, n, d held fixed (gx [3]) and with respect to p, n (gp, gn
// [3]) and d (gd): gx + (dp/dx)^T gp + (dn/dx)^T gn + gd dd/dx, with dd/dx = -n.
inline void query_adjoint(const SurfacePoint& s, const double* gx, const double* gp, const double* gn, double gd,
                          double* out) {
  for (int c = 0; c < 3; ++c) {
    double g = gx[c] - gd * s.normal[c];
    for (int r = 0; r < 3; ++r) g += s.dclosest_dx[3 * r + c] * gp[r] + s.dnormal_dx[3 * r + c] * gn[r];
    out[c] = g;
  }
}

class ObjectSetCuda;

// signed_distance's default horizon: every distance exact (or the grid's).
inline constexpr float kNoHorizon = std::numeric_limits<float>::infinity();

// The query structure of one object. Const methods are thread-safe: they may be
// called concurrently from OpenMP loops.
class ObjectGeometry {
 public:
  virtual ~ObjectGeometry() = default;
  // Closest point, normal and signed distance of N points x [N][3] into out [N];
  // the Jacobians only when `derivatives` is true.
  virtual void query(const double* x, std::int64_t N, SurfacePoint* out,
                     bool derivatives) const = 0;
  // Signed distance [N] and, when `gradient` is non-null, its gradient [N][3]
  // (= -n) only: the fast path for many sphere centres. May be approximate where the
  // plugin's config says so (a signed-distance grid). A point at least `horizon` from the
  // object's bounding box may get that box distance instead (a lower bound on its own, at
  // least `horizon`) with its gradient, sparing an exact query: for callers to whom
  // distances beyond `horizon` all mean the same (energy.h: sphere_distance_horizon).
  virtual void signed_distance(const double* x, std::int64_t N, double* distance, double* gradient,
                               double horizon = kNoHorizon) const = 0;

  // The CUDA backend (device.h): the same queries in float32 on the GPU. prepare_cuda
  // uploads the query structure once and returns false when this plugin has no CUDA
  // path. The *_cuda calls take device pointers and only queue kernels on `stream`
  // (they may be captured in a CUDA graph).
  virtual bool prepare_cuda() { return false; }
  virtual void query_cuda(const float* x, std::int64_t N, const DeviceSurfaceQuery& out,
                          bool derivatives, void* stream) const {
    (void)x, (void)N, (void)out, (void)derivatives, (void)stream;
  }
  // distance [N]; gradient [N][3] (= -n) when non-null; `horizon` as signed_distance's.
  virtual void signed_distance_cuda(const float* x, std::int64_t N, float* distance, float* gradient, void* stream,
                                    float horizon = kNoHorizon) const {
    (void)x, (void)N, (void)distance, (void)gradient, (void)stream, (void)horizon;
  }
  // Several objects in one launch (a batch with poses on several objects): `objects`
  // (prepared for CUDA; this one among them) and each pose's object, an index into
  // `objects`. nullptr where the plugin has no such path or an object is another
  // plugin's: the caller then queries each object's poses apart.
  virtual std::unique_ptr<ObjectSetCuda> make_set_cuda(const std::vector<const ObjectGeometry*>& objects,
                                                       const std::vector<std::int32_t>& pose_object) const {
    (void)objects, (void)pose_object;
    return nullptr;
  }
};

// Queries on the objects of a batch in one launch each: point i of a call belongs to pose
// (i / points_per_pose) % poses, and is queried on that pose's object. Device pointers,
// layouts as ObjectGeometry's *_cuda calls; only queues kernels on `stream`.
class ObjectSetCuda {
 public:
  virtual ~ObjectSetCuda() = default;
  virtual void query(const float* x, std::int64_t N, int points_per_pose, const DeviceSurfaceQuery& out,
                     bool derivatives, void* stream) const = 0;
  virtual void signed_distance(const float* x, std::int64_t N, int points_per_pose, float* distance,
                               float* gradient, void* stream, float horizon = kNoHorizon) const = 0;
};

class GeometryBuilder {
 public:
  static constexpr const char* kKind = "geometry";
  virtual ~GeometryBuilder() = default;
  // Builds the query structure of one mesh. Throws Error naming the mesh for an
  // empty, invalid or non-watertight mesh.
  virtual std::unique_ptr<ObjectGeometry> build(const TriangleMesh& mesh) const = 0;
};

}  // namespace dexwrench
