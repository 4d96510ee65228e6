// Self-intersections of a triangle mesh: pairs of triangles with no vertex in common whose
// interiors cross (overlapping parts modelled apart, a surface folded through itself). A
// closed mesh that crosses itself has no consistent inside: the volume repair (OpenVDB,
// volume_repair.h) rebuilds it as one surface.
#pragma once

#include <cstdint>

#include "dexwrench/mesh.h"

namespace dexwrench::objects {

// Number of crossing triangle pairs, counted up to `limit` (the search stops there).
// Triangles that share a vertex, and triangles that only touch (within 1e-9 of the
// bounding diagonal) or are coplanar, do not count.
std::int64_t count_self_intersections(const TriangleMesh& mesh, std::int64_t limit = 1000000);

}  // namespace dexwrench::objects
