// The objects plugin library: where experiments get their meshes.
#include <memory>

#include "dexwrench/registry.h"
#include "object_mesh.h"
#include "object_parts.h"
#include "object_procedural.h"
#include "object_set.h"
#include "object_shape.h"

namespace dexwrench::plugins {

void register_objects(Registry& registry) {
  // Objects ask the registry (which outlives them) for their decomposition plugin.
  const Registry* r = &registry;
  registry.add<ObjectSource>(
      {"object.mesh", "one closed mesh from an OBJ, STL or PLY file (welded, repaired, scaled; convex pieces for physics)", objects::MeshObject::keys(),
       [r](const Config& config) { return std::make_unique<objects::MeshObject>(config, r); }});
  registry.add<ObjectSource>({"object.set",
                              "meshes from a folder or a manifest, each with its scale or size (optionally at "
                              "several sizes), for synthesis and dataset jobs",
                              objects::MeshSet::keys(),
                              [r](const Config& config) { return std::make_unique<objects::MeshSet>(config, r); }});
  registry.add<ObjectSource>({"object.procedural",
                              "a seeded set of boxes, cylinders, spheres, capsules, superquadrics, "
                              "rings and polytopes standing in for the 49 YCB objects",
                              objects::ProceduralObjects::keys(), [r](const Config& config) {
                                return std::make_unique<objects::ProceduralObjects>(config, r);
                              }});
  registry.add<ObjectSource>({"object.shape", "one primitive of given dimensions: box, cylinder, sphere, capsule, torus",
                              objects::ShapeObject::keys(),
                              [r](const Config& config) { return std::make_unique<objects::ShapeObject>(config, r); }});
  registry.add<ObjectSource>({"object.parts",
                              "a solid of posed boxes, cylinders, spheres and capsules (convex pieces for "
                              "physics; parts may be fixed surroundings)",
                              objects::PartsObject::keys(),
                              [](const Config& config) { return std::make_unique<objects::PartsObject>(config); }});
}

}  // namespace dexwrench::plugins
