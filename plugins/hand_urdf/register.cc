// The hand_urdf plugin library: hands from a URDF and a sidecar JSON.
#include <memory>

#include "dexwrench/registry.h"
#include "hand_urdf.h"

namespace dexwrench::plugins {

void register_hand_urdf(Registry& registry) {
  registry.add<HandSource>(
      {"hand.urdf", "a hand from a URDF and its sidecar JSON (spheres, fingers, palm frame, seed)",
       hands::UrdfHand::keys(),
       [](const Config& config) { return std::make_unique<hands::UrdfHand>(config); }});
}

}  // namespace dexwrench::plugins
