// `penetration.fcl`: the exact penetration depth of a hand's collision spheres in a
// closed object mesh (the MP metric), through an FCL BVH of the triangles.
//
// FCL measures the distance from a sphere centre to the triangle soup; whether the
// centre is inside the solid comes from the generalized winding number. Together:
// depth = inside ? u + r : max(0, r - u), u = distance from the centre to the surface.
#pragma once

#include <memory>
#include <vector>

#include "dexwrench/config.h"
#include "dexwrench/penetration.h"

namespace dexwrench::geometry {

class FclPenetrationMeter final : public PenetrationMeter {
 public:
  // No keys: the depth is exact.
  static std::vector<ConfigKey> keys() { return {}; }
  FclPenetrationMeter() = default;
  explicit FclPenetrationMeter(const Config&) {}
  std::unique_ptr<ObjectPenetration> build(const TriangleMesh& mesh) const override;
};

// Generalized winding number of the surface of `mesh` around x (Jacobson et al. 2013,
// solid angles by Van Oosterom and Strackee): 1 inside and 0 outside a closed mesh
// wound outward, -1 inside one wound inward, 1/2 on the surface.
double winding_number(const TriangleMesh& mesh, const double* x);

}  // namespace dexwrench::geometry
