// Approximate convex decomposition for physics: plugin kind "decomposition".
//
// A physics engine collides convex shapes; a mug given to it as its convex hull has a
// solid cavity and a filled handle. A decomposer splits a closed mesh into convex pieces
// whose union approximates the solid (TriangleMesh::pieces), within a stated concavity:
// the largest distance from a piece's surface to the mesh.
//
//   auto decomposer = registry.create<ConvexDecomposer>({{"type", "decomposition.planes"}}, where);
//   DecompositionResult result = decomposer->decompose(mesh);
//   mesh.pieces = result.pieces;
#pragma once

#include <cstdint>
#include <vector>

#include "dexwrench/mesh.h"

namespace dexwrench {

struct DecompositionResult {
  std::vector<ConvexPiece> pieces;  // each with its hull's vertices and outward triangles
  double concavity = 0;             // largest distance from a piece's surface to the mesh (m), sampled
  double diagonal = 0;              // the mesh's bounding diagonal (m), the scale of `concavity`
  bool from_cache = false;          // read from the plugin's cache instead of computed
  double seconds = 0;               // time spent (reading the cache, or computing)
};

class ConvexDecomposer {
 public:
  static constexpr const char* kKind = "decomposition";
  virtual ~ConvexDecomposer() = default;
  // The pieces of a closed, outward-wound mesh (as an ObjectSource yields). Throws Error
  // if the mesh cannot be decomposed.
  virtual DecompositionResult decompose(const TriangleMesh& mesh) const = 0;
};

}  // namespace dexwrench
