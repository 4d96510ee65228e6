// `object.shape`: one named primitive (box, cylinder, sphere, capsule, torus) of given
// dimensions, for task files that need a specific object (a knob, a button, a box).
#pragma once

#include <vector>

#include "dexwrench/config.h"
#include "dexwrench/object_source.h"

namespace dexwrench {
class Registry;
}

namespace dexwrench::objects {

class ShapeObject final : public ObjectSource {
 public:
  static std::vector<ConfigKey> keys();
  explicit ShapeObject(const Config& config, const Registry* registry = nullptr);
  std::vector<TriangleMesh> meshes() const override { return {mesh_}; }

 private:
  TriangleMesh mesh_;
};

}  // namespace dexwrench::objects
