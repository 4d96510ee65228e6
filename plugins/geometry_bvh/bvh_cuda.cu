// The CUDA kernels of geometry.bvh: one thread per point runs the same traversal and
// surface arithmetic as the CPU path (bvh_kernels.h), in float.
#include <cuda_runtime.h>

#include "dexwrench/cuda_check.cuh"

#include <algorithm>

#include "bvh_launch.h"

namespace dexwrench::geometry {
namespace {

constexpr int kThreads = 128;

unsigned blocks_for(std::int64_t N) {
  // Grid-stride loops below: a bounded grid covers any N.
  const std::int64_t blocks = (N + kThreads - 1) / kThreads;
  return static_cast<unsigned>(std::min<std::int64_t>(blocks, std::int64_t{1} << 20));
}

__global__ void bvh_query_kernel(BvhView<float> bvh, const float* __restrict__ x,  // [N][3]
                                 std::int64_t N, DeviceSurfaceQuery out, bool derivatives) {
  const std::int64_t stride = static_cast<std::int64_t>(gridDim.x) * blockDim.x;
  for (std::int64_t i = static_cast<std::int64_t>(blockIdx.x) * blockDim.x + threadIdx.x; i < N;
       i += stride) {
    bvh_query_point(bvh, x + 3 * i, out.closest + 3 * i, out.normal + 3 * i, out.distance + i,
                    derivatives ? out.dclosest_dx + 9 * i : static_cast<float*>(nullptr),
                    derivatives ? out.dnormal_dx + 9 * i : static_cast<float*>(nullptr));
  }
}

__global__ void bvh_signed_distance_kernel(BvhView<float> bvh,
                                           const float* __restrict__ x,  // [N][3]
                                           std::int64_t N,
                                           float* __restrict__ distance,   // [N]
                                           float* __restrict__ gradient,   // [N][3] or null
                                           float horizon) {
  const std::int64_t stride = static_cast<std::int64_t>(gridDim.x) * blockDim.x;
  for (std::int64_t i = static_cast<std::int64_t>(blockIdx.x) * blockDim.x + threadIdx.x; i < N;
       i += stride) {
    bvh_signed_distance_point(bvh, x + 3 * i, distance + i,
                              gradient ? gradient + 3 * i : static_cast<float*>(nullptr), horizon);
  }
}

// The same, each point on its pose's object.
__global__ void bvh_set_query_kernel(BvhSetView set, const float* __restrict__ x, std::int64_t N,
                                     DeviceSurfaceQuery out, bool derivatives) {
  const std::int64_t stride = static_cast<std::int64_t>(gridDim.x) * blockDim.x;
  for (std::int64_t i = static_cast<std::int64_t>(blockIdx.x) * blockDim.x + threadIdx.x; i < N;
       i += stride) {
    const BvhView<float>& bvh = set.views[object_of_point(i, set.points_per_pose, set.poses, set.pose_object)];
    bvh_query_point(bvh, x + 3 * i, out.closest + 3 * i, out.normal + 3 * i, out.distance + i,
                    derivatives ? out.dclosest_dx + 9 * i : static_cast<float*>(nullptr),
                    derivatives ? out.dnormal_dx + 9 * i : static_cast<float*>(nullptr));
  }
}

__global__ void bvh_set_signed_distance_kernel(BvhSetView set, const float* __restrict__ x, std::int64_t N,
                                               float* __restrict__ distance, float* __restrict__ gradient,
                                               float horizon) {
  const std::int64_t stride = static_cast<std::int64_t>(gridDim.x) * blockDim.x;
  for (std::int64_t i = static_cast<std::int64_t>(blockIdx.x) * blockDim.x + threadIdx.x; i < N;
       i += stride) {
    const BvhView<float>& bvh = set.views[object_of_point(i, set.points_per_pose, set.poses, set.pose_object)];
    bvh_signed_distance_point(bvh, x + 3 * i, distance + i, gradient ? gradient + 3 * i : static_cast<float*>(nullptr),
                              horizon);
  }
}

__global__ void bvh_grid_kernel(BvhView<float> bvh, GridView<double> layout, float* __restrict__ values) {
  const std::int64_t nyz = layout.dims[1] * layout.dims[2], count = layout.dims[0] * nyz;
  const std::int64_t stride = static_cast<std::int64_t>(gridDim.x) * blockDim.x;
  for (std::int64_t index = static_cast<std::int64_t>(blockIdx.x) * blockDim.x + threadIdx.x; index < count;
       index += stride) {
    const std::int64_t node[3] = {index / nyz, (index / layout.dims[2]) % layout.dims[1], index % layout.dims[2]};
    float x[3], closest[3], normal[3];
    for (int k = 0; k < 3; ++k) x[k] = static_cast<float>(layout.origin[k] + layout.h * static_cast<double>(node[k]));
    bvh_query_point(bvh, x, closest, normal, values + index, static_cast<float*>(nullptr), static_cast<float*>(nullptr));
  }
}

}  // namespace

void launch_bvh_grid(const BvhView<float>& bvh, const GridView<double>& layout, float* values, void* stream) {
  const std::int64_t count = layout.dims[0] * layout.dims[1] * layout.dims[2];
  if (count <= 0) return;
  BvhView<float> exact = bvh;
  exact.grid = {};  // the nodes are what the grid is made of
  bvh_grid_kernel<<<blocks_for(count), kThreads, 0, static_cast<cudaStream_t>(stream)>>>(exact, layout, values);
  check_launch("geometry.bvh: grid kernel launch");
}

void launch_bvh_set_query(const BvhSetView& set, const float* x, std::int64_t N, const DeviceSurfaceQuery& out,
                          bool derivatives, void* stream) {
  if (N <= 0) return;
  const bool jacobians = derivatives && out.dclosest_dx != nullptr && out.dnormal_dx != nullptr;
  bvh_set_query_kernel<<<blocks_for(N), kThreads, 0, static_cast<cudaStream_t>(stream)>>>(set, x, N, out, jacobians);
  check_launch("geometry.bvh: query kernel (several objects)");
}

void launch_bvh_set_signed_distance(const BvhSetView& set, const float* x, std::int64_t N, float* distance,
                                    float* gradient, float horizon, void* stream) {
  if (N <= 0) return;
  bvh_set_signed_distance_kernel<<<blocks_for(N), kThreads, 0, static_cast<cudaStream_t>(stream)>>>(
      set, x, N, distance, gradient, horizon);
  check_launch("geometry.bvh: signed distance kernel (several objects)");
}

void launch_bvh_query(const BvhView<float>& bvh, const float* x, std::int64_t N,
                      const DeviceSurfaceQuery& out, bool derivatives, void* stream) {
  if (N <= 0) return;
  const bool jacobians = derivatives && out.dclosest_dx != nullptr && out.dnormal_dx != nullptr;
  bvh_query_kernel<<<blocks_for(N), kThreads, 0, static_cast<cudaStream_t>(stream)>>>(
      bvh, x, N, out, jacobians);
  check_launch("geometry.bvh: query kernel");
}

void launch_bvh_signed_distance(const BvhView<float>& bvh, const float* x, std::int64_t N,
                                float* distance, float* gradient, float horizon, void* stream) {
  if (N <= 0) return;
  bvh_signed_distance_kernel<<<blocks_for(N), kThreads, 0, static_cast<cudaStream_t>(stream)>>>(
      bvh, x, N, distance, gradient, horizon);
  check_launch("geometry.bvh: signed distance kernel");
}

}  // namespace dexwrench::geometry
