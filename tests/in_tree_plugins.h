// The register functions of the in-tree plugins whose static libraries the tests link,
// for tests that build a registry without loading libraries.
#pragma once

namespace dexwrench {
class Registry;
namespace plugins {
void register_contact_pcf(Registry& registry);
void register_contact_sfc(Registry& registry);
void register_energy_dexgraspnet(Registry& registry);
void register_energy_distance(Registry& registry);
void register_energy_joint_limits(Registry& registry);
void register_energy_penetration(Registry& registry);
void register_energy_self_penetration(Registry& registry);
void register_energy_task(Registry& registry);
}  // namespace plugins
}  // namespace dexwrench
