// The tree of geometry.bvh, built once per mesh on the CPU: a binary tree of
// axis-aligned boxes over the triangles, split by the surface-area heuristic over
// 16 bins of triangle centroids along each axis, leaves of at most kBvhLeafSize
// triangles, stored as a flat array (children adjacent) for both backends.
#pragma once

#include <cstdint>
#include <vector>

#include "bvh_kernels.h"

namespace dexwrench::geometry {

struct BvhTree {
  std::vector<BvhNode> nodes;        // root at 0
  std::vector<std::int64_t> order;   // [T]: the triangle at each slot (leaves index slots)
  int depth = 0;                     // levels below the root (<= kBvhMaxDepth)
};

// The tree of T triangles with corners [T][3][3]. Throws Error for T == 0.
BvhTree build_bvh(const double* corners, std::int64_t T);

}  // namespace dexwrench::geometry
