// Objects for experiments: a plugin of kind "object" yields one or more meshes
// (`object.mesh` reads a user's file; `object.procedural` generates a seeded set).
#pragma once

#include <cstdint>
#include <vector>

#include "dexwrench/mesh.h"

namespace dexwrench {

class ObjectSource {
 public:
  static constexpr const char* kKind = "object";
  virtual ~ObjectSource() = default;
  // The meshes, each closed, oriented outward and named.
  virtual std::vector<TriangleMesh> meshes() const = 0;
  // How many meshes there are, and one of them: a set of thousands (a dataset) need not
  // be held at once, so a source that makes its meshes may make one on demand.
  virtual std::int64_t count() const { return static_cast<std::int64_t>(meshes().size()); }
  virtual TriangleMesh mesh(std::int64_t index) const { return meshes().at(static_cast<std::size_t>(index)); }
};

}  // namespace dexwrench
