// CUDA launcher of energy.joint_limits: one thread per pose runs the shared pose_cost.
#include <cuda_runtime.h>

#include "dexwrench/cuda_check.cuh"
#include "dexwrench/device.h"
#include "joint_limits_kernels.cuh"

namespace dexwrench::joint_limits {
namespace {

constexpr int kThreads = 128;

__global__ void joint_limits_kernel(CudaArgs a) {
  const std::int64_t b = static_cast<std::int64_t>(blockIdx.x) * blockDim.x + threadIdx.x;
  if (b >= a.batch) return;
  a.cost[b] = pose_cost(a.joints, a.margin, a.lower, a.upper, a.q + (7 + a.joints) * b,
                        a.g ? a.g + static_cast<std::int64_t>(a.tangent) * b : nullptr);
}

}  // namespace

void launch_cuda(const CudaArgs& args, void* stream) {
  if (args.batch <= 0) return;
  const unsigned blocks = static_cast<unsigned>((args.batch + kThreads - 1) / kThreads);
  joint_limits_kernel<<<blocks, kThreads, 0, static_cast<cudaStream_t>(stream)>>>(args);
  check_launch("energy.joint_limits: kernel launch");
}

}  // namespace dexwrench::joint_limits
