// Cleaning meshes as users have them (exported with texture seams, one vertex per
// triangle corner, faces duplicated or flipped, holes), so that they become the closed,
// outward-wound surfaces the rest of dexwrench needs.
#pragma once

#include <cstdint>
#include <string>

#include "dexwrench/mesh.h"

namespace dexwrench {

// The default welding tolerance, relative to the bounding-box diagonal: vertices closer
// than 1e-6 x the diagonal (0.17 um for a 17 cm mug) are one vertex. Far below any
// feature a hand can feel, above the rounding of 6-7 significant digits in text files.
inline constexpr double kWeldTolerance = 1e-6;

// What clean_mesh changed.
struct MeshCleanReport {
  std::int64_t welded_exact = 0;   // vertices merged into one at the same position
  std::int64_t welded_near = 0;    // vertices merged within the tolerance
  std::int64_t degenerate = 0;     // triangles dropped: two corners became one vertex
  std::int64_t duplicates = 0;     // triangles dropped: the same three vertices as another
  std::int64_t flipped = 0;        // triangles re-wound to agree with their neighbours
  std::int64_t components = 0;     // edge-connected pieces of surface
  std::int64_t open_edges = 0;     // edges used once (holes), after cleaning
  std::int64_t nonmanifold_edges = 0;  // edges used by three or more triangles
  double tolerance = 0;            // the absolute welding tolerance used (m or file units)
};

// Welds vertices at the same position, then those within relative_tolerance x the
// bounding diagonal (0: exact only), drops unused vertices, triangles with repeated
// corners and repeated triangles, winds every component consistently where its edges
// are manifold and outward (a component inside another, a cavity, inward). Never
// throws for a valid (check_mesh) mesh.
MeshCleanReport clean_mesh(TriangleMesh& mesh, double relative_tolerance = kWeldTolerance);

// Closes each hole (a loop of edges used once) with a fan of triangles around the loop's
// centroid, wound to agree with the surface. Returns the number of holes closed; holes
// that touch at a vertex are split there into simple loops, each closed on its own; a
// boundary with a dead end (non-manifold) is left open. The largest distance of a
// new triangle from the input surface is at most the hole's radius; `max_patch_distance`
// (if non-null) receives the largest distance of a patch's centroid from the loop, the
// patch's deviation from the input (the input has no surface there).
std::int64_t fill_holes(TriangleMesh& mesh, double* max_patch_distance = nullptr);

// load_mesh (mesh.h), which always cleans with kWeldTolerance, telling what it changed.
TriangleMesh load_mesh(const std::string& path, MeshCleanReport* report);

// One line for the user: "welded 404 vertices at seams, dropped 2 duplicate triangles, ...".
// Empty when nothing changed.
std::string describe(const MeshCleanReport& report);

}  // namespace dexwrench
