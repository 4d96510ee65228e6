#include "object_procedural.h"

#include "dexwrench/error.h"
#include "object_physics.h"
#include "procedural_objects.h"

namespace dexwrench::objects {

std::vector<ConfigKey> ProceduralObjects::keys() {
  return {
      int_key("count", 49, 1, 1000, "number of objects; families cycle every 7"),
      int_key("seed", 0, 0, 1LL << 53, "random seed (the same seed gives the same meshes)"),
      number_key("min_size", 0.03, 0.001, 10.0, "smallest largest-dimension of an object, metres"),
      number_key("max_size", 0.15, 0.001, 10.0,
                 "largest largest-dimension of an object, metres (>= min_size)"),
      decomposition_key("for the torus family (the others are convex)")};
}

ProceduralObjects::ProceduralObjects(const Config& config, const Registry* registry) {
  const double min_size = config.number("min_size"), max_size = config.number("max_size");
  require(max_size >= min_size, config.where("max_size") + ": expected a number >= min_size (" +
                                    std::to_string(min_size) + "), got " +
                                    std::to_string(max_size));
  meshes_ = make_procedural_objects(static_cast<int>(config.integer("count")),
                                    static_cast<std::uint64_t>(config.integer("seed")), min_size,
                                    max_size);
  decompose_meshes(registry, config, meshes_,
                   [](const TriangleMesh& mesh) { return mesh.name.rfind("torus", 0) == 0; });
}

}  // namespace dexwrench::objects
