// CUDA launchers of DexGraspNet's energies: one thread per pose runs the shared per-pose code
// of dexgraspnet_kernels.cuh in float32 (the CPU loops run it in double).
#include <cuda_runtime.h>

#include "dexgraspnet_kernels.cuh"
#include "dexwrench/cuda_check.cuh"

namespace dexwrench::dgn {
namespace {

constexpr int kThreads = 128;

unsigned blocks_for(std::int64_t n) { return static_cast<unsigned>((n + kThreads - 1) / kThreads); }

__global__ void gather_kernel(std::int64_t B, int C, int k, const float* __restrict__ points,
                              const int* __restrict__ indices, float* __restrict__ out) {
  const std::int64_t i = static_cast<std::int64_t>(blockIdx.x) * blockDim.x + threadIdx.x;  // (pose, contact)
  if (i >= B * k) return;
  const std::int64_t b = i / k;
  const float* from = points + 3 * (C * b + indices[i]);
  for (int c = 0; c < 3; ++c) out[3 * i + c] = from[c];
}

__global__ void contact_kernel(ContactArgs a) {
  const std::int64_t b = static_cast<std::int64_t>(blockIdx.x) * blockDim.x + threadIdx.x;
  if (b >= a.batch) return;
  const int k = a.contacts;
  float* g = a.g ? a.g + 3 * k * b : nullptr;
  a.cost[b] = contact_cost(k, a.distance_weight, a.x + 3 * k * b, a.normal + 3 * k * b, a.distance + k * b,
                           a.dnormal_dx ? a.dnormal_dx + 9 * k * b : nullptr, g);
  if (!g) return;
  // This thread owns pose b's rows of d_points: repeated indices add up, as on the CPU.
  for (int i = 0; i < k; ++i) {
    float* to = a.d_points + 3 * (static_cast<std::int64_t>(a.candidates) * b + a.indices[k * b + i]);
    for (int c = 0; c < 3; ++c) to[c] += g[3 * i + c];
  }
}

__global__ void surface_penetration_kernel(SurfacePenetrationArgs a) {
  const std::int64_t b = static_cast<std::int64_t>(blockIdx.x) * blockDim.x + threadIdx.x;
  if (b >= a.batch) return;
  const std::int64_t s = static_cast<std::int64_t>(a.spheres) * b;
  const int object = a.pose_object[b % a.poses], first = a.offsets[object];
  a.cost[b] = surface_penetration_cost(a.spheres, a.offsets[object + 1] - first, a.points + 3 * first, a.radii,
                                       a.centres + 3 * s, a.gc ? a.gc + 3 * s : nullptr);
}

__global__ void self_penetration_kernel(std::int64_t B, int K, float threshold, float constant,
                                        const int* __restrict__ body, const float* __restrict__ points,
                                        float* __restrict__ cost, float* __restrict__ d_points) {
  const std::int64_t b = static_cast<std::int64_t>(blockIdx.x) * blockDim.x + threadIdx.x;
  if (b >= B) return;
  const std::int64_t p = static_cast<std::int64_t>(K) * b;
  cost[b] = constant + self_penetration_cost(K, threshold, body, points + 3 * p, d_points ? d_points + 3 * p : nullptr);
}

__global__ void add_kernel(float* __restrict__ y, const float* __restrict__ x, std::int64_t n) {
  const std::int64_t i = static_cast<std::int64_t>(blockIdx.x) * blockDim.x + threadIdx.x;
  if (i < n) y[i] += x[i];
}

}  // namespace

void launch_gather(std::int64_t B, int C, int k, const float* points, const int* indices, float* out, void* stream) {
  if (B <= 0 || k <= 0) return;
  gather_kernel<<<blocks_for(B * k), kThreads, 0, static_cast<cudaStream_t>(stream)>>>(B, C, k, points, indices, out);
  check_launch("energy.dgn_contact: gather kernel launch");
}

void launch_contact(const ContactArgs& args, void* stream) {
  if (args.batch <= 0) return;
  contact_kernel<<<blocks_for(args.batch), kThreads, 0, static_cast<cudaStream_t>(stream)>>>(args);
  check_launch("energy.dgn_contact: kernel launch");
}

void launch_surface_penetration(const SurfacePenetrationArgs& args, void* stream) {
  if (args.batch <= 0) return;
  surface_penetration_kernel<<<blocks_for(args.batch), kThreads, 0, static_cast<cudaStream_t>(stream)>>>(args);
  check_launch("energy.dgn_penetration: kernel launch");
}

void launch_self_penetration(std::int64_t B, int K, float threshold, float constant, const int* body,
                             const float* points, float* cost, float* d_points, void* stream) {
  if (B <= 0) return;
  self_penetration_kernel<<<blocks_for(B), kThreads, 0, static_cast<cudaStream_t>(stream)>>>(
      B, K, threshold, constant, body, points, cost, d_points);
  check_launch("energy.dgn_self_penetration: kernel launch");
}

void launch_add(float* y, const float* x, std::int64_t n, void* stream) {
  if (n <= 0) return;
  add_kernel<<<blocks_for(n), kThreads, 0, static_cast<cudaStream_t>(stream)>>>(y, x, n);
  check_launch("energy.dgn: add kernel launch");
}

}  // namespace dexwrench::dgn
