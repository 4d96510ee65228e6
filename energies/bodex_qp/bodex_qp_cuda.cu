// CUDA kernels of energy.bodex_qp: the same per-case arithmetic as the CPU loop
// (bodex_qp_kernels.cuh), in double, one thread per (pose, wrench), then one thread per
// pose for the mean over the wrenches (fixed order: deterministic) and the chain rule.
#include <cuda_runtime.h>

#include "bodex_qp_kernels.cuh"
#include "dexwrench/cuda_check.cuh"

namespace dexwrench::bodex {
namespace {

constexpr int kThreads = 64;  // each thread holds ~18 KB of local arrays: small blocks

__device__ void load_pose(const CudaArgs& a, std::int64_t b, double* p, double* n) {
  const std::int64_t c = 3 * a.qp.m * b;
  for (int i = 0; i < 3 * a.qp.m; ++i) {
    p[i] = a.surface_points[c + i];
    n[i] = a.surface_normals[c + i];
  }
}

__global__ void cases_kernel(CudaArgs a) {
  const std::int64_t k = static_cast<std::int64_t>(blockIdx.x) * blockDim.x + threadIdx.x;
  if (k >= a.batch * a.wrenches) return;
  const std::int64_t b = k / a.wrenches;
  const int w = static_cast<int>(k % a.wrenches), m = a.qp.m;
  double p[3 * kMaxContacts], n[3 * kMaxContacts], rho[3 * kMaxContacts], f[kMaxVars];
  load_pose(a, b, p, n);
  torque_frame(p, m, a.center, a.length, rho);
  double* g_rho = a.gradient ? a.case_g_rho + 3 * m * k : nullptr;
  double* g_n = a.gradient ? a.case_g_n + 3 * m * k : nullptr;
  if (a.gradient)
    for (int i = 0; i < 3 * m; ++i) g_rho[i] = g_n[i] = 0;
  int status = 0;
  a.case_cost[k] = wrench_case(a.qp, rho, n, a.t + 6 * w, f, 1.0 / a.wrenches, g_rho, g_n, status);
  a.case_status[k] = status;
}

__global__ void reduce_kernel(CudaArgs a) {
  const std::int64_t b = static_cast<std::int64_t>(blockIdx.x) * blockDim.x + threadIdx.x;
  if (b >= a.batch) return;
  const int m = a.qp.m, W = a.wrenches;
  double total = 0;
  for (int w = 0; w < W; ++w) total += a.case_cost[b * W + w];
  a.cost[b] = static_cast<float>(total / W);
  if (!a.gradient) return;
  double p[3 * kMaxContacts], n[3 * kMaxContacts], g_rho[3 * kMaxContacts], g_n[3 * kMaxContacts], g_p[3 * kMaxContacts];
  load_pose(a, b, p, n);
  for (int i = 0; i < 3 * m; ++i) g_rho[i] = g_n[i] = g_p[i] = 0;
  for (int w = 0; w < W; ++w)
    for (int i = 0; i < 3 * m; ++i) {
      g_rho[i] += a.case_g_rho[3 * m * (b * W + w) + i];
      g_n[i] += a.case_g_n[3 * m * (b * W + w) + i];
    }
  torque_frame_vjp(p, m, a.length, g_rho, g_p);
  for (int i = 0; i < 3 * m; ++i) {
    a.grad_p[3 * m * b + i] += static_cast<float>(g_p[i]);
    a.grad_n[3 * m * b + i] += static_cast<float>(g_n[i]);
  }
}

unsigned blocks(std::int64_t count) { return static_cast<unsigned>((count + kThreads - 1) / kThreads); }

}  // namespace

void launch_cases(const CudaArgs& a, void* stream) {
  if (a.batch <= 0) return;
  cases_kernel<<<blocks(a.batch * a.wrenches), kThreads, 0, static_cast<cudaStream_t>(stream)>>>(a);
  check_launch("energy.bodex_qp: QP kernel launch");
}

void launch_reduce(const CudaArgs& a, void* stream) {
  if (a.batch <= 0) return;
  reduce_kernel<<<blocks(a.batch), kThreads, 0, static_cast<cudaStream_t>(stream)>>>(a);
  check_launch("energy.bodex_qp: reduction kernel launch");
}

}  // namespace dexwrench::bodex
