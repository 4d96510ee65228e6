// energy.self_penetration: the per-pair arithmetic and the per-pose sum, shared by the
// CPU loop (self_penetration_energy.cc, double) and the CUDA kernel
// (self_penetration_cuda.cu, float), plus the CUDA launcher's interface.
// Host-compilable: no CUDA syntax here.
#pragma once

#include <cmath>
#include <cstdint>

#include "dexwrench/math.h"

namespace dexwrench::self_penetration {

// Spheres at ci, cj [3] with reach = r_i + r_j + buffers: true when they overlap
// (|ci - cj| < reach), with d = ci - cj and len = |d|; the penetration is reach - len.
template <class T>
DW_HD bool pair_overlap(const T* ci, const T* cj, T reach, T* d, T& len) {
  d[0] = ci[0] - cj[0];
  d[1] = ci[1] - cj[1];
  d[2] = ci[2] - cj[2];
  const T len2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  if (len2 >= reach * reach) return false;
  len = std::sqrt(len2);
  return true;
}

// Whether an overlapping pair has a gradient: coincident centres have no direction.
template <class T>
DW_HD bool pair_has_direction(T len) {
  return len > T(1e-12);
}

// sum over pairs k of max(0, reach_k - |c_first_k - c_second_k|) of one pose, c [S][3];
// adds dE/dc into gc [S][3] when non-null. Pairs in order (the CPU reference).
template <class T>
DW_HD T pose_cost(int pairs, const int* first, const int* second, const T* reach, const T* c, T* gc) {
  T e = T(0);
  for (int k = 0; k < pairs; ++k) {
    T d[3], len = T(0);
    if (!pair_overlap(c + 3 * first[k], c + 3 * second[k], reach[k], d, len)) continue;
    e += reach[k] - len;
    if (gc && pair_has_direction(len)) {
      T* gi = gc + 3 * first[k];
      T* gj = gc + 3 * second[k];
      for (int x = 0; x < 3; ++x) {
        gi[x] -= d[x] / len;
        gj[x] += d[x] / len;
      }
    }
  }
  return e;
}

// One evaluation on the device (device pointers; layouts as DevicePoseBatch). The pairs
// of each sphere (`sphere_pairs`, CSR by sphere) let one thread per sphere sum its
// gradient in a fixed order, with no atomics.
struct CudaArgs {
  std::int64_t batch = 0;  // B
  int spheres = 0;         // S
  int pairs = 0;           // P
  const int* first = nullptr;         // [P] sphere index i of pair k
  const int* second = nullptr;        // [P] sphere index j of pair k (i < j)
  const float* reach = nullptr;       // [P]
  const int* pair_offsets = nullptr;  // [S + 1] sphere s has entries [offsets[s], offsets[s+1])
  const int* sphere_pairs = nullptr;  // pair k where s is `second`, ~k where s is `first`
  const float* centres = nullptr;     // [B][S][3]
  float* cost = nullptr;              // [B], overwritten
  float* gc = nullptr;                // [B][S][3] or null: dE/dc added
};

// Queues the kernel (one block per pose: threads over pairs for the cost, a block
// reduction, then threads over spheres for the gradient) on `stream` (a cudaStream_t);
// throws Error if the launch fails or the build has no CUDA (self_penetration_cuda.cu).
void launch_cuda(const CudaArgs& args, void* stream);

}  // namespace dexwrench::self_penetration
