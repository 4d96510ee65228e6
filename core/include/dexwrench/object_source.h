// Objects for experiments: a plugin of kind "object" yields one or more meshes
// (`object.mesh` reads a user's file; `object.procedural` generates a seeded set).
#pragma once

#include <vector>

#include "dexwrench/mesh.h"

namespace dexwrench {

class ObjectSource {
 public:
  static constexpr const char* kKind = "object";
  virtual ~ObjectSource() = default;
  // The meshes, each closed, oriented outward and named.
  virtual std::vector<TriangleMesh> meshes() const = 0;
};

}  // namespace dexwrench
