// CUDA launcher of energy.distance: one thread per pose runs the shared pose_cost.
#include <cuda_runtime.h>

#include "dexwrench/cuda_check.cuh"
#include "dexwrench/device.h"
#include "distance_kernels.cuh"

namespace dexwrench::distance {
namespace {

constexpr int kThreads = 128;

__global__ void distance_kernel(CudaArgs a) {
  const std::int64_t b = static_cast<std::int64_t>(blockIdx.x) * blockDim.x + threadIdx.x;
  if (b >= a.batch) return;
  const std::int64_t c = a.m * b;  // first contact of this pose
  a.cost[b] = pose_cost(a.params, a.m, rows_of(a.x, 3 * c), rows_of(a.p, 3 * c), rows_of(a.d, c),
                        rows_of(a.gx, 3 * c), rows_of(a.gp, 3 * c), rows_of(a.gd, c));
}

}  // namespace

void launch_cuda(const CudaArgs& args, void* stream) {
  if (args.batch <= 0) return;
  const unsigned blocks = static_cast<unsigned>((args.batch + kThreads - 1) / kThreads);
  distance_kernel<<<blocks, kThreads, 0, static_cast<cudaStream_t>(stream)>>>(args);
  check_launch("energy.distance: kernel launch");
}

}  // namespace dexwrench::distance
