// `object.mesh`: one closed mesh read from an OBJ, STL or PLY file (or, with assimp, glTF,
// COLLADA, 3DS, FBX, ...: mesh_import.h), cleaned, scaled and,
// for physics, split into convex pieces.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dexwrench/config.h"
#include "dexwrench/object_source.h"

namespace dexwrench {
class Registry;
}

namespace dexwrench::objects {

struct MeshLoadOptions {
  double scale = 1;     // file units -> metres
  double size = 0;      // > 0: scale uniformly so that the largest bounding-box side is this (m)
  bool center = false;  // bounding-box centre to the origin
  bool repair = true;   // close holes; rebuild non-manifold or self-crossing meshes (volume_repair.h)
  bool quiet = false;   // no notes on stderr
  double repair_voxel = 0.004;         // the volume repair's voxel, relative to the bounding diagonal
  std::int64_t max_triangles = 200000;  // heavier meshes are simplified (0: never)
};

// The keys scale, size, center (default `center`), repair, quiet and decomposition, shared by
// object.mesh and object.set, and the options they give.
std::vector<ConfigKey> mesh_load_keys(bool center);
MeshLoadOptions mesh_load_options(const Config& config);

class MeshObject final : public ObjectSource {
 public:
  // path (required), scale, size, center, repair, decomposition (see README.md).
  static std::vector<ConfigKey> keys();
  // Loads and checks the file now, so a bad file fails at construction. With a registry
  // the mesh also gets its convex pieces (the decomposition key).
  explicit MeshObject(const Config& config, const Registry* registry = nullptr);
  std::vector<TriangleMesh> meshes() const override { return {mesh_}; }

 private:
  TriangleMesh mesh_;
};

// What MeshObject does, without a Config and without the pieces: loads `path` (welding
// and cleaning, mesh_clean.h), scales it (scale, or size), optionally recentres it,
// warns on stderr when it is implausibly large or small for a hand, closes its holes and
// rebuilds it through a level set where it has non-manifold edges, holes the filling
// cannot close or crossing triangles (repair), simplifies it above max_triangles, winds
// it outward and throws Error naming the file unless it is watertight.
TriangleMesh load_object_mesh(const std::string& path, const MeshLoadOptions& options);
TriangleMesh load_object_mesh(const std::string& path, double scale, bool center);

// Edges not shared by exactly two oppositely wound triangles (0 for a watertight mesh).
std::int64_t count_open_edges(const TriangleMesh& mesh);

// The largest side of the axis-aligned bounding box.
double largest_side(const TriangleMesh& mesh);

// A warning for a mesh whose largest side (m) is implausible for a hand to grasp (below
// 5 mm or above 0.5 m), naming the likely unit mistake; "" when plausible.
std::string size_warning(double largest_side_m);

}  // namespace dexwrench::objects
