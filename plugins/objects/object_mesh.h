// `object.mesh`: one closed mesh read from an OBJ, STL or PLY file.
#pragma once

#include <string>
#include <vector>

#include "dexwrench/config.h"
#include "dexwrench/object_source.h"

namespace dexwrench::objects {

class MeshObject final : public ObjectSource {
 public:
  // path (required), scale (> 0, default 1), center (default false).
  static std::vector<ConfigKey> keys();
  // Loads and checks the file now, so a bad file fails at construction.
  explicit MeshObject(const Config& config);
  std::vector<TriangleMesh> meshes() const override { return {mesh_}; }

 private:
  TriangleMesh mesh_;
};

// What MeshObject does, without a Config: loads `path`, multiplies coordinates by
// `scale`, optionally moves the bounding-box centre to the origin, winds the
// triangles outward and throws Error naming the file unless the mesh is watertight.
TriangleMesh load_object_mesh(const std::string& path, double scale, bool center);

// Edges not shared by exactly two oppositely wound triangles (0 for a watertight mesh).
std::int64_t count_open_edges(const TriangleMesh& mesh);

}  // namespace dexwrench::objects
