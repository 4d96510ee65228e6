#include <cuda_runtime.h>

#include "cuda_synthesis_kernels.h"
#include "dexwrench/cuda_check.cuh"
#include "dexwrench/device.h"

namespace dexwrench::synthesis_cuda {
namespace {

constexpr int kThreads = 256;
unsigned blocks_for(std::int64_t n) { return static_cast<unsigned>((n + kThreads - 1) / kThreads); }
cudaStream_t as_stream(void* s) { return static_cast<cudaStream_t>(s); }

__global__ void weighted_cost_kernel(float* cost, const float* energy, float weight, bool first,
                                     float* record, std::int64_t N) {
  const std::int64_t b = static_cast<std::int64_t>(blockIdx.x) * blockDim.x + threadIdx.x;
  if (b >= N) return;
  const float e = energy[b];
  cost[b] = (first ? 0.0f : cost[b]) + weight * e;
  if (record) record[b] = e;
}

__global__ void axpy_kernel(float* to, const float* from, float weight, std::int64_t count) {
  const std::int64_t i = static_cast<std::int64_t>(blockIdx.x) * blockDim.x + threadIdx.x;
  if (i < count) to[i] += weight * from[i];
}

__global__ void chain_contacts_kernel(const float* gx, const float* gp, const float* gn, const float* gd,
                                      const float* normal, const float* dclosest, const float* dnormal,
                                      float* out, std::int64_t count) {
  const std::int64_t i = static_cast<std::int64_t>(blockIdx.x) * blockDim.x + threadIdx.x;
  if (i >= count) return;
  const float* jp = dclosest + 9 * i;
  const float* jn = dnormal + 9 * i;
  for (int c = 0; c < 3; ++c) {
    float g = gx[3 * i + c] - gd[i] * normal[3 * i + c];
    for (int r = 0; r < 3; ++r) g += jp[3 * r + c] * gp[3 * i + r] + jn[3 * r + c] * gn[3 * i + r];
    out[3 * i + c] = g;
  }
}

__global__ void chain_spheres_kernel(const float* gc, const float* gcd, const float* grad_d, float* out,
                                     std::int64_t count) {
  const std::int64_t i = static_cast<std::int64_t>(blockIdx.x) * blockDim.x + threadIdx.x;
  if (i >= count) return;
  for (int c = 0; c < 3; ++c) out[3 * i + c] = gc[3 * i + c] + gcd[i] * grad_d[3 * i + c];
}

}  // namespace

void weighted_cost(float* cost, const float* energy, float weight, bool first, float* record,
                   std::int64_t N, void* stream) {
  if (N <= 0) return;
  weighted_cost_kernel<<<blocks_for(N), kThreads, 0, as_stream(stream)>>>(cost, energy, weight, first, record, N);
  check_launch("synthesis: weighted cost");
}

void axpy(float* to, const float* from, float weight, std::int64_t count, void* stream) {
  if (count <= 0) return;
  axpy_kernel<<<blocks_for(count), kThreads, 0, as_stream(stream)>>>(to, from, weight, count);
  check_launch("synthesis: axpy");
}

void chain_contacts(const float* gx, const float* gp, const float* gn, const float* gd, const float* normal,
                    const float* dclosest, const float* dnormal, float* d_contacts, std::int64_t count,
                    void* stream) {
  if (count <= 0) return;
  chain_contacts_kernel<<<blocks_for(count), kThreads, 0, as_stream(stream)>>>(gx, gp, gn, gd, normal, dclosest,
                                                                                dnormal, d_contacts, count);
  check_launch("synthesis: chain rule (contacts)");
}

void chain_spheres(const float* gc, const float* gcd, const float* distance_gradient, float* d_spheres,
                   std::int64_t count, void* stream) {
  if (count <= 0) return;
  chain_spheres_kernel<<<blocks_for(count), kThreads, 0, as_stream(stream)>>>(gc, gcd, distance_gradient,
                                                                               d_spheres, count);
  check_launch("synthesis: chain rule (spheres)");
}

}  // namespace dexwrench::synthesis_cuda
