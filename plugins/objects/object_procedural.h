// `object.procedural`: a seeded, varied set of closed shapes standing in for the
// 49 YCB objects (see procedural_objects.h for the shapes).
#pragma once

#include <vector>

#include "dexwrench/config.h"
#include "dexwrench/object_source.h"

namespace dexwrench {
class Registry;
}

namespace dexwrench::objects {

class ProceduralObjects final : public ObjectSource {
 public:
  // count (1..1000, default 49), seed (default 0), min_size / max_size (metres).
  static std::vector<ConfigKey> keys();
  explicit ProceduralObjects(const Config& config, const Registry* registry = nullptr);
  std::vector<TriangleMesh> meshes() const override { return meshes_; }

 private:
  std::vector<TriangleMesh> meshes_;
};

}  // namespace dexwrench::objects
