#include "object_physics.h"

#include <cstdio>
#include <nlohmann/json.hpp>

#include "dexwrench/decomposition.h"
#include "dexwrench/registry.h"

namespace dexwrench::objects {

ConfigKey decomposition_key(const std::string& when) {
  return json_key("decomposition",
                  "convex pieces for physics (evaluator.mujoco, mjcf): a decomposition block, default "
                  "{\"type\": \"decomposition.planes\"} " + when + "; false: the convex hull");
}

void decompose_meshes(const Registry* registry, const Config& config, std::vector<TriangleMesh>& meshes,
                      const std::function<bool(const TriangleMesh&)>& needs, bool quiet) {
  if (registry == nullptr) return;
  nlohmann::json block = config.json("decomposition");
  if (block.is_boolean() && !block.get<bool>()) return;
  const bool by_default = block.is_null() || (block.is_boolean() && block.get<bool>());
  if (by_default) block = {{"type", "decomposition.planes"}};
  const std::string where = config.where("decomposition");
  // A build without the plugin (CPU plugins left out) still loads objects; physics then
  // sees hulls, and says so. A block the user wrote must find its plugin.
  if (by_default && registry->find("decomposition.planes") == nullptr) {
    bool any = false;
    for (const TriangleMesh& mesh : meshes) any = any || needs(mesh);
    if (any && !quiet)
      std::fprintf(stderr, "%s: no decomposition.planes plugin loaded: physics sees each mesh's convex hull\n",
                   where.c_str());
    return;
  }
  std::unique_ptr<ConvexDecomposer> decomposer;
  for (TriangleMesh& mesh : meshes) {
    if (!needs(mesh)) continue;
    if (!decomposer) decomposer = registry->create<ConvexDecomposer>(block, where);
    // Heavy meshes take a while the first time: say what is going on.
    if (!quiet && mesh.triangle_count() >= 100000)
      std::fprintf(stderr, "%s: convex pieces of %lld triangles for physics (cached once done; \"decomposition\": false skips it)...\n",
                   mesh.name.c_str(), static_cast<long long>(mesh.triangle_count()));
    const DecompositionResult result = decomposer->decompose(mesh);
    mesh.pieces = result.pieces;
    if (!quiet) {
      std::fprintf(stderr, "%s: %zu convex pieces for physics, concavity %.2f mm (%.2f %% of the diagonal), %s %.2f s\n",
                   mesh.name.c_str(), result.pieces.size(), 1e3 * result.concavity,
                   100 * result.concavity / result.diagonal, result.from_cache ? "from the cache in" : "computed in",
                   result.seconds);
    }
  }
}

}  // namespace dexwrench::objects
