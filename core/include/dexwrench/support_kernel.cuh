// The CUDA driver of the batched support mapping (include from .cu files only):
// one thread per (case, direction), the case's contacts staged in shared memory.
// A contact model instantiates it with its own per-contact kernel (see
// support_loops.h for the kernel's shape), so both backends run the same device
// function.
#pragma once

#include <cuda_runtime.h>

#include <algorithm>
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
  // Up to 256 threads a block, whole warps, no more than the directions: with the paper's
  // K = 100 a block of 256 held 156 idle threads.
  const int threads = static_cast<int>(std::min<std::int64_t>(256, 32 * ((a.K + 31) / 32)));
  const std::int64_t direction_blocks = (a.K + threads - 1) / threads;
  if (direction_blocks > 65535) return false;  // K above 16.7 million
  const dim3 grid(static_cast<unsigned>(a.batch), static_cast<unsigned>(direction_blocks));
  const std::size_t shared = sizeof(float) * 6 * static_cast<std::size_t>(a.m);
  support_cuda_kernel<<<grid, threads, shared, stream>>>(kernel, a.m, a.p, a.n, a.u, a.K, a.w);
  return cudaGetLastError() == cudaSuccess;
}

// The adjoint: one block per case; each thread runs over directions k = tid, tid +
// blockDim, ... and keeps its own dE/dp, dE/dn [m][6]; the block then sums them in a
// fixed order (deterministic, no atomics): one tree over the threads, all 6 m values at
// each step (the same additions as one tree per value, with 7 barriers instead of 6 m x 9).
// gp, gn are overwritten.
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
  extern __shared__ float partial[];  // [6 m][blockDim]: value v of thread t at v * blockDim + t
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
  // Block sums (tree reduction in shared memory), value v = 6 i + c: c < 3 dE/dp_i, else dE/dn_i.
  const int threads = blockDim.x, t = threadIdx.x, values = 6 * m;
  for (int i = 0; i < m; ++i) {
    const float own[6] = {GP[i].x, GP[i].y, GP[i].z, GN[i].x, GN[i].y, GN[i].z};
    for (int c = 0; c < 6; ++c) partial[(6 * i + c) * threads + t] = own[c];
  }
  __syncthreads();
  for (int stride = threads / 2; stride > 0; stride /= 2) {
    if (t < stride)
      for (int v = 0; v < values; ++v) partial[v * threads + t] += partial[v * threads + t + stride];
    __syncthreads();
  }
  for (int v = t; v < values; v += threads) {
    const int i = v / 6, c = v % 6;
    (c < 3 ? gp : gn)[3 * (m * b + i) + c % 3] = partial[v * threads];
  }
}

// Launches on `stream`; false for more than kMaxVjpContacts contacts or a launch error.
template <class Kernel>
bool launch_support_vjp_cuda(const Kernel& kernel, const SupportVjpArgs<float>& a,
                             cudaStream_t stream) {
  const SupportArgs<float>& f = a.forward;
  if (f.batch <= 0) return true;
  if (f.m > kMaxVjpContacts) return false;
  const std::size_t shared = sizeof(float) * 6 * static_cast<std::size_t>(f.m) * kVjpThreads;  // 24.6 kB at 8
  support_vjp_cuda_kernel<<<static_cast<unsigned>(f.batch), kVjpThreads, shared, stream>>>(
      kernel, f.m, f.p, f.n, f.u, f.K, a.gw, a.gp, a.gn);
  return cudaGetLastError() == cudaSuccess;
}

}  // namespace dexwrench
