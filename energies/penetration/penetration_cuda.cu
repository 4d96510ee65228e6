// CUDA launcher of energy.penetration: one thread per pose runs the shared pose_cost.
#include <cuda_runtime.h>

#include "dexwrench/cuda_check.cuh"
#include "dexwrench/device.h"
#include "penetration_kernels.cuh"

namespace dexwrench::penetration {
namespace {

constexpr int kThreads = 128;

__global__ void penetration_kernel(CudaArgs a) {
  const std::int64_t b = static_cast<std::int64_t>(blockIdx.x) * blockDim.x + threadIdx.x;
  if (b >= a.batch) return;
  const std::int64_t s = static_cast<std::int64_t>(a.spheres) * b;  // first sphere of this pose
  a.cost[b] = pose_cost(a.spheres, a.margin, a.radii, a.distance + s, a.gd ? a.gd + s : nullptr);
}

}  // namespace

void launch_cuda(const CudaArgs& args, void* stream) {
  if (args.batch <= 0) return;
  const unsigned blocks = static_cast<unsigned>((args.batch + kThreads - 1) / kThreads);
  penetration_kernel<<<blocks, kThreads, 0, static_cast<cudaStream_t>(stream)>>>(args);
  check_launch("energy.penetration: kernel launch");
}

}  // namespace dexwrench::penetration
