// CUDA kernels of energy.task_cosine / energy.task_l2 (the support mapping and its
// adjoint in between are the contact model's support_cuda / support_vjp_cuda).
#include <cuda_runtime.h>

#include "dexwrench/cuda_check.cuh"
#include "dexwrench/device.h"
#include "task_kernels.cuh"

namespace dexwrench::task_terms {
namespace {

constexpr int kPoseThreads = 128;  // one thread per pose
constexpr int kCostWarps = 8;      // one warp per pose

// p [B][m][3] = surface points in the pose's normalized frame.
__global__ void normalize_kernel(CudaArgs a) {
  const std::int64_t b = static_cast<std::int64_t>(blockIdx.x) * blockDim.x + threadIdx.x;
  if (b >= a.batch) return;
  const float* p = a.surface_points + 3 * a.m * b;
  float center[3], scale;
  normalization_frame(p, a.m, a.normalize, center, scale);
  apply_normalization(center, scale, p, a.m, a.p + 3 * a.m * b);
}

// cost[b] = sum_k term(w_k, t_k), and gw = dE/dw when asked: one warp per pose, kCostWarps
// poses a block. Lane l takes directions l, l + 32, ... (coalesced reads of the [6][K] rows);
// the warp then sums the partial costs by shuffles in a fixed tree, so that the result is
// deterministic, with no shared memory and no barrier (a block of up to 256 threads a pose
// had needed 8 of them).
__global__ void cost_kernel(CudaArgs a) {
  const std::int64_t b = static_cast<std::int64_t>(blockIdx.x) * kCostWarps + threadIdx.x / 32;
  const int lane = threadIdx.x % 32;
  if (b >= a.batch) return;  // the whole warp: the shuffles see all 32 lanes
  const float* w = a.w + 6 * a.K * b;
  float* gw = a.gradient ? a.gw + 6 * a.K * b : nullptr;
  float e = 0;
  for (std::int64_t k = lane; k < a.K; k += 32) add_direction(a.cosine, w, a.targets, a.K, k, e, gw);
  for (int offset = 16; offset > 0; offset /= 2) e += __shfl_down_sync(0xffffffffu, e, offset);
  if (lane == 0) a.cost[b] = e;
}

// grad_p += dE/dp through the normalization (from gp = dE/dp'), grad_n += gn.
__global__ void backward_kernel(CudaArgs a) {
  const std::int64_t b = static_cast<std::int64_t>(blockIdx.x) * blockDim.x + threadIdx.x;
  if (b >= a.batch) return;
  const std::int64_t c = 3 * a.m * b;
  add_normalization_vjp(a.surface_points + c, a.m, a.normalize, a.gp + c, a.grad_p + c);
  for (int i = 0; i < 3 * a.m; ++i) a.grad_n[c + i] += a.gn[c + i];
}

unsigned pose_blocks(std::int64_t batch) {
  return static_cast<unsigned>((batch + kPoseThreads - 1) / kPoseThreads);
}

}  // namespace

void launch_normalize(const CudaArgs& a, void* stream) {
  if (a.batch <= 0) return;
  normalize_kernel<<<pose_blocks(a.batch), kPoseThreads, 0, static_cast<cudaStream_t>(stream)>>>(a);
  check_launch("energy.task: normalization kernel launch");
}

void launch_cost(const CudaArgs& a, void* stream) {
  if (a.batch <= 0) return;
  const auto blocks = static_cast<unsigned>((a.batch + kCostWarps - 1) / kCostWarps);
  cost_kernel<<<blocks, 32 * kCostWarps, 0, static_cast<cudaStream_t>(stream)>>>(a);
  check_launch("energy.task: cost kernel launch");
}

void launch_backward(const CudaArgs& a, void* stream) {
  if (a.batch <= 0) return;
  backward_kernel<<<pose_blocks(a.batch), kPoseThreads, 0, static_cast<cudaStream_t>(stream)>>>(a);
  check_launch("energy.task: backward kernel launch");
}

}  // namespace dexwrench::task_terms
