// The objects plugin library: where experiments get their meshes.
#include <memory>

#include "dexwrench/registry.h"
#include "object_mesh.h"
#include "object_procedural.h"

namespace dexwrench::plugins {

void register_objects(Registry& registry) {
  registry.add<ObjectSource>(
      {"object.mesh", "one closed mesh from an OBJ, STL or PLY file", objects::MeshObject::keys(),
       [](const Config& config) { return std::make_unique<objects::MeshObject>(config); }});
  registry.add<ObjectSource>({"object.procedural",
                              "a seeded set of boxes, cylinders, spheres, capsules, superquadrics, "
                              "rings and polytopes standing in for the 49 YCB objects",
                              objects::ProceduralObjects::keys(), [](const Config& config) {
                                return std::make_unique<objects::ProceduralObjects>(config);
                              }});
}

}  // namespace dexwrench::plugins
