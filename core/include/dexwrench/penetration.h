// Exact hand-object penetration depth: the MP metric ("max penetration depth") of a pose.
//
// A pose's hand is given by its collision spheres (centres [S][3], radii [S], object
// frame, metres). The depth of one sphere is how far its deepest point reaches into
// the closed object,
//   depth_i = max(0, r_i - d(c_i)),   d = signed distance to the surface (> 0 outside),
// so a sphere whose centre is inside at distance |d| penetrates by |d| + r_i, and one
// that only grazes the surface by r_i - d. The pose's depth is the maximum over its
// spheres (0 when none touches). A plugin of kind "penetration" builds the exact
// structure of one object mesh:
//
//   auto meter = registry.create<PenetrationMeter>(block, "pipeline.json: penetration");
//   std::unique_ptr<ObjectPenetration> object = meter->build(mesh);
//   double mp = object->max_depth(centres.data(), radii.data(), S, nullptr);
#pragma once

#include <cstdint>
#include <memory>

#include "dexwrench/mesh.h"

namespace dexwrench {

// The exact structure of one object. Const methods are thread-safe.
class ObjectPenetration {
 public:
  virtual ~ObjectPenetration() = default;
  // Max over the S spheres of max(0, r_i - d(c_i)), metres. `per_sphere` [S]
  // (nullable) receives each sphere's depth.
  virtual double max_depth(const double* centres, const double* radii, std::int64_t S,
                           double* per_sphere) const = 0;
};

class PenetrationMeter {
 public:
  static constexpr const char* kKind = "penetration";
  virtual ~PenetrationMeter() = default;
  // Throws Error naming the mesh for an empty, invalid or non-watertight mesh.
  virtual std::unique_ptr<ObjectPenetration> build(const TriangleMesh& mesh) const = 0;
};

}  // namespace dexwrench
