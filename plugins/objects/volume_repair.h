// Rebuilding a mesh through a level set (OpenVDB, when the build found it): the mesh becomes
// a narrow-band signed-distance volume, whose zero level set is meshed again. The result is
// a closed, manifold surface whatever the input's non-manifold edges, self-intersections
// and overlapping parts; a coarser voxel also simplifies a heavy mesh. The only translation
// unit that includes OpenVDB's headers is volume_repair.cc.
#pragma once

#include <cstdint>

#include "dexwrench/mesh.h"

namespace dexwrench::objects {

struct VolumeRemesh {
  TriangleMesh mesh;             // closed, cleaned, outward-wound (the input's name)
  double voxel = 0;              // the voxel side used (m)
  // The two directions of the Hausdorff distance, at the vertices of each mesh (an upper
  // bound there: the distance to a triangle the volume found nearest; at most a voxel
  // diagonal above the exact distance).
  double result_to_input = 0;    // largest distance of a result vertex from the input surface
  double input_to_result = 0;    // largest distance of an input vertex from the result surface
  std::int64_t input_far = 0;    // input vertices farther than `band` from the result, inside
                                 // (faces of overlapping parts) or outside (flaps): not measured
  double band = 0;               // that band (m)
  double seconds = 0;
};

// Whether this build has OpenVDB (else volume_remesh throws).
bool volume_remesh_available();

// The level-set remesh of `mesh` (any triangles; closed up to holes smaller than a voxel)
// with cubic voxels of side `voxel` (m) and OpenVDB's surface `adaptivity` in [0, 1] (0: a
// quad per voxel face the surface crosses; more merges them where the surface is flat).
// Throws Error (prefixed by `where`) if the result is empty or not watertight.
VolumeRemesh volume_remesh(const TriangleMesh& mesh, double voxel, const std::string& where,
                           double adaptivity = 0);

// The adaptivity of the repair: a box's flat sides come back as thousands of triangles
// instead of a hundred thousand; the simplification keeps 0 (its voxel sets the count).
inline constexpr double kRepairAdaptivity = 0.05;

}  // namespace dexwrench::objects
