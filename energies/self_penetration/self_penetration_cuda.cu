// CUDA launcher of energy.self_penetration: one block per pose. The pose's sphere
// centres are staged in shared memory; threads run over the pairs for the cost (summed by
// a fixed-order tree reduction: deterministic), then over the spheres, each adding its
// own gradient from its pair list (every pair's arithmetic is the shared pair_overlap).
#include <cuda_runtime.h>

#include "dexwrench/cuda_check.cuh"
#include "dexwrench/device.h"
#include "self_penetration_kernels.cuh"

namespace dexwrench::self_penetration {
namespace {

constexpr int kThreads = 128;  // a power of two (tree reduction)

__global__ void self_penetration_kernel(CudaArgs a) {
  extern __shared__ float centres[];  // [S][3] of this pose
  __shared__ float partial[kThreads];
  const std::int64_t b = blockIdx.x;
  const int S = a.spheres;
  const float* c = a.centres + 3 * S * b;
  for (int i = threadIdx.x; i < 3 * S; i += blockDim.x) centres[i] = c[i];
  __syncthreads();

  // Cost: each thread sums pairs tid, tid + blockDim, ...; then the block sums.
  float e = 0;
  for (int k = threadIdx.x; k < a.pairs; k += blockDim.x) {
    float d[3], len = 0;
    if (pair_overlap(centres + 3 * a.first[k], centres + 3 * a.second[k], a.reach[k], d, len))
      e += a.reach[k] - len;
  }
  partial[threadIdx.x] = e;
  __syncthreads();
  for (int stride = blockDim.x / 2; stride > 0; stride /= 2) {
    if (threadIdx.x < stride) partial[threadIdx.x] += partial[threadIdx.x + stride];
    __syncthreads();
  }
  if (threadIdx.x == 0) a.cost[b] = partial[0];
  if (a.gc == nullptr) return;

  // Gradient: sphere s gets -d/|d| from the pairs where it is first, +d/|d| where second.
  for (int s = threadIdx.x; s < S; s += blockDim.x) {
    float g[3] = {0, 0, 0};
    for (int q = a.pair_offsets[s]; q < a.pair_offsets[s + 1]; ++q) {
      const int entry = a.sphere_pairs[q];
      const int k = entry >= 0 ? entry : ~entry;
      float d[3], len = 0;
      if (!pair_overlap(centres + 3 * a.first[k], centres + 3 * a.second[k], a.reach[k], d, len) ||
          !pair_has_direction(len))
        continue;
      for (int x = 0; x < 3; ++x) {
        if (entry >= 0)
          g[x] += d[x] / len;
        else
          g[x] -= d[x] / len;
      }
    }
    float* out = a.gc + 3 * (S * b + s);
    for (int x = 0; x < 3; ++x) out[x] += g[x];
  }
}

}  // namespace

void launch_cuda(const CudaArgs& args, void* stream) {
  if (args.batch <= 0) return;
  const std::size_t shared = sizeof(float) * 3 * static_cast<std::size_t>(args.spheres);
  self_penetration_kernel<<<static_cast<unsigned>(args.batch), kThreads, shared,
                            static_cast<cudaStream_t>(stream)>>>(args);
  check_launch("energy.self_penetration: kernel launch");
}

}  // namespace dexwrench::self_penetration
