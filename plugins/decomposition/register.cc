// The decomposition plugin library: convex pieces of object meshes for physics.
#include <memory>

#include "dexwrench/registry.h"
#include "plane_split.h"

namespace dexwrench::plugins {

void register_decomposition(Registry& registry) {
  // The registry outlives every plugin it creates; the decomposer asks it for geometry.bvh.
  const Registry* r = &registry;
  registry.add<ConvexDecomposer>(
      {"decomposition.planes",
       "approximate convex decomposition by recursive plane cuts (else a clustering of the triangles where the cuts miss the target), cached per mesh (for evaluator.mujoco and mjcf)",
       decomposition::PlaneSplit::keys(),
       [r](const Config& config) { return std::make_unique<decomposition::PlaneSplit>(config, *r); }});
}

}  // namespace dexwrench::plugins
