// The penetration.fcl plugin library: the only file that talks to the registry.
#include <memory>

#include "dexwrench/registry.h"
#include "fcl_penetration.h"

namespace dexwrench::plugins {

void register_geometry_fcl(Registry& registry) {
  registry.add<PenetrationMeter>(
      {"penetration.fcl",
       "exact max penetration depth of collision spheres in a closed mesh (FCL BVH distance "
       "and winding-number inside test), metres",
       geometry::FclPenetrationMeter::keys(), [](const Config& config) {
         return std::make_unique<geometry::FclPenetrationMeter>(config);
       }});
}

}  // namespace dexwrench::plugins
