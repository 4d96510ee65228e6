// energy.penetration on the testing kit's sphere: the summed depth of the collision spheres,
// then the kit's checks.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "in_tree_plugins.h"
#include "test_util.h"

namespace dexwrench {
namespace {

TEST(PenetrationEnergy, SumsTheDepthOfEverySphere) {
  const Registry registry = testing::registry_with({plugins::register_energy_penetration, plugins::register_contact_pcf});
  for (const double margin : {0.0, 0.002})
    testing::expect_energy(registry, {{"type", "energy.penetration"}, {"margin", margin}},
                           [margin](const testing::EnergyCase&, const PoseBatch& poses, std::int64_t b) {
                             double depth = 0;
                             for (int s = 0; s < poses.spheres; ++s)
                               depth += std::max(0.0, poses.sphere_radii[s] + margin -
                                                          poses.sphere_distance[b * poses.spheres + s]);
                             return depth;
                           });
}

}  // namespace
}  // namespace dexwrench
