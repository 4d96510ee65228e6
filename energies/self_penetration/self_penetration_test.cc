// energy.self_penetration: the overlap of sphere pairs on links that may collide (not the
// same link, not an ignored pair), buffers included; then the testing kit's checks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "in_tree_plugins.h"
#include "test_util.h"

namespace dexwrench {
namespace {

double overlap_of_pairs(const HandModel& hand, const double* centres) {
  const auto ignored = [&](int a, int b) {
    return std::any_of(hand.ignore_pairs.begin(), hand.ignore_pairs.end(),
                       [&](const auto& pair) { return (pair[0] == a && pair[1] == b) || (pair[0] == b && pair[1] == a); });
  };
  const int S = static_cast<int>(hand.spheres.size());
  double sum = 0;
  for (int i = 0; i < S; ++i)
    for (int j = i + 1; j < S; ++j) {
      const int li = hand.spheres[i].link, lj = hand.spheres[j].link;
      if (li == lj || ignored(li, lj)) continue;
      const double gap = std::hypot(centres[3 * i] - centres[3 * j], centres[3 * i + 1] - centres[3 * j + 1],
                                    centres[3 * i + 2] - centres[3 * j + 2]);
      sum += std::max(0.0, hand.spheres[i].radius + hand.spheres[j].radius + hand.self_collision_buffer[li] +
                               hand.self_collision_buffer[lj] - gap);
    }
  return sum;
}

TEST(SelfPenetrationEnergy, SumsOverlapsOfPairsThatMayCollide) {
  const Registry registry = testing::registry_with({plugins::register_energy_self_penetration, plugins::register_contact_pcf});
  testing::expect_energy(registry, {{"type", "energy.self_penetration"}},
                         [](const testing::EnergyCase& c, const PoseBatch& poses, std::int64_t b) {
                           return overlap_of_pairs(c.setup().hand, poses.sphere_centres + 3 * poses.spheres * b);
                         });
}

}  // namespace
}  // namespace dexwrench
