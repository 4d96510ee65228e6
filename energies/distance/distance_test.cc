// energy.distance on the testing kit's sphere: both targets' values, then the kit's checks.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "in_tree_plugins.h"
#include "test_util.h"

namespace dexwrench {
namespace {

TEST(DistanceEnergy, SumsSquaredGapsOfTheContactSpheresOrCentres) {
  const Registry registry = testing::registry_with({plugins::register_energy_distance, plugins::register_contact_pcf});
  // target sphere: (d_i - r_i - gap)^2, the contact sphere onto the surface.
  testing::expect_energy(registry, {{"type", "energy.distance"}, {"gap", 0.004}},
                         [](const testing::EnergyCase& c, const PoseBatch& poses, std::int64_t b) {
                           double e = 0;
                           for (int i = 0; i < poses.contacts; ++i) {
                             const double r = c.setup().hand.fingers[c.setup().fingers[i]].radius;
                             e += std::pow(poses.contact_distance[b * poses.contacts + i] - r - 0.004, 2);
                           }
                           return e;
                         });
  // target center: |x_i - p_i|^2, the paper's E_d.
  testing::expect_energy(registry, {{"type", "energy.distance"}, {"target", "center"}},
                         [](const testing::EnergyCase&, const PoseBatch& poses, std::int64_t b) {
                           double e = 0;
                           for (int k = 3 * poses.contacts * b; k < 3 * poses.contacts * (b + 1); ++k)
                             e += std::pow(poses.contact_points[k] - poses.surface_points[k], 2);
                           return e;
                         });
}

}  // namespace
}  // namespace dexwrench
