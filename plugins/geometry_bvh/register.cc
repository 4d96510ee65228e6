// The geometry.bvh plugin library (geometry.bvh and penetration.bvh): the only file
// that talks to the registry.
#include <memory>

#include "bvh_geometry.h"
#include "dexwrench/registry.h"

namespace dexwrench::plugins {

void register_geometry_bvh(Registry& registry) {
  registry.add<GeometryBuilder>(
      {"geometry.bvh",
       "closest points, inward normals and signed distances on a closed mesh (own BVH, no "
       "Embree; CPU double and CUDA float), analytic Jacobians, optional distance grid",
       geometry::BvhGeometryBuilder::keys(), [](const Config& config) {
         return std::make_unique<geometry::BvhGeometryBuilder>(config);
       }});
  registry.add<PenetrationMeter>(
      {"penetration.bvh",
       "exact max penetration depth of collision spheres in a closed mesh (the exact signed "
       "distance of geometry.bvh), metres",
       geometry::BvhPenetrationMeter::keys(), [](const Config& config) {
         return std::make_unique<geometry::BvhPenetrationMeter>(config);
       }});
}

}  // namespace dexwrench::plugins
