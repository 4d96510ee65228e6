// The CUDA launchers of geometry.bvh (bvh_cuda.cu; in builds without CUDA, stubs in
// bvh_geometry.cc that throw Error). One thread per point; they only queue a kernel on
// `stream` (a cudaStream_t): nothing is allocated or synchronized, so a CUDA graph may
// capture them. `bvh` points into device memory (BvhGeometry::prepare_cuda).
#pragma once

#include <cstdint>

#include "bvh_kernels.h"
#include "dexwrench/device.h"

namespace dexwrench::geometry {

// x [N][3] -> out.closest [N][3], out.normal [N][3], out.distance [N], and, when
// `derivatives`, out.dclosest_dx [N][9] and out.dnormal_dx [N][9].
void launch_bvh_query(const BvhView<float>& bvh, const float* x, std::int64_t N,
                      const DeviceSurfaceQuery& out, bool derivatives, void* stream);
// x [N][3] -> distance [N] and, when non-null, gradient [N][3] (the grid where it reaches;
// the box distance beyond `horizon`).
void launch_bvh_signed_distance(const BvhView<float>& bvh, const float* x, std::int64_t N,
                                float* distance, float* gradient, float horizon, void* stream);

// The signed distance at every node of `layout` (origin, spacing, dims; its values are not
// read) into values [node count] (device memory), z fastest: the exact float query.
void launch_bvh_grid(const BvhView<float>& bvh, const GridView<double>& layout, float* values, void* stream);

// Several objects in one launch: point i is queried on views[object_of_point(i, ...)]
// (views and pose_object [poses] in device memory).
struct BvhSetView {
  const BvhView<float>* views = nullptr;
  const std::int32_t* pose_object = nullptr;
  std::int64_t poses = 0;
  int points_per_pose = 1;
};
void launch_bvh_set_query(const BvhSetView& set, const float* x, std::int64_t N, const DeviceSurfaceQuery& out,
                          bool derivatives, void* stream);
void launch_bvh_set_signed_distance(const BvhSetView& set, const float* x, std::int64_t N, float* distance,
                                    float* gradient, float horizon, void* stream);

}  // namespace dexwrench::geometry
