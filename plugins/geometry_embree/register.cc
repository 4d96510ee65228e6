// The geometry.embree plugin library: the only file that talks to the registry.
#include <memory>

#include "dexwrench/registry.h"
#include "embree_geometry.h"

namespace dexwrench::plugins {

void register_geometry_embree(Registry& registry) {
  registry.add<GeometryBuilder>(
      {"geometry.embree",
       "closest points, inward normals and signed distances on a closed mesh (Embree BVH), "
       "with analytic or finite-difference Jacobians and an optional distance grid",
       geometry::EmbreeGeometryBuilder::keys(), [](const Config& config) {
         return std::make_unique<geometry::EmbreeGeometryBuilder>(config);
       }});
}

}  // namespace dexwrench::plugins
