// Convex pieces for physics on the objects of this library: the `decomposition` key of
// object.mesh, object.procedural, object.shape and object.set, and where it leads (a
// plugin of kind "decomposition", through the registry).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "dexwrench/config.h"
#include "dexwrench/mesh.h"

namespace dexwrench {
class Registry;
}

namespace dexwrench::objects {

// The key: a decomposition block (default {"type": "decomposition.planes"}), or false for
// none (the mesh's convex hull in physics).
ConfigKey decomposition_key(const std::string& when);

// Fills `pieces` of each mesh for which `needs(mesh)` is true, with the block of
// `config`'s "decomposition" key; a no-op without a registry (objects built outside a
// pipeline) or with false. Prints one line per mesh on stderr unless `quiet`.
void decompose_meshes(const Registry* registry, const Config& config, std::vector<TriangleMesh>& meshes,
                      const std::function<bool(const TriangleMesh&)>& needs, bool quiet = false);

}  // namespace dexwrench::objects
