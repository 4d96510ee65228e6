// The closest-triangle search of geometry.bvh, written once for both backends
// (__host__ __device__, T = double on the CPU, float in the CUDA kernels): a
// depth-first traversal of a flat binary tree of axis-aligned boxes, nearest child
// first, pruning every box farther than the best triangle so far, then the shared
// surface arithmetic of dexwrench/surface_kernels.h.
//
//   BvhView<double> bvh = object.host_view();
//   bvh_query_point(bvh, x, p, n, &d, dp, dn);           // dp, dn nullable
//   bvh_signed_distance_point(bvh, x, &d, gradient);     // the grid where it reaches
#pragma once

#include <cmath>
#include <cstdint>

#include "dexwrench/math.h"
#include "dexwrench/surface_kernels.h"

namespace dexwrench::geometry {

// One node of the tree, 32 bytes. Bounds are float, rounded outward from the double
// bounds of the node's triangles, so they contain them in both precisions.
struct BvhNode {
  float lower[3];
  std::int32_t first;  // leaf: first triangle slot; inner: left child (the right is first + 1)
  float upper[3];
  std::int32_t count;  // leaf: its triangles (1..kBvhLeafSize); inner: 0
};

constexpr int kBvhLeafSize = 4;
constexpr int kBvhStackSize = 64;  // the builder keeps the depth below it
constexpr int kBvhMaxDepth = kBvhStackSize - 2;

// The search structure of one mesh as plain pointers (host or device memory).
template <class T>
struct BvhView {
  const BvhNode* nodes = nullptr;  // [nodes], root at 0
  // Triangles by slot (leaf order), coordinates relative to `centre` (0 on the CPU; the
  // bounding-box centre for float, so that float keeps its precision off the origin).
  SurfaceView<T> surface;
  T centre[3] = {0, 0, 0};
  // Box tests grow every box by slack * max(scale, |x|_inf): a triangle is never culled
  // by rounding (scale = the largest |coordinate| of the mesh).
  T slack = 0;
  T scale = 0;
  GridView<T> grid;  // signed-distance grid of signed_distance; values == nullptr: none
};

// The object of point i in a multi-object batch (ObjectSetCuda's layout).
DW_HD std::int32_t object_of_point(std::int64_t i, int points_per_pose, std::int64_t poses,
                                   const std::int32_t* pose_object) {
  return pose_object[(i / points_per_pose) % poses];
}

template <class T>
DW_HD bool finite_of(T v) {
  return v - v == T(0);  // false for infinities and NaN
}

template <class T>
DW_HD T abs_of(T v) {
  return v < T(0) ? -v : v;
}

// Squared distance from x to a node's box grown by `pad` (0 inside).
template <class T>
DW_HD T box_distance2(const BvhNode& node, Vec3<T> x, T pad) {
  const T xs[3] = {x.x, x.y, x.z};
  T d2 = 0;
  for (int k = 0; k < 3; ++k) {
    const T below = static_cast<T>(node.lower[k]) - pad - xs[k];
    const T above = xs[k] - static_cast<T>(node.upper[k]) - pad;
    const T gap = max_of(max_of(below, above), T(0));
    d2 += gap * gap;
  }
  return d2;
}

// About the rounding error of a squared distance d2 computed in T from coordinates of size
// `magnitude` (each difference coordinate carries about eps * magnitude).
template <class T>
DW_HD T d2_rounding(T d2, T magnitude) {
  const T eps = sizeof(T) == sizeof(float) ? T(1.2e-7) : T(2.3e-16);
  return T(8) * eps * (d2 + magnitude * std::sqrt(d2));
}

// Whether `hit` beats `best` (found == false: there is none yet). Near a shared edge, the
// foot of x inside one triangle's face and the edge point of its neighbour are within
// rounding of each other's distance in float32 (points up to sqrt(2 d tol), about 10 µm
// apart at d = 1 cm), so the plain comparison picks either, with different normals and
// Jacobians. Within rounding the face's foot wins: it is the exact answer there (outside a
// convex mesh a face's foot always is), and what the double path finds.
template <class T>
DW_HD bool beats(const ClosestOnTriangle<T>& hit, const ClosestOnTriangle<T>& best, bool found, T magnitude) {
  const bool face = hit.feature == Feature::kFace, best_face = found && best.feature == Feature::kFace;
  if (face == best_face) return hit.d2 < best.d2;
  const T tol = d2_rounding(hit.d2, magnitude);
  return face ? hit.d2 < best.d2 + tol : hit.d2 < best.d2 - tol;
}

// Closest triangle slot of x (mesh frame) and, in `best`, the closest point on it
// relative to bvh.centre. -1 (best->d2 infinite) only for a non-finite x.
template <class T>
DW_HD std::int64_t bvh_closest(const BvhView<T>& bvh, Vec3<T> x, ClosestOnTriangle<T>* best) {
  const Vec3<T> xc = x - load3(bvh.centre);
  const T magnitude =
      max_of(bvh.scale, max_of(abs_of(x.x), max_of(abs_of(x.y), abs_of(x.z))));
  const T pad = bvh.slack * magnitude;
  best->d2 = static_cast<T>(INFINITY);
  std::int64_t best_slot = -1;
  // Boxes and planes farther than `reach` cannot hold a winner: the best's d2, plus the
  // rounding margin within which a face's foot still beats a best that is not one.
  T reach = best->d2;

  // Stack of nodes still to visit, with their box distances.
  std::int32_t stack_node[kBvhStackSize];
  T stack_d2[kBvhStackSize];
  int top = 0;
  stack_node[0] = 0;
  stack_d2[0] = box_distance2(bvh.nodes[0], x, pad);
  top = 1;
  while (top > 0) {
    --top;
    if (!(stack_d2[top] < reach)) continue;  // farther than the best: prune
    const BvhNode node = bvh.nodes[stack_node[top]];

    // A leaf: try its triangles.
    if (node.count > 0) {
      for (int k = 0; k < node.count; ++k) {
        const std::int64_t slot = node.first + k;
        // The distance to the triangle's plane bounds the distance to the triangle
        // from below (0 for zero-area triangles, whose normal is 0).
        const T plane = dot(load3(bvh.surface.face_normals + 3 * slot),
                            xc - load3(bvh.surface.corners + 9 * slot));
        if (plane * plane * (T(1) - bvh.slack) > reach) continue;
        const ClosestOnTriangle<T> hit = closest_on(bvh.surface, slot, xc);
        if (beats(hit, *best, best_slot >= 0, magnitude)) {
          *best = hit;
          best_slot = slot;
          reach = hit.feature == Feature::kFace ? hit.d2 : hit.d2 + d2_rounding(hit.d2, magnitude);
        }
      }
      continue;
    }

    // An inner node: push the farther child first, so that the nearer is searched
    // first. Branch-free: both slots are written, `top` advances past those nearer
    // than the best (the builder keeps depth <= kBvhMaxDepth, so top + 1 < kBvhStackSize).
    const std::int32_t left = node.first, right = node.first + 1;
    const T d_left = box_distance2(bvh.nodes[left], x, pad);
    const T d_right = box_distance2(bvh.nodes[right], x, pad);
    const bool left_first = d_left <= d_right;
    const std::int32_t near_node = left_first ? left : right, far_node = left_first ? right : left;
    const T d_near = left_first ? d_left : d_right, d_far = left_first ? d_right : d_left;
    stack_node[top] = far_node;
    stack_d2[top] = d_far;
    top += d_far < reach ? 1 : 0;
    stack_node[top] = near_node;
    stack_d2[top] = d_near;
    top += d_near < reach ? 1 : 0;
  }
  return best_slot;
}

// The SurfacePoint of x [3]: closest [3], normal [3], distance [1], and dp/dx, dn/dx
// [9] when both are non-null. A non-finite x gives NaN in every output.
template <class T>
DW_HD void bvh_query_point(const BvhView<T>& bvh, const T* x, T* closest, T* normal, T* distance,
                           T* dp, T* dn) {
  const Vec3<T> xv = load3(x);
  ClosestOnTriangle<T> hit;
  const std::int64_t slot =
      finite_of(xv.x) && finite_of(xv.y) && finite_of(xv.z) ? bvh_closest(bvh, xv, &hit) : -1;
  if (slot < 0) {
    const T nan = static_cast<T>(NAN);
    for (int k = 0; k < 3; ++k) closest[k] = normal[k] = nan;
    *distance = nan;
    if (dp != nullptr && dn != nullptr) {
      for (int k = 0; k < 9; ++k) dp[k] = dn[k] = nan;
    }
    return;
  }
  evaluate_surface_point(bvh.surface, xv - load3(bvh.centre), slot, hit, closest, normal,
                         distance, dp, dn);
  for (int k = 0; k < 3; ++k) closest[k] += bvh.centre[k];
}

// Signed distance of x [3] and, when non-null, its gradient [3]: the grid's trilinear
// sample where x is inside the grid, else the distance to the mesh's box where that is at
// least `horizon` (ObjectGeometry::signed_distance), else the exact distance with gradient -n.
template <class T>
DW_HD void bvh_signed_distance_point(const BvhView<T>& bvh, const T* x, T* distance, T* gradient,
                                     T horizon = static_cast<T>(INFINITY)) {
  if (bvh.grid.values != nullptr && grid_sample(bvh.grid, x, distance, gradient)) return;
  if (horizon < static_cast<T>(INFINITY)) {
    const BvhNode& root = bvh.nodes[0];  // the box of every triangle
    const T lower[3] = {T(root.lower[0]), T(root.lower[1]), T(root.lower[2])};
    const T upper[3] = {T(root.upper[0]), T(root.upper[1]), T(root.upper[2])};
    const T magnitude = max_of(bvh.scale, max_of(abs_of(x[0]), max_of(abs_of(x[1]), abs_of(x[2]))));
    if (beyond_box(lower, upper, x, horizon, bvh.slack * magnitude, distance, gradient)) return;
  }
  T closest[3], normal[3];
  bvh_query_point(bvh, x, closest, normal, distance, static_cast<T*>(nullptr),
                  static_cast<T*>(nullptr));
  if (gradient == nullptr) return;
  for (int k = 0; k < 3; ++k) gradient[k] = -normal[k];
}

}  // namespace dexwrench::geometry
