// The objects plugin library: where experiments get their meshes.
#include <memory>

#include "dexwrench/registry.h"
#include "object_mesh.h"
#include "object_parts.h"
#include "object_procedural.h"
#include "object_shape.h"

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
  registry.add<ObjectSource>({"object.shape", "one primitive of given dimensions: box, cylinder, sphere, capsule, torus",
                              objects::ShapeObject::keys(),
                              [](const Config& config) { return std::make_unique<objects::ShapeObject>(config); }});
  registry.add<ObjectSource>({"object.parts",
                              "a solid of posed boxes, cylinders, spheres and capsules (convex pieces for "
                              "physics; parts may be fixed surroundings)",
                              objects::PartsObject::keys(),
                              [](const Config& config) { return std::make_unique<objects::PartsObject>(config); }});
}

}  // namespace dexwrench::plugins
