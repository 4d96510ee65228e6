// The CUDA driver of the batched support mapping (include from .cu files only): the
// forward with one thread per (case, direction), the adjoint with one warp per case.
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

// Thread t is (case b, direction k) = (t / K, t % K), over all B K of them: no idle lane
// when K is not a multiple of the block (the paper's K = 100 had left 28 of 128 idle) and
// no staging barrier; a case's contacts are read through the read-only cache, which
// serves the ~K threads of one case from one line. Index is 32-bit where B K fits (the
// division is then cheap), else 64-bit. Each (b, k) runs the same arithmetic as before.
template <class Index, class Kernel>
__global__ void support_cuda_kernel(Kernel kernel, int m,
                                    const float* __restrict__ p,  // [B][m][3]
                                    const float* __restrict__ n,  // [B][m][3]
                                    const float* __restrict__ u,  // [6][K]
                                    Index K, Index total,         // total = B K
                                    float* __restrict__ w) {      // [B][6][K]
  const Index t = static_cast<Index>(blockIdx.x) * blockDim.x + threadIdx.x;
  if (t >= total) return;
  const Index b = t / K, k = t - b * K;
  float uk[6], wk[6] = {0, 0, 0, 0, 0, 0};
#pragma unroll
  for (int j = 0; j < 6; ++j) uk[j] = __ldg(u + j * K + k);
  const float* pb = p + 3 * static_cast<std::int64_t>(m) * b;
  const float* nb = n + 3 * static_cast<std::int64_t>(m) * b;
  for (int i = 0; i < m; ++i) {
    const Vec3<float> pi{__ldg(pb + 3 * i), __ldg(pb + 3 * i + 1), __ldg(pb + 3 * i + 2)};
    const Vec3<float> ni{__ldg(nb + 3 * i), __ldg(nb + 3 * i + 1), __ldg(nb + 3 * i + 2)};
    kernel.add_support(pi, ni, uk, wk);
  }
  float* out = w + 6 * static_cast<std::int64_t>(K) * b;
#pragma unroll
  for (int j = 0; j < 6; ++j) out[j * K + k] = wk[j];
}

constexpr int kSupportThreads = 256;

// Launches on `stream`; returns false (and leaves the error to cudaGetLastError) on failure.
template <class Kernel>
bool launch_support_cuda(const Kernel& kernel, const SupportArgs<float>& a, cudaStream_t stream) {
  if (a.K <= 0 || a.batch <= 0) return true;
  const std::int64_t total = a.batch * a.K;
  const std::int64_t blocks = (total + kSupportThreads - 1) / kSupportThreads;
  if (blocks > 2147483647) return false;  // more than 5.5e11 (case, direction) pairs
  if (6 * total + kSupportThreads <= 4294967295LL)  // every index of the 32-bit path below fits
    support_cuda_kernel<std::uint32_t><<<static_cast<unsigned>(blocks), kSupportThreads, 0, stream>>>(
        kernel, a.m, a.p, a.n, a.u, static_cast<std::uint32_t>(a.K), static_cast<std::uint32_t>(total), a.w);
  else
    support_cuda_kernel<std::int64_t><<<static_cast<unsigned>(blocks), kSupportThreads, 0, stream>>>(
        kernel, a.m, a.p, a.n, a.u, a.K, total, a.w);
  return cudaGetLastError() == cudaSuccess;
}

// The adjoint: one warp per case, kVjpWarps cases a block. Lane l runs over directions
// k = l, l + 32, ... and keeps its own dE/dp, dE/dn [m][6] in registers; the warp then sums
// them by shuffles in a fixed tree (deterministic, no atomics, no shared memory, no
// barrier: the block-wide tree of 128 threads had needed 24.6 kB of shared memory a block
// at m = 8 and 7 barriers). gp, gn are overwritten.
constexpr int kMaxVjpContacts = kMaxCudaContacts;
constexpr int kVjpWarps = 4;

template <class Kernel>
__global__ void support_vjp_cuda_kernel(Kernel kernel, int m, std::int64_t batch,
                                        const float* __restrict__ p,   // [B][m][3]
                                        const float* __restrict__ n,   // [B][m][3]
                                        const float* __restrict__ u,   // [6][K]
                                        std::int64_t K,
                                        const float* __restrict__ gw,  // [B][6][K]
                                        float* __restrict__ gp,        // [B][m][3]
                                        float* __restrict__ gn) {      // [B][m][3]
  const std::int64_t b = static_cast<std::int64_t>(blockIdx.x) * kVjpWarps + threadIdx.x / 32;
  const int lane = threadIdx.x % 32;
  if (b >= batch) return;  // the whole warp leaves together: the shuffles below see all 32 lanes
  Vec3<float> P[kMaxVjpContacts], N[kMaxVjpContacts], GP[kMaxVjpContacts], GN[kMaxVjpContacts];
  for (int i = 0; i < m; ++i) {
    P[i] = load3(p + 3 * (m * b + i));
    N[i] = load3(n + 3 * (m * b + i));
    GP[i] = GN[i] = Vec3<float>{0, 0, 0};
  }
  const float* g = gw + 6 * K * b;
  for (std::int64_t k = lane; k < K; k += 32) {
    float uk[6], gk[6];
#pragma unroll
    for (int j = 0; j < 6; ++j) {
      uk[j] = __ldg(u + j * K + k);
      gk[j] = g[j * K + k];
    }
    for (int i = 0; i < m; ++i) kernel.add_support_vjp(P[i], N[i], uk, gk, GP[i], GN[i]);
  }
  // Warp sums, value v = 6 i + c (c < 3: dE/dp_i, else dE/dn_i); lane 0 ends with each total.
  for (int i = 0; i < m; ++i) {
    float own[6] = {GP[i].x, GP[i].y, GP[i].z, GN[i].x, GN[i].y, GN[i].z};
#pragma unroll
    for (int c = 0; c < 6; ++c)
      for (int offset = 16; offset > 0; offset /= 2) own[c] += __shfl_down_sync(0xffffffffu, own[c], offset);
    if (lane == 0)
      for (int c = 0; c < 6; ++c) (c < 3 ? gp : gn)[3 * (m * b + i) + c % 3] = own[c];
  }
}

// Launches on `stream`; false for more than kMaxVjpContacts contacts or a launch error.
template <class Kernel>
bool launch_support_vjp_cuda(const Kernel& kernel, const SupportVjpArgs<float>& a,
                             cudaStream_t stream) {
  const SupportArgs<float>& f = a.forward;
  if (f.batch <= 0) return true;
  if (f.m > kMaxVjpContacts) return false;
  const std::int64_t blocks = (f.batch + kVjpWarps - 1) / kVjpWarps;
  support_vjp_cuda_kernel<<<static_cast<unsigned>(blocks), 32 * kVjpWarps, 0, stream>>>(
      kernel, f.m, f.batch, f.p, f.n, f.u, f.K, a.gw, a.gp, a.gn);
  return cudaGetLastError() == cudaSuccess;
}

}  // namespace dexwrench
