// `object.set`: a set of meshes for synthesis and dataset jobs: a folder of mesh files, or
// a manifest listing each mesh with its own scale or size; optionally each at several
// sizes (as DexGraspNet samples scales of normalized objects).
//
//   {"type": "object.set", "path": "objects/", "sizes": [0.06, 0.1, 0.15]}
//   {"type": "object.set", "path": "set.json"}   // {"meshes": [{"path": "mug.obj", "scale": 0.01}, ...]}
#pragma once

#include <vector>

#include "dexwrench/config.h"
#include "dexwrench/object_source.h"

namespace dexwrench {
class Registry;
}

namespace dexwrench::objects {

class MeshSet final : public ObjectSource {
 public:
  static std::vector<ConfigKey> keys();
  explicit MeshSet(const Config& config, const Registry* registry = nullptr);
  std::vector<TriangleMesh> meshes() const override { return meshes_; }
  std::int64_t count() const override { return static_cast<std::int64_t>(meshes_.size()); }
  TriangleMesh mesh(std::int64_t index) const override { return meshes_.at(static_cast<std::size_t>(index)); }

 private:
  std::vector<TriangleMesh> meshes_;
};

}  // namespace dexwrench::objects
