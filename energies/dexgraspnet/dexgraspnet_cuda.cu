// CUDA launchers of DexGraspNet's energies: one thread per pose runs the shared per-pose code
// of dexgraspnet_kernels.cuh in float32 (the CPU loops run it in double), except the surface
// penetration, whose 2,000 samples x S spheres a pose get a block.
#include <cuda_runtime.h>

#include <string>

#include "dexgraspnet_kernels.cuh"
#include "dexwrench/cuda_check.cuh"
#include "dexwrench/error.h"

namespace dexwrench::dgn {
namespace {

constexpr int kThreads = 128;
// The surface penetration kernel's samples a chunk (its static shared memory, with the
// rest about 5 kB; the spheres take 28 B each of the 48 kB: kMaxPenetrationSpheres).
constexpr int kChunk = 1024;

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

// One block per pose (the 2,000 samples x S spheres of one pose are too much for one thread),
// the samples in chunks of kChunk: thread t finds the deepest sphere of the chunk's samples
// t, t + kThreads, ...; the depths are summed per thread and then in a fixed tree, and sphere
// s's gradient by one thread over the chunk's samples in order, so the result is
// deterministic. The samples are those of the pose's object (offsets). Dynamic shared memory:
// the pose's spheres (centres, radii, gradient sums).
__global__ void surface_penetration_block_kernel(SurfacePenetrationArgs a) {
  extern __shared__ float shared[];
  const std::int64_t b = blockIdx.x;
  const int S = a.spheres, object = a.pose_object[b % a.poses];
  const float* points = a.points + 3 * static_cast<std::int64_t>(a.offsets[object]);  // this pose's object's
  const int N = a.offsets[object + 1] - a.offsets[object];
  float* c = shared;      // [S][3]
  float* r = c + 3 * S;   // [S]
  float* g = r + S;       // [S][3]
  __shared__ int which[kChunk];
  __shared__ float partial[kThreads];
  __shared__ Vec3<float> lo, hi;
  const float* centres = a.centres + 3 * static_cast<std::int64_t>(S) * b;
  for (int i = threadIdx.x; i < 3 * S; i += blockDim.x) c[i] = centres[i], g[i] = 0;
  for (int i = threadIdx.x; i < S; i += blockDim.x) r[i] = a.radii[i];
  __syncthreads();
  if (threadIdx.x == 0) spheres_box(S, r, c, lo, hi);
  __syncthreads();
  float sum = 0;
  for (int first = 0; first < N; first += kChunk) {
    const int n = min(kChunk, N - first);
    for (int j = threadIdx.x; j < n; j += blockDim.x) {
      const Vec3<float> p = load3(points + 3 * (first + j));
      float depth = 0;
      which[j] = outside_box(p, lo, hi) ? -1 : deepest_sphere(S, r, c, p, depth);
      if (which[j] >= 0) sum += depth;
    }
    __syncthreads();
    if (a.gc)
      for (int s = threadIdx.x; s < S; s += blockDim.x) {
        const Vec3<float> centre = load3(c + 3 * s);
        float chunk[3] = {0, 0, 0};
        for (int j = 0; j < n; ++j)
          if (which[j] == s) add_depth_gradient(load3(points + 3 * (first + j)), centre, chunk);
        add3(g + 3 * s, Vec3<float>{chunk[0], chunk[1], chunk[2]});
      }
    __syncthreads();  // `which` is the next chunk's
  }
  partial[threadIdx.x] = sum;
  __syncthreads();
  for (int stride = blockDim.x / 2; stride > 0; stride /= 2) {
    if (threadIdx.x < stride) partial[threadIdx.x] += partial[threadIdx.x + stride];
    __syncthreads();
  }
  if (threadIdx.x == 0) a.cost[b] = partial[0];
  if (!a.gc) return;
  float* gc = a.gc + 3 * static_cast<std::int64_t>(S) * b;
  for (int i = threadIdx.x; i < 3 * S; i += blockDim.x) gc[i] += g[i];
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
  if (args.spheres > kMaxPenetrationSpheres)
    throw Error("energy.dgn_penetration: " + std::to_string(args.spheres) + " spheres, the CUDA kernel takes " +
                std::to_string(kMaxPenetrationSpheres));
  const std::size_t shared = sizeof(float) * 7 * args.spheres;
  surface_penetration_block_kernel<<<static_cast<unsigned>(args.batch), kThreads, shared,
                                     static_cast<cudaStream_t>(stream)>>>(args);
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
