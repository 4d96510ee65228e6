// The CUDA driver of the batched support mapping (include from .cu files only):
// one thread per (case, direction), the case's contacts staged in shared memory.
// A contact model instantiates it with its own per-contact kernel (see
// support_loops.h for the kernel's shape), so both backends run the same device
// function.
#pragma once

#include <cuda_runtime.h>

#include <cstdint>

#include "dexwrench/contact_model.h"
#include "dexwrench/device.h"
#include "dexwrench/math.h"

namespace dexwrench {

template <class Kernel>
__global__ void support_cuda_kernel(Kernel kernel, int m,
                                    const float* __restrict__ p,  // [B][m][3]
                                    const float* __restrict__ n,  // [B][m][3]
                                    const float* __restrict__ u,  // [6][K]
                                    std::int64_t K,
                                    float* __restrict__ w) {      // [B][6][K]
  extern __shared__ float contacts[];  // [m][6]: p, n of this case
  const std::int64_t b = blockIdx.x;  // cases on x (up to 2^31 - 1), direction blocks on y
  for (int i = threadIdx.x; i < 3 * m; i += blockDim.x) {
    contacts[(i / 3) * 6 + i % 3] = p[3 * m * b + i];
    contacts[(i / 3) * 6 + 3 + i % 3] = n[3 * m * b + i];
  }
  __syncthreads();
  const std::int64_t k = static_cast<std::int64_t>(blockIdx.y) * blockDim.x + threadIdx.x;
  if (k >= K) return;
  float uk[6], wk[6] = {0, 0, 0, 0, 0, 0};
#pragma unroll
  for (int j = 0; j < 6; ++j) uk[j] = u[j * K + k];
  for (int i = 0; i < m; ++i) {
    const float* c = contacts + 6 * i;
    kernel.add_support(Vec3<float>{c[0], c[1], c[2]}, Vec3<float>{c[3], c[4], c[5]}, uk, wk);
  }
  float* out = w + 6 * K * b;
#pragma unroll
  for (int j = 0; j < 6; ++j) out[j * K + k] = wk[j];
}

// Launches on `stream`; returns false (and leaves the error to cudaGetLastError) on failure.
template <class Kernel>
bool launch_support_cuda(const Kernel& kernel, const SupportArgs<float>& a, cudaStream_t stream) {
  if (a.K <= 0 || a.batch <= 0) return true;
  constexpr int kThreads = 256;
  const std::int64_t direction_blocks = (a.K + kThreads - 1) / kThreads;
  if (direction_blocks > 65535) return false;  // K above 16.7 million
  const dim3 grid(static_cast<unsigned>(a.batch), static_cast<unsigned>(direction_blocks));
  const std::size_t shared = sizeof(float) * 6 * static_cast<std::size_t>(a.m);
  support_cuda_kernel<<<grid, kThreads, shared, stream>>>(kernel, a.m, a.p, a.n, a.u, a.K, a.w);
  return cudaGetLastError() == cudaSuccess;
}

// The adjoint: one block per case; each thread runs over directions k = tid, tid +
// blockDim, ... and keeps its own dE/dp, dE/dn [m][6]; the block then sums them in a
// fixed order (deterministic, no atomics). gp, gn are overwritten.
constexpr int kMaxVjpContacts = kMaxCudaContacts;
constexpr int kVjpThreads = 128;

template <class Kernel>
__global__ void support_vjp_cuda_kernel(Kernel kernel, int m,
                                        const float* __restrict__ p,   // [B][m][3]
                                        const float* __restrict__ n,   // [B][m][3]
                                        const float* __restrict__ u,   // [6][K]
                                        std::int64_t K,
                                        const float* __restrict__ gw,  // [B][6][K]
                                        float* __restrict__ gp,        // [B][m][3]
                                        float* __restrict__ gn) {      // [B][m][3]
  __shared__ float partial[kVjpThreads];
  const std::int64_t b = blockIdx.x;
  Vec3<float> P[kMaxVjpContacts], N[kMaxVjpContacts], GP[kMaxVjpContacts], GN[kMaxVjpContacts];
  for (int i = 0; i < m; ++i) {
    P[i] = load3(p + 3 * (m * b + i));
    N[i] = load3(n + 3 * (m * b + i));
    GP[i] = GN[i] = Vec3<float>{0, 0, 0};
  }
  const float* g = gw + 6 * K * b;
  for (std::int64_t k = threadIdx.x; k < K; k += blockDim.x) {
    float uk[6], gk[6];
#pragma unroll
    for (int j = 0; j < 6; ++j) {
      uk[j] = u[j * K + k];
      gk[j] = g[j * K + k];
    }
    for (int i = 0; i < m; ++i) kernel.add_support_vjp(P[i], N[i], uk, gk, GP[i], GN[i]);
  }
  // Block sums, one value at a time (tree reduction in shared memory).
  for (int i = 0; i < m; ++i) {
    for (int c = 0; c < 6; ++c) {
      const Vec3<float>& v = c < 3 ? GP[i] : GN[i];
      const int axis = c % 3;
      partial[threadIdx.x] = axis == 0 ? v.x : (axis == 1 ? v.y : v.z);
      __syncthreads();
      for (int stride = blockDim.x / 2; stride > 0; stride /= 2) {
        if (threadIdx.x < stride) partial[threadIdx.x] += partial[threadIdx.x + stride];
        __syncthreads();
      }
      if (threadIdx.x == 0) (c < 3 ? gp : gn)[3 * (m * b + i) + axis] = partial[0];
      __syncthreads();
    }
  }
}

// Launches on `stream`; false for more than kMaxVjpContacts contacts or a launch error.
template <class Kernel>
bool launch_support_vjp_cuda(const Kernel& kernel, const SupportVjpArgs<float>& a,
                             cudaStream_t stream) {
  const SupportArgs<float>& f = a.forward;
  if (f.batch <= 0) return true;
  if (f.m > kMaxVjpContacts) return false;
  support_vjp_cuda_kernel<<<static_cast<unsigned>(f.batch), kVjpThreads, 0, stream>>>(
      kernel, f.m, f.p, f.n, f.u, f.K, a.gw, a.gp, a.gn);
  return cudaGetLastError() == cudaSuccess;
}

}  // namespace dexwrench
