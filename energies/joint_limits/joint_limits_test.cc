// energy.joint_limits: squared distances into the margin of the joint limits, then the
// testing kit's checks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "in_tree_plugins.h"
#include "test_util.h"

namespace dexwrench {
namespace {

TEST(JointLimitsEnergy, SquaresHowFarJointsReachIntoTheMargin) {
  const Registry registry = testing::registry_with({plugins::register_energy_joint_limits, plugins::register_contact_pcf});
  const double margin = 0.3;  // wide enough that the kit's poses reach into it
  testing::expect_energy(registry, {{"type", "energy.joint_limits"}, {"margin", margin}},
                         [&](const testing::EnergyCase& c, const PoseBatch& poses, std::int64_t b) {
                           const HandModel& hand = c.setup().hand;
                           const double* joints = poses.q + b * c.kinematics().q_size() + 7;
                           double e = 0;
                           for (int j = 0; j < hand.dof_count(); ++j)
                             e += std::pow(std::max(0.0, hand.dofs[j].lower + margin - joints[j]), 2) +
                                  std::pow(std::max(0.0, joints[j] - hand.dofs[j].upper + margin), 2);
                           return e;
                         });
}

}  // namespace
}  // namespace dexwrench
